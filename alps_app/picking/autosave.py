"""When to write the recovery file: a short delay after an edit, and a maximum wait.

Autosaving right after every edit would write during a drag; waiting for a pause alone never
writes while the user keeps editing (one edit a second forever). :class:`AutosavePolicy` asks
for the recovery file :attr:`~AutosavePolicy.delay_s` after the last edit, but never later than
:attr:`~AutosavePolicy.max_wait_s` after the first edit that is not autosaved yet. It only does
arithmetic on times the caller passes (seconds of a monotonic clock), so the GUI drives it with
a timer and tests with a fake clock.
"""

from __future__ import annotations

from alps_app.errors import ALPSParameterError

AUTOSAVE_DELAY_S = 1.5
"""Pause after the last edit before the recovery file is written (s)."""

AUTOSAVE_MAX_WAIT_S = 5.0
"""Longest time an edit stays without a recovery file while edits continue (s)."""


class AutosavePolicy:
    """Due time of the next autosave from the times of the edits.

    Parameters
    ----------
    delay_s
        Quiet time after the last edit (s).
    max_wait_s
        Upper bound of the wait after the first unsaved edit (s), at least ``delay_s``.
    """

    def __init__(
        self, delay_s: float = AUTOSAVE_DELAY_S, max_wait_s: float = AUTOSAVE_MAX_WAIT_S
    ) -> None:
        if not (0.0 <= delay_s <= max_wait_s):
            raise ALPSParameterError(
                f"autosave needs 0 <= delay ({delay_s} s) <= maximum wait ({max_wait_s} s)"
            )
        self.delay_s = float(delay_s)
        self.max_wait_s = float(max_wait_s)
        self._first: float | None = None
        self._last: float | None = None

    @property
    def pending(self) -> bool:
        """True when there are edits that no autosave has covered yet."""
        return self._first is not None

    def edited(self, now: float) -> float:
        """Record an edit at ``now``; returns the seconds from ``now`` until the autosave."""
        if self._first is None:
            self._first = now
        self._last = now
        return self.due_in(now)

    def due_in(self, now: float) -> float:
        """Seconds from ``now`` until the autosave is due (0 when overdue, inf when none)."""
        if self._first is None or self._last is None:
            return float("inf")
        due = min(self._last + self.delay_s, self._first + self.max_wait_s)
        return max(due - now, 0.0)

    def saved(self) -> None:
        """The recovery files were written: the next edit starts a new wait."""
        self._first = self._last = None
