"""Editing the surface pick by hand: one undoable command per drag or per retraced box.

The surface (the direct-wave pick from which two-way time and depth count, see
:mod:`alps_app.processing.surface`) is detected when a file is opened. The user may redraw it
over some traces, e.g. where the detection jumped to a multiple; the file then keeps the
edited surface (``RadargramRef.surface_edited``): processing maps it to the new traces instead
of detecting it again, and the session saves it. Like a layer, the surface can also be
retraced over a box of traces from a row clicked on the direct wave (:class:`RetraceSurface`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.picking.commands import Command
from alps_app.picking.layers import LayerSet
from alps_app.processing.surface import retrace_surface_rows


def swept_rows(
    from_trace: int, from_row: float, to_trace: int, to_row: float
) -> tuple[np.ndarray, np.ndarray]:
    """Traces from ``from_trace`` to ``to_trace`` (inclusive) and the rows of the straight line
    between the two points there: what a mouse step of a drag redraws."""
    if from_trace > to_trace:
        from_trace, from_row, to_trace, to_row = to_trace, to_row, from_trace, from_row
    traces = np.arange(int(from_trace), int(to_trace) + 1)
    if traces.size == 1:
        return traces, np.full(1, float(to_row))
    return traces, np.interp(traces, [from_trace, to_trace], [from_row, to_row])


class EditSurface(Command):
    """Set the surface row of some traces (a drag: consecutive steps with the same ``drag``
    number merge into one undo step).

    Parameters
    ----------
    traces, rows
        Traces and their new surface rows (clipped into the data; fractional rows allowed).
    drag
        Number of the drag the edit belongs to.
    text
        Name of the step in the undo history.
    """

    merge_id = 2

    def __init__(
        self,
        layerset: LayerSet,
        traces: Sequence[int] | np.ndarray,
        rows: Sequence[float] | np.ndarray,
        drag: int = 0,
        text: str = "Edit the surface",
    ) -> None:
        super().__init__(layerset, text)
        traces = np.atleast_1d(np.asarray(traces, np.int64))
        rows = np.broadcast_to(np.atleast_1d(np.asarray(rows, float)), traces.shape)
        n = layerset.n_traces
        if traces.size == 0 or traces.min() < 0 or traces.max() >= n:
            raise ALPSParameterError(f"surface traces must lie in 0..{n - 1}")
        if not np.isfinite(rows).all():
            raise ALPSParameterError("surface rows must be finite")
        top = (layerset.ref.n_samples or np.inf) - 1
        self.traces, self.drag = traces, drag
        self._new = np.clip(rows, 0.0, top)
        self._old = layerset.ref.surface_rows()[traces].copy()
        self._old_edited = layerset.ref.surface_edited

    def do(self) -> None:
        self.layerset.set_surface(self.traces, self._new, edited=True)

    def undo(self) -> None:
        self.layerset.set_surface(self.traces, self._old, edited=self._old_edited)

    def merge_with(self, other: Command) -> bool:
        if not (
            isinstance(other, EditSurface)
            and other.layerset is self.layerset
            and other.drag == self.drag
        ):
            return False
        old = dict(zip(other.traces.tolist(), other._old.tolist()))
        old.update(zip(self.traces.tolist(), self._old.tolist()))  # the older value wins
        new = dict(zip(self.traces.tolist(), self._new.tolist()))
        new.update(zip(other.traces.tolist(), other._new.tolist()))
        self.traces = np.array(sorted(new), np.int64)
        self._old = np.array([old[t] for t in self.traces.tolist()])
        self._new = np.array([new[t] for t in self.traces.tolist()])
        return True


class RetraceSurface(EditSurface):
    """Detect the surface again over traces ``t0..t1`` (inclusive) near the row of a point
    clicked inside (:func:`~alps_app.processing.surface.retrace_surface_rows`): one undoable
    step, never merged with a drag.

    Raises
    ------
    ALPSParameterError
        The region leaves the file or does not contain the point.
    """

    merge_id = -1

    def __init__(
        self, layerset: LayerSet, region: tuple[int, int], seed: tuple[int, float]
    ) -> None:
        t0, t1 = sorted(int(t) for t in region)
        n = layerset.n_traces
        if not (0 <= t0 <= t1 < n) or not t0 <= int(seed[0]) <= t1:
            raise ALPSParameterError(
                f"surface retrace region {t0}..{t1} must lie in 0..{n - 1} and contain {seed}"
            )
        rows = retrace_surface_rows(layerset.require_radargram(), t0, t1, float(seed[1]))
        super().__init__(layerset, np.arange(t0, t1 + 1), rows, text="Retrace the surface")
        self.region = (t0, t1)
