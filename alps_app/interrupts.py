"""Ctrl-C, SIGTERM and warnings in the command-line programs: a clean stop, never a traceback.

SIGTERM (``kill PID``, a batch system's time limit) normally ends Python at once, so writers
cannot remove their temporary files; :func:`run_command` turns it into the same
:class:`KeyboardInterrupt` as Ctrl-C while a command runs, so every ``finally`` runs (the
atomic writers remove their temporaries), and reports either as one line on standard error
with the shell's exit code 130. Warnings (a damaged GPS record ignored, a header value
replaced) are printed as ``PROG: warning: MESSAGE``, without Python's source location.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
import warnings
from collections.abc import Callable, Iterator
from types import FrameType
from typing import Any, TextIO

INTERRUPTED_EXIT = 130
"""Exit code of an interrupted command (128 + SIGINT, as shells report Ctrl-C)."""


def _raise_interrupt(signum: int, frame: FrameType | None) -> None:
    raise KeyboardInterrupt(f"signal {signum}")


@contextlib.contextmanager
def signal_handled(signum: int, handler: Any) -> Iterator[None]:
    """Within the block, ``handler`` (a function or ``signal.SIG_IGN``) handles ``signum``; the
    previous handler is restored after it. No-op outside the main thread (only it receives
    signals in Python)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signum, handler)
    try:
        yield
    finally:
        signal.signal(signum, previous)


def sigterm_as_interrupt() -> contextlib.AbstractContextManager[None]:
    """Within the block, SIGTERM raises :class:`KeyboardInterrupt` in the main thread (no-op
    outside the main thread)."""
    return signal_handled(signal.SIGTERM, _raise_interrupt)


@contextlib.contextmanager
def plain_warnings(prog: str) -> Iterator[None]:
    """Within the block, a warning is one line ``PROG: warning: MESSAGE`` on standard error
    (Python's default names the module and line that warned and repeats its source)."""

    def show(
        message: Warning | str,
        category: type[Warning],
        filename: str,
        lineno: int,
        file: TextIO | None = None,
        line: str | None = None,
    ) -> None:
        print(f"{prog}: warning: {message}", file=sys.stderr if file is None else file)

    with warnings.catch_warnings():
        warnings.showwarning = show
        yield


def run_command(prog: str, command: Callable[[], int]) -> int:
    """Run ``command()`` with :func:`plain_warnings`; on Ctrl-C or SIGTERM print
    ``PROG: interrupted`` and return 130."""
    try:
        with sigterm_as_interrupt(), plain_warnings(prog):
            return command()
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return INTERRUPTED_EXIT
