"""Checks of rover-tools arguments made before any computation: outputs and plot formats.

Outputs are checked with :mod:`alps_app.output_paths` (never an input, a recorded log or bank
replaced only with ``--force``); a plot's format is checked from its suffix, so that a long
simulation does not end in an error after its log was written.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Iterable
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
