"""Processing recipes: an ordered list of steps with parameters, stored as TOML or JSON.

A recipe file holds one ``[[step]]`` table per step, its ``name`` and its parameters::

    [[step]]
    name = "bandpass"
    low_mhz = 250.0
    high_mhz = 550.0

JSON recipes hold the same structure (``{"step": [{"name": "bandpass", ...}]}``). Preset
recipes live in ``resources/recipes/`` and are loaded by name (``load_recipe("default")``).

Every step records its parameters in the radargram history, so :func:`recipe_from_history`
turns a processed radargram back into the recipe that made it. Values a step *derived* from the
data (a detected time-zero row, automatic gains) are recorded under keys starting with
``derived_`` and are not part of the recipe.
"""

from __future__ import annotations

import inspect
import json
import tomllib
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import Any

import tomli_w

from alps_app.atomic import atomic_write
from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.radargram import ProcessingStep, Radargram
from alps_app.processing._validate import StepNotApplicable
from alps_app.processing.background import background_removal
from alps_app.processing.crop import crop_distance, crop_time
from alps_app.processing.distance import distance_normalise
from alps_app.processing.envelope import envelope
from alps_app.processing.filters import bandpass, dewow
from alps_app.processing.gain import agc, point_gain
from alps_app.processing.stacking import stack
from alps_app.processing.timezero import time_zero
from alps_app.progress import Cancelled, Task, ensure_task
from alps_app.resources import recipe_presets, resource_path

StepFunction = Callable[..., Radargram]

STEPS: dict[str, StepFunction] = {
    "distance_normalise": distance_normalise,
    "time_zero": time_zero,
    "bandpass": bandpass,
    "dewow": dewow,
    "background_removal": background_removal,
    "agc": agc,
    "point_gain": point_gain,
    "envelope": envelope,
    "stack": stack,
    "crop_time": crop_time,
    "crop_distance": crop_distance,
}
"""Every processing step a recipe may name, by its history name."""

DERIVED_PREFIX = "derived_"
"""History parameters with this prefix were computed from the data, not given by the user."""

SKIPPED_KEY = DERIVED_PREFIX + "skipped"
"""History parameter holding why a step was skipped (the file lacks what it needs)."""


class ProcessingCancelled(Cancelled):
    """:func:`apply_recipe` was stopped because its task was cancelled."""


@dataclass(frozen=True)
class Recipe:
    """An ordered, validated list of processing steps."""

    steps: tuple[ProcessingStep, ...]
    name: str = ""

    def __len__(self) -> int:
        return len(self.steps)

    def to_dict(self) -> dict[str, list[dict[str, Any]]]:
        """The recipe as the mapping stored in TOML/JSON files."""
        return {"step": [{"name": s.name, **s.params} for s in self.steps]}


def step_parameters(name: str) -> tuple[str, ...]:
    """Names of the keyword parameters accepted by the step ``name``."""
    sig = inspect.signature(STEPS[name])
    return tuple(list(sig.parameters)[1:])


def validate_step(name: str, params: Mapping[str, Any]) -> ProcessingStep:
    """Check that ``name`` is a known step and ``params`` are among its parameters."""
    if name not in STEPS:
        known = ", ".join(STEPS)
        raise ALPSParameterError(f"unknown processing step {name!r} (known: {known})")
    allowed = step_parameters(name)
    for key in params:
        if key not in allowed:
            raise ALPSParameterError(
                f"unknown parameter {key!r} for step {name!r} (allowed: {', '.join(allowed)})"
            )
    return ProcessingStep(name, dict(params))


def recipe_from_dict(mapping: Mapping[str, Any], name: str = "") -> Recipe:
    """Build a :class:`Recipe` from the ``{"step": [{"name": ..., **params}, ...]}`` mapping."""
    extra = set(mapping) - {"step"}
    if extra:
        raise ALPSParameterError(f"unknown recipe key(s): {', '.join(sorted(extra))}")
    entries = mapping.get("step", [])
    if not isinstance(entries, list):
        raise ALPSParameterError("a recipe's 'step' must be a list of tables")
    steps = []
    for i, entry in enumerate(entries):
        if not isinstance(entry, Mapping) or "name" not in entry:
            raise ALPSParameterError(f"recipe step {i + 1} has no 'name'")
        params = {k: v for k, v in entry.items() if k != "name"}
        steps.append(validate_step(str(entry["name"]), params))
    return Recipe(tuple(steps), name)


