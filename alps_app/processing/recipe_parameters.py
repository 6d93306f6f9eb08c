"""What a recipe editor shows of each step's parameters: default, unit, and text <-> value.

The parameters are those of the step functions in :data:`~alps_app.processing.recipe.STEPS`;
their defaults come from the functions' signatures (``None``: the step derives the value from
the file, e.g. the band-pass from the antenna's centre frequency). Units follow the SI suffix
of the parameter's name (``_m``, ``_ns``, ``_mhz``, ``_db``) or the table below.
"""

from __future__ import annotations

import inspect
from typing import Any

from alps_app.errors import ALPSParameterError
from alps_app.processing.recipe import STEPS, step_parameters

SUFFIX_UNITS = {"_m": "m", "_ns": "ns", "_mhz": "MHz", "_db": "dB"}
"""Unit of a parameter by the ending of its name."""

NAMED_UNITS = {
    "window": "traces",
    "factor": "traces",
    "start_trace": "trace",
    "end_trace": "trace",
    "start_row": "sample",
    "end_row": "sample",
    "sample": "sample",
    "n_points": "points",
    "threshold": "fraction of the peak",
    "order": "filter order",
}
"""Unit (or meaning) of parameters whose name carries none."""

AUTOMATIC = "auto"
"""Text shown for a parameter left to the step (its default is None)."""


def parameter_unit(name: str) -> str:
    """The unit shown beside parameter ``name`` ("" when it has none)."""
    for suffix, unit in SUFFIX_UNITS.items():
        if name.endswith(suffix):
            return unit
    return NAMED_UNITS.get(name, "")


def step_defaults(step: str) -> dict[str, Any]:
    """Default value of every parameter of ``step`` (None: derived from the file)."""
    sig = inspect.signature(STEPS[step])
    return {name: sig.parameters[name].default for name in step_parameters(step)}


def format_value(value: Any) -> str:
    """The text of a parameter value in the editor (lists as comma-separated numbers)."""
    if value is None:
        return AUTOMATIC
    if isinstance(value, list | tuple):
        return ", ".join(f"{v:g}" for v in value)
    return f"{value:g}" if isinstance(value, float) else str(value)


def parse_value(step: str, name: str, text: str) -> Any:
    """The value of ``text`` typed for parameter ``name`` of ``step``; None for an empty text
    or :data:`AUTOMATIC` (the step's default, left out of the recipe).

    Integers stay integers where the default is one; ``gains_db`` takes a comma-separated list.

    Raises
    ------
    ALPSParameterError
        The text is not a number (or a list of numbers) for that parameter.
    """
    text = text.strip()
    if not text or text.lower() == AUTOMATIC:
        return None
    default = step_defaults(step)[name]
    try:
        if name == "gains_db":
            return [float(v) for v in text.replace(";", ",").split(",") if v.strip()]
        if isinstance(default, int) and not isinstance(default, bool):
            return int(text)
        number = float(text)
    except ValueError:
        unit = parameter_unit(name)
        raise ALPSParameterError(
            f"step {step!r}: {name} must be a number{f' in {unit}' if unit else ''}, got {text!r}"
        ) from None
    if name in ("start_trace", "end_trace", "start_row", "end_row") and number.is_integer():
        return int(number)
    return number
