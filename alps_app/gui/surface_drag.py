"""Dragging the surface pick in *move* mode: the line is redrawn along the mouse's path.

A left drag that starts near the surface line (and not near a layer) of the current file
redraws the surface over every trace the mouse passes, along the straight line between
successive mouse positions, as one undoable :class:`~alps_app.picking.surface_edit.EditSurface`
step per drag. In *modify* mode the surface is retraced over a box like a layer
(:class:`~alps_app.picking.surface_edit.RetraceSurface`, chosen by the picking interaction with
:meth:`SurfaceDrag.near`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from alps_app.picking.surface_edit import EditSurface, swept_rows

TOLERANCE_PX = 6.0
"""How close (screen pixels) to the surface line a drag must start to take it."""


class SurfaceDrag:
    """The surface drag of a picking view; ``host`` is the picking tab (push, current file)."""

    def __init__(self, view: Any, host: Any) -> None:
        self.view, self.host = view, host
        self.active = False
        self._last: tuple[int, float] | None = None
        self._drags = 0

    def _local(self, x: float) -> int | None:
        layerset = self.host.current_layerset()
        if layerset is None:
            return None
        trace = int(round(x)) - self.host.current_offset()
        return trace if 0 <= trace < layerset.n_traces else None

    def near(self, x: float, y: float) -> bool:
        """True when scene point (x, y) lies within :data:`TOLERANCE_PX` of the surface line."""
        trace = self._local(x)
        if trace is None:
            return False
        surface = self.host.current_layerset().ref.surface_rows()[trace]
        _, px_rows = self.view.pixel_size()
        return bool(abs(surface - y) <= TOLERANCE_PX * max(px_rows, 1e-9))

    def starts(self, x: float, y: float) -> bool:
        """Take the drag from scene point (x, y) when it is near the surface line."""
        trace = self._local(x)
        if trace is None or not self.near(x, y):
            return False
        self.active, self._last = True, (trace, float(y))
        self._drags += 1
        return True

    def moved(self, x: float, y: float) -> None:
        """Redraw the surface from the last mouse position to scene point (x, y)."""
        layerset = self.host.current_layerset()
        trace = int(np.clip(round(x) - self.host.current_offset(), 0, layerset.n_traces - 1))
        traces, rows = swept_rows(*self._last, trace, float(y))
        self.host.push(EditSurface(layerset, traces, rows, drag=self._drags))
        self._last = (trace, float(y))

    def finished(self, x: float, y: float) -> None:
        self.moved(x, y)
        self.active, self._last = False, None
        self.host.say("Surface edited (Ctrl+Z undoes); time and depth count from it.")
