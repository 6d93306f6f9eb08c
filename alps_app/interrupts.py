"""Ctrl-C and SIGTERM in the command-line programs: a clean stop, never a traceback.

SIGTERM (``kill PID``, a batch system's time limit) normally ends Python at once, so writers
cannot remove their temporary files; :func:`run_command` turns it into the same
:class:`KeyboardInterrupt` as Ctrl-C while a command runs, so every ``finally`` runs (the
atomic writers remove their temporaries), and reports either as one line on standard error
with the shell's exit code 130.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from types import FrameType

INTERRUPTED_EXIT = 130
"""Exit code of an interrupted command (128 + SIGINT, as shells report Ctrl-C)."""


def _raise_interrupt(signum: int, frame: FrameType | None) -> None:
    raise KeyboardInterrupt(f"signal {signum}")


@contextlib.contextmanager
def sigterm_as_interrupt() -> Iterator[None]:
    """Within the block, SIGTERM raises :class:`KeyboardInterrupt` in the main thread (no-op
    outside the main thread or where SIGTERM cannot be handled)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _raise_interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def run_command(prog: str, command: Callable[[], int]) -> int:
    """Run ``command()``; on Ctrl-C or SIGTERM print ``PROG: interrupted`` and return 130."""
    try:
        with sigterm_as_interrupt():
            return command()
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return INTERRUPTED_EXIT
