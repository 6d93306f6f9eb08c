"""The layer lines and low-confidence markers of the radargram view, redrawn only when needed.

Each layer is a :class:`~alps_app.gui.decimated_curve.DecimatedCurve` (drawn at screen
resolution over the visible traces) and a scatter of its flagged traces (at most one marker per
block of traces a pixel wide). :meth:`LayerDrawing.set_layers` compares what it is given with
what is drawn and touches only the layers that changed, so dragging one point of one layer
redraws that layer alone.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QRectF
from PySide6.QtWidgets import QGraphicsItem

from alps_app.gui.decimated_curve import DecimatedCurve, thin_indices


class ReviewMarks(pg.ScatterPlotItem):
    """The low-confidence markers of one layer: a scatter whose bounding rectangle is kept until
    its points or the view change.

    Qt asks every item under the mouse for its bounding rectangle at each mouse event (hover and
    click dispatch, several times per event); a scatter computes it from its device transform
    each time, so with 36 layers a click spent about 25 ms there.
    """

    def __init__(self) -> None:
        super().__init__(symbol="o", size=4)
        self._rect: tuple[tuple, QRectF] | None = None

    def prepareGeometryChange(self) -> None:  # noqa: N802 (Qt name)
        """Forget the kept rectangle (called by pyqtgraph when the points or the view change)."""
        self._rect = None
        super().prepareGeometryChange()

    def boundingRect(self) -> QRectF:  # noqa: N802 (Qt name)
        """The scatter's rectangle, recomputed only after a change of points or view."""
        key = (len(self.data), self._maxSpotPxWidth, self._maxSpotWidth)
        if self._rect is None or self._rect[0] != key:
            self._rect = (key, super().boundingRect())
        return self._rect[1]


@dataclass
class _Drawn:
    """What is drawn for one layer, and the state it was drawn from."""

    curve: DecimatedCurve
    marks: ReviewMarks
    style: tuple = ()
    picks: np.ndarray | None = None
    flagged: np.ndarray | None = None
    marks_shown: tuple | None = None


class LayerDrawing:
    """Layer curves of a view; ``add(item)`` and ``remove(item)`` put items in its scene."""

    def __init__(self, add: Callable[[object], None], remove: Callable[[object], None]) -> None:
        self._add, self._remove = add, remove
        self._drawn: dict[object, _Drawn] = {}
        self._view: tuple[QRectF, float] | None = None

    def set_layers(self, curves: Sequence) -> None:
        """Draw ``curves`` (:class:`~alps_app.gui.radargram_view.LayerCurve`), replacing the
        layers drawn before; unchanged layers are left as they are."""
        keep = {c.key for c in curves}
        for key in [k for k in self._drawn if k not in keep]:
            drawn = self._drawn.pop(key)
            self._remove(drawn.curve.item)
            self._remove(drawn.marks)
        for c in curves:
            drawn = self._drawn.get(c.key)
            if drawn is None:
                drawn = _Drawn(DecimatedCurve(z=5), ReviewMarks())
                # unchanged layers are copied from a pixmap while another one is dragged
                drawn.curve.item.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)
                drawn.marks.setZValue(6)
                self._add(drawn.curve.item)
                self._add(drawn.marks)
                self._drawn[c.key] = drawn
            self._draw(drawn, c)

    def _draw(self, drawn: _Drawn, c) -> None:
        x0 = int(c.x[0]) if len(c.x) else 0
        style = (c.color, c.highlighted, c.visible, x0)
        if style != drawn.style:
            width = 4 if c.highlighted else 2
            drawn.curve.item.setPen(pg.mkPen(c.color, width=width))
            drawn.curve.item.setShadowPen(pg.mkPen("w", width=width + 3) if c.highlighted else None)
            drawn.curve.item.setVisible(c.visible)
            drawn.marks.setVisible(c.visible)
        picks = np.asarray(c.picks)
        if style[3:] != drawn.style[3:] or not _same(picks, drawn.picks):
            drawn.curve.set_data(x0, np.where(picks >= 0, picks, np.nan))
            drawn.picks = picks.copy()
        flagged = np.flatnonzero(np.asarray(c.low_confidence, bool) & (picks >= 0))
        if style[3:] != drawn.style[3:] or not _same(flagged, drawn.flagged):
            drawn.flagged = flagged
            drawn.marks_shown = None
        drawn.style = style
        if self._view is not None:
            self._update_one(drawn, *self._view)

    def update(self, view: QRectF, pixel_w: float) -> None:
        """Redraw the visible part of every layer for pixels ``pixel_w`` traces wide."""
        self._view = (QRectF(view), pixel_w)
        for drawn in self._drawn.values():
            self._update_one(drawn, view, pixel_w)

    def _update_one(self, drawn: _Drawn, view: QRectF, pixel_w: float) -> None:
        key = drawn.curve.update(view, pixel_w)
        if key == drawn.marks_shown:
            return
        step, lo, hi = key
        x0, flagged = drawn.style[3], drawn.flagged
        inside = flagged[np.searchsorted(flagged, lo) : np.searchsorted(flagged, hi)]
        shown = thin_indices(inside, step)
        drawn.marks_shown = key
        if shown.size == 0 and len(drawn.marks.data) == 0:
            return
        drawn.marks.setData(
            (shown + x0).astype(float),
            drawn.picks[shown].astype(float),
            pen=pg.mkPen((230, 0, 0), width=1),
            brush=pg.mkBrush(255, 255, 255, 160),
        )

    def curve_item(self, key: object) -> pg.PlotCurveItem | None:
        """The line drawn for layer ``key`` (None if not drawn)."""
        drawn = self._drawn.get(key)
        return None if drawn is None else drawn.curve.item


def _same(a: np.ndarray, b: np.ndarray | None) -> bool:
    return b is not None and a.shape == b.shape and bool(np.array_equal(a, b))
