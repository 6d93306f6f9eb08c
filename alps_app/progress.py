"""The one progress/cancel protocol of long work in the core (no Qt).

Every long-running core function (processing, propagation, tracing many layers, simulation,
Monte Carlo, identification, replay) takes an optional ``task: Task | None`` keyword argument and

* calls ``task.progress(fraction, message)`` with the fraction of the work done in [0, 1] and a
  short status text, as often as it likes;
* calls ``task.check()`` between steps, which raises :class:`Cancelled` once someone asked the
  work to stop (``task.cancelled`` reads the same flag without raising).

A caller that wants no progress passes nothing: :func:`ensure_task` turns ``None`` into a silent
task. The GUI adapts this protocol once (a worker thread that forwards ``progress`` to a progress
bar and sets ``cancel()`` from a button); the command line prints or ignores it. Use
:meth:`Task.sub` to hand a slice of the fraction range to a sub-step, so nested work reports one
monotone fraction.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

from alps_app.errors import ALPSError

__all__ = ["Cancelled", "Task", "ensure_task"]


class Cancelled(ALPSError):
    """Raised by :meth:`Task.check` after the work was asked to stop."""


class Task:
    """Progress reporting and cooperative cancellation of one piece of long work.

    Parameters
    ----------
    on_progress
        Called as ``on_progress(fraction, message)`` by :meth:`progress`; ``None`` discards.
    """

    def __init__(self, on_progress: Callable[[float, str], None] | None = None) -> None:
        self._on_progress = on_progress
        self._cancel = threading.Event()
        self._offset = 0.0
        self._scale = 1.0
        self._parent: Task | None = None

    # -- reporting -------------------------------------------------------------------------
    def progress(self, fraction: float, message: str = "") -> None:
        """Report that ``fraction`` (0..1) of this task's work is done."""
        f = min(max(float(fraction), 0.0), 1.0)
        if self._parent is not None:
            self._parent.progress(self._offset + self._scale * f, message)
        elif self._on_progress is not None:
            self._on_progress(f, message)

    def sub(self, start: float, stop: float) -> Task:
        """A child task whose 0..1 maps to ``start..stop`` of this one; it shares the cancel."""
        child = Task()
        child._parent = self
        child._offset = float(start)
        child._scale = float(stop) - float(start)
        child._cancel = self._cancel
        return child

    # -- cancellation ------------------------------------------------------------------------
    def cancel(self) -> None:
        """Ask the work to stop at its next :meth:`check` (thread-safe)."""
        self._cancel.set()

    @property
    def cancelled(self) -> bool:
        """True once :meth:`cancel` was called."""
        return self._cancel.is_set()

    def check(self, what: str = "work") -> None:
        """Raise :class:`Cancelled` if the work was asked to stop."""
        if self._cancel.is_set():
            raise Cancelled(f"{what} cancelled")


def ensure_task(task: Task | None) -> Task:
    """``task`` itself, or a silent task that is never cancelled."""
    return task if task is not None else Task()
