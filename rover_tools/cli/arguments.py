"""Checks of rover-tools arguments made before any computation: outputs, plot formats, numbers.

Outputs are checked with :mod:`alps_app.output_paths` (never an input, a recorded log or bank
replaced only with ``--force``); a plot's format is checked from its suffix, so that a long
simulation does not end in an error after its log was written.
"""

from __future__ import annotations

import argparse
import math
import os
import re
from collections.abc import Callable, Iterable
from pathlib import Path

from alps_app.output_paths import refuse_input_as_output, refuse_replacing, require_writable_folder
from rover_tools.errors import ParameterError

PLOT_SUFFIXES = (".png", ".pdf", ".svg", ".jpg", ".jpeg", ".tif", ".tiff", ".webp", ".eps", ".ps")
"""Figure formats the plots are written in (matplotlib's Agg canvas), by suffix."""


def add_force_argument(parser: argparse.ArgumentParser, what: str) -> None:
    """The ``--force`` option: replace an existing ``what``."""
    parser.add_argument("--force", action="store_true", help=f"replace an existing {what}")


def check_plot(option: str, path: str | os.PathLike[str] | None) -> None:
    """Raise :class:`ParameterError` when ``path`` does not end in a known figure suffix."""
    if path is not None and Path(path).suffix.lower() not in PLOT_SUFFIXES:
        raise ParameterError(
            f"{option} {path}: unknown figure format (use one of {', '.join(PLOT_SUFFIXES)})"
        )


def check_outputs(
    outputs: Iterable[tuple[str, str | os.PathLike[str] | None]],
    inputs: Iterable[str | os.PathLike[str] | None],
    *,
    recorded: dict[str, str] | None = None,
    force: bool = False,
) -> None:
    """Check every output before the work starts.

    Parameters
    ----------
    outputs
        ``(option name, path)`` of each output (None: option not given).
    inputs
        Files (or preset names, which name no file) the command reads.
    recorded
        Options whose file is a record (``{"--out": "rover log"}``): an existing one is only
        replaced with ``force``.
    force
        The ``--force`` option.
    """
    outputs = list(outputs)
    refuse_input_as_output(outputs, inputs)
    for option, path in outputs:
        require_writable_folder(option, path)
        if option in (recorded or {}):
            refuse_replacing(option, path, (recorded or {})[option], force=force)


MAX_RUNS = 1_000_000
"""Largest ``montecarlo --runs`` accepted (the per-run seeds are drawn up front)."""


def bounded_int(low: int, high: int) -> Callable[[str], int]:
    """An argparse type: an integer in ``[low, high]`` (the message names the range)."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must be in [{low}, {high}], got {value}")
        return value

    return parse


def worker_count(text: str) -> int:
    """An argparse type: a local worker count, 1 to the number of CPUs of this machine."""
    return bounded_int(1, os.cpu_count() or 1)(text)


def finite_float(text: str) -> float:
    """An argparse type: a finite float (NaN and infinities are refused)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return value


_ADDRESS = re.compile(r"^([a-z][a-z0-9+]*://)?[A-Za-z0-9._\-\[\]:]+:[0-9]{1,5}$")


def scheduler_address(text: str) -> str:
    """An argparse type: a dask scheduler address ``[PROTOCOL://]HOST:PORT``."""
    if not _ADDRESS.match(text):
        raise argparse.ArgumentTypeError(
            f"a scheduler address is [tcp://]HOST:PORT, e.g. tcp://10.0.0.5:8786; got {text!r}"
        )
    return text
