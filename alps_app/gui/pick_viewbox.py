"""The radargram's ViewBox: left drags go to the application (point drags) or zoom to a box.

Mouse moves of an application drag are throttled to the frame: the first move is handed on at
once, later ones at most every :data:`FRAME_MS` with the latest position (moves in between are
merged), so a slow machine never queues edits behind the mouse; the release always carries the
final position.
"""

from __future__ import annotations

from collections.abc import Callable

import pyqtgraph as pg
from PySide6.QtCore import QPointF, QRectF, Qt, QTimer, Signal

FRAME_MS = 16
"""Shortest time between two moves of an application drag handed on (one frame at 60 Hz)."""


class PickViewBox(pg.ViewBox):
    """A ViewBox that can hand left-button drags to the application instead of panning.

    ``drag_handler`` is asked at the start of each left drag whether it takes it
    (``drag_handler(x, y) -> bool``, data coordinates); if so the drag emits ``dragMoved``
    (throttled to :data:`FRAME_MS`) and ``dragFinished`` instead of panning the view.
    """

    dragMoved = Signal(float, float, float, float)
    dragFinished = Signal(float, float, float, float)

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.drag_handler: Callable[[float, float], bool] | None = None
        self._dragging = False
        self.box_zoom_armed = False
        self._zooming = False
        self._pending: tuple[float, float, float, float] | None = None
        self._frame = QTimer(self, singleShot=True, interval=FRAME_MS)
        self._frame.timeout.connect(self._hand_on)

    def mouseDragEvent(self, ev, axis=None) -> None:
        if ev.button() == Qt.MouseButton.LeftButton and axis is None:
            if ev.isStart():
                shift = bool(ev.modifiers() & Qt.KeyboardModifier.ShiftModifier)
                self._zooming = self.box_zoom_armed or shift
            if self._zooming:
                return self._box_zoom(ev)
        if ev.button() != Qt.MouseButton.LeftButton or self.drag_handler is None:
            return super().mouseDragEvent(ev, axis)
        start = self.mapSceneToView(ev.buttonDownScenePos())
        if ev.isStart():
            self._dragging = bool(self.drag_handler(start.x(), start.y()))
        if not self._dragging:
            return super().mouseDragEvent(ev, axis)
        ev.accept()
        now = self.mapSceneToView(ev.scenePos())
        args = (start.x(), start.y(), now.x(), now.y())
        if ev.isFinish():
            self._dragging = False
            self._frame.stop()
            self._pending = None
            self.dragFinished.emit(*args)
        else:
            self._pending = args
            if not self._frame.isActive():
                self._hand_on()

    def _hand_on(self) -> None:
        """Emit the latest move of the drag (if any) and wait a frame before the next one."""
        if self._pending is not None:
            args, self._pending = self._pending, None
            self._frame.start()
            self.dragMoved.emit(*args)

    def _box_zoom(self, ev) -> None:
        """Draw the zoom rectangle while dragging; zoom to it on release (one shot when armed)."""
        ev.accept()
        if not ev.isFinish():
            self.updateScaleBox(ev.buttonDownPos(), ev.pos())
            return
        self.rbScaleBox.hide()
        rect = QRectF(QPointF(ev.buttonDownPos(ev.button())), QPointF(ev.pos())).normalized()
        self._zooming = self.box_zoom_armed = False
        if rect.width() > 2 and rect.height() > 2:
            self.showAxRect(self.childGroup.mapRectFromParent(rect), padding=0)
