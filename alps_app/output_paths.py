"""Checks of a command's output paths before any work is done (alps-cli and rover-tools).

A command never writes onto one of its inputs (the same file reached through another spelling,
a symbolic link or a hard link included), never replaces a recorded file (a picking session, a
rover log, a hypothesis bank) unless asked to with ``--force``, and finds an output folder it
cannot write into before a long computation rather than after it.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from alps_app.errors import ALPSParameterError

PathLike = str | os.PathLike[str]


def same_file(a: PathLike, b: PathLike) -> bool:
    """True when ``a`` and ``b`` name one file (after resolving links; hard links included)."""
    pa, pb = Path(a), Path(b)
    try:
        if pa.exists() and pb.exists():
            return os.path.samefile(pa, pb)
        return pa.resolve() == pb.resolve()
    except OSError:
        return False


def refuse_input_as_output(
    outputs: Iterable[tuple[str, PathLike | None]], inputs: Iterable[PathLike | None]
) -> None:
    """Raise when an output is one of the inputs.

    Parameters
    ----------
    outputs
        ``(option name, path)`` pairs; None paths (an option not given) and ``-`` (standard
        output) are skipped.
    inputs
        Files the command reads (None entries skipped).

    Raises
    ------
    ALPSParameterError
        An output names an input file; the message names both.
    """
    sources = [Path(p) for p in inputs if p is not None]
    for option, out in outputs:
        if out is None or str(out) == "-":
            continue
        for source in sources:
            if same_file(out, source):
                raise ALPSParameterError(
                    f"{option} {out} is the input file {source}: writing it would destroy the "
                    "input; choose another output"
                )


def refuse_replacing(option: str, path: PathLike | None, what: str, *, force: bool) -> None:
    """Raise when ``path`` exists and ``force`` is not set (a recorded file is never replaced
    by accident).

    Raises
    ------
    ALPSParameterError
        ``path`` exists; the message names it, what it holds and the ``--force`` option.
    """
    if path is None or force or str(path) == "-":
        return
    if Path(path).exists():
        raise ALPSParameterError(
            f"{option} {path} exists (a {what}); pass --force to replace it, or choose another file"
        )


def require_writable_folder(option: str, path: PathLike | None) -> None:
    """Raise when the folder that would receive ``path`` cannot be created or written into.

    Raises
    ------
    ALPSParameterError
        The folder is a file, or exists without write permission.
    """
    if path is None or str(path) == "-":
        return
    folder = Path(path).resolve().parent
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    if Path(path).is_dir():
        raise ALPSParameterError(f"{option} {path} is a folder, not a file")
    if not folder.is_dir() or not os.access(folder, os.W_OK | os.X_OK):
        raise ALPSParameterError(f"{option} {path}: cannot write into {folder}")