def preset_path(name: str) -> Path:
    """Path of the preset recipe ``name`` in ``resources/recipes``."""
    return resource_path("recipes", f"{name}.toml")


def list_presets() -> list[str]:
    """Names of the preset recipes shipped with ALPS."""
    return recipe_presets()


def load_recipe(path_or_name: str | PathLike[str]) -> Recipe:
    """Load a recipe from a TOML/JSON file, or a preset by name (``"default"``, ``"none"``).

    Raises
    ------
    ALPSFormatError
        The file is missing or is not valid TOML/JSON.
    ALPSParameterError
        A step or parameter is unknown.
    """
    text = str(path_or_name)
    path = Path(text)
    if path.suffix.lower() not in (".toml", ".json") and preset_path(text).is_file():
        path = preset_path(text)
    elif not path.is_file():
        presets = ", ".join(list_presets())
        raise ALPSFormatError(path, f"no such recipe file or preset (presets: {presets})")
    try:
        raw = path.read_bytes()
        if path.suffix.lower() == ".json":
            mapping = json.loads(raw.decode("utf-8"))
        else:
            mapping = tomllib.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError, tomllib.TOMLDecodeError) as exc:
        raise ALPSFormatError(path, f"not a valid recipe file: {exc}") from None
    if not isinstance(mapping, dict):
        raise ALPSFormatError(path, "a recipe must be a table with a 'step' list")
    try:
        return recipe_from_dict(mapping, name=path.stem)
    except ALPSParameterError as exc:
        raise ALPSParameterError(f"{path}: {exc}") from None


def save_recipe(recipe: Recipe, path: str | PathLike[str]) -> Path:
    """Write ``recipe`` as TOML (or JSON when ``path`` ends in ``.json``), atomically; return the
    path."""
    path = Path(path)
    mapping = recipe.to_dict()
    if path.suffix.lower() == ".json":
        text = json.dumps(mapping, indent=2) + "\n"
    else:
        text = tomli_w.dumps(mapping)

    def write(tmp: Path) -> None:
        tmp.write_text(text, encoding="utf-8")

    return atomic_write(path, write)


def recipe_from_history(history: Iterable[ProcessingStep], name: str = "") -> Recipe:
    """The recipe that reproduces a processing history.

    Parameters derived from the data (``derived_*`` keys) are dropped; history entries that
    are not processing steps (for example a format conversion) are left out.
    """
    steps = [
        validate_step(
            s.name, {k: v for k, v in s.params.items() if not k.startswith(DERIVED_PREFIX)}
        )
        for s in history
        if s.name in STEPS
    ]
    return Recipe(tuple(steps), name)


def apply_recipe(
    rg: Radargram,
    recipe: Recipe,
    task: Task | None = None,
) -> Radargram:
    """Run the steps of ``recipe`` on ``rg`` in order and return the processed radargram.

    A step that needs what the file lacks is skipped with a note in the history (its
    ``derived_skipped`` parameter); a step with parameters that cannot work on the file
    raises ``ALPSParameterError`` naming the step.

    Parameters
    ----------
    rg
        Input radargram (not modified).
    recipe
        Steps to apply.
    task
        Progress and cancellation (:mod:`alps_app.progress`): ``progress(i / n, name)`` before
        step ``i`` (0-based) of ``n`` runs; a cancelled task stops the run before the next step
        with :class:`ProcessingCancelled`.
    """
    task = ensure_task(task)
    n = len(recipe.steps)
    for i, step in enumerate(recipe.steps):
        if task.cancelled:
            raise ProcessingCancelled(f"processing cancelled before step {i + 1}/{n} ({step.name})")
        task.progress(i / n, step.name)
        rg = _run_step(rg, step)
    task.progress(1.0, "processed")
    return rg


def _run_step(rg: Radargram, step: ProcessingStep) -> Radargram:
    """Run one step; a step the file cannot take (:class:`StepNotApplicable`) is recorded in
    the history as skipped, with the reason, and leaves the data as they were."""
    try:
        return STEPS[step.name](rg, **step.params)
    except StepNotApplicable as exc:
        return rg.with_step(step.name, params={**step.params, SKIPPED_KEY: str(exc)})
    except ALPSParameterError as exc:
        raise ALPSParameterError(f"step {step.name!r}: {exc}") from None
