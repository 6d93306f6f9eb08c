"""The radargram image view: one or more adjacent files, their layers, and mouse interaction.

Scene coordinates are always *transect trace index* (x, the files of a transect laid side by side)
and *row* (y, 0-based sample row of ``Radargram.data``), so a click maps straight to a trace and a
sample. The axes only *label* those coordinates in the unit the user chose: trace number or
along-track distance (km) horizontally, sample, two-way time (ns) or depth (m) vertically.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QPoint, QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QColor
from PySide6.QtWidgets import QGraphicsRectItem, QWidget

from alps_app.depth import DepthModel
from alps_app.gui.decimated_image import DecimatedImage
from alps_app.gui.depth_control import model_name
from alps_app.io.radargram import Radargram

COLORMAPS: dict[str, tuple[str, bool]] = {
    "grey": ("", False),
    "grey (inverted)": ("", True),
    "viridis": ("viridis", False),
    "magma": ("magma", False),
    "diverging": ("CET-D1", False),
}
"""Colour maps offered for the radargram: name -> (pyqtgraph map name, reversed)."""

X_AXIS_MODES = ("trace", "distance")
Y_AXIS_MODES = ("sample", "twtt", "depth")


def colormap(name: str) -> pg.ColorMap:
    """The pyqtgraph colour map called ``name`` in :data:`COLORMAPS` (grey when unknown)."""
    source, reverse = COLORMAPS.get(name, COLORMAPS["grey"])
    if source:
        cmap = pg.colormap.get(source)
    else:
        cmap = pg.ColorMap([0.0, 1.0], [(0, 0, 0), (255, 255, 255)])
    if reverse:
        cmap.reverse()
    return cmap


def robust_levels(
    rg: Radargram, low_pct: float = 2.0, high_pct: float = 98.0
) -> tuple[float, float]:
    """Display levels (amplitude) from percentiles of the middle trace, as ALPS sets its contrast.

    Falls back to the whole image when the middle trace is constant or not finite.
    """
    middle = rg.data[:, rg.n_traces // 2]
    for values in (middle, rg.data):
        finite = values[np.isfinite(values)]
        if finite.size:
            lo, hi = np.percentile(finite, [low_pct, high_pct])
            if hi > lo:
                return float(lo), float(hi)
    return 0.0, 1.0


@dataclass(frozen=True)
class Section:
    """One file of the transect as displayed: its radargram and the x offset of its trace 0."""

    radargram: Radargram
    x_offset: int
    distance_offset_m: float = 0.0

    @property
    def x_end(self) -> int:
        """One past the last transect trace index of this section."""
        return self.x_offset + self.radargram.n_traces


@dataclass(frozen=True)
class LayerCurve:
    """What the view draws for one layer (x in transect trace index, picks in rows, -1 = none)."""

    key: object
    name: str
    color: tuple[int, int, int]
    x: np.ndarray
    picks: np.ndarray
    low_confidence: np.ndarray
    visible: bool = True
    highlighted: bool = False


class MappedAxis(pg.AxisItem):
    """An axis whose ticks are placed and labelled in a display unit mapped from scene units.

    ``forward`` maps scene coordinates to display values and ``inverse`` back; both must be
    monotonically increasing. Ticks are chosen at round display values.
    """

    def __init__(self, orientation: str, **kwargs) -> None:
        super().__init__(orientation, **kwargs)
        self._forward: Callable[[np.ndarray], np.ndarray] | None = None
        self._inverse: Callable[[np.ndarray], np.ndarray] | None = None
        self.enableAutoSIPrefix(False)

    def set_mapping(
        self,
        forward: Callable[[np.ndarray], np.ndarray] | None,
        inverse: Callable[[np.ndarray], np.ndarray] | None,
    ) -> None:
        """Use ``forward``/``inverse`` to convert scene <-> display units (None: identity)."""
        self._forward, self._inverse = forward, inverse
        self.picture = None
        self.update()

    def tickValues(self, minVal: float, maxVal: float, size: float):
        if self._forward is None:
            return super().tickValues(minVal, maxVal, size)
        lo, hi = self._forward(np.array([minVal, maxVal], dtype=float))
        if not (np.isfinite(lo) and np.isfinite(hi)) or hi <= lo:
            return []
        levels = super().tickValues(float(lo), float(hi), size)
        return [(spacing, list(self._inverse(np.asarray(v, dtype=float)))) for spacing, v in levels]

    def tickStrings(self, values, scale, spacing):
        if self._forward is None or not len(values):
            return super().tickStrings(values, scale, spacing)
        shown = self._forward(np.asarray(values, dtype=float))
        spacing_shown = np.diff(shown).min() if len(shown) > 1 else abs(shown[0]) or 1.0
        decimals = int(max(0, np.ceil(-np.log10(max(spacing_shown, 1e-12)) + 0.3)))
        return [f"{v:.{decimals}f}" for v in shown]


class PickViewBox(pg.ViewBox):
    """A ViewBox that can hand left-button drags to the application instead of panning.

    ``drag_handler`` is asked at the start of each left drag whether it takes it
    (``drag_handler(x, y) -> bool``, data coordinates); if so the drag emits ``dragMoved`` and
    ``dragFinished`` instead of panning the view.
    """

    dragMoved = Signal(float, float, float, float)
    dragFinished = Signal(float, float, float, float)

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.drag_handler: Callable[[float, float], bool] | None = None
        self._dragging = False

    def mouseDragEvent(self, ev, axis=None) -> None:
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
            self.dragFinished.emit(*args)
        else:
            self.dragMoved.emit(*args)


class RadargramView(pg.PlotWidget):
    """Radargram image(s) with layer curves, low-confidence markers and a selection box.

    Signals
    -------
    clicked(x, y, button, modifiers)
        A mouse click at data coordinates (transect trace index, row).
    cursorMoved(x, y)
        The mouse moved to data coordinates (x, y).
    """

    clicked = Signal(float, float, object, object)
    cursorMoved = Signal(float, float)

    def __init__(self, parent: QWidget | None = None) -> None:
        self.x_axis = MappedAxis("bottom")
        self.y_axis = MappedAxis("left")
        self.viewbox = PickViewBox()
        super().__init__(
            parent=parent,
            background="w",
            viewBox=self.viewbox,
            axisItems={"bottom": self.x_axis, "left": self.y_axis},
        )
        item = self.getPlotItem()
        item.invertY(True)
        item.hideButtons()
        for axis in (self.x_axis, self.y_axis):
            axis.setPen("k")
            axis.setTextPen("k")
        self.sections: list[Section] = []
        self._images: list[DecimatedImage] = []
        self._borders: list[pg.InfiniteLine] = []
        self._curves: dict[object, tuple[pg.PlotDataItem, pg.ScatterPlotItem]] = {}
        self._colormap = colormap("grey")
        self._levels = (0.0, 1.0)
        self.x_mode = "trace"
        self.y_mode = "sample"
        self.depth_model: DepthModel | None = None
        self.current: Section | None = None
        self._box = QGraphicsRectItem()
        self._box.setPen(pg.mkPen((255, 200, 0), width=2, style=Qt.PenStyle.DashLine))
        self._box.setBrush(QColor(255, 200, 0, 40))
        self._box.setZValue(20)
        self._box.setVisible(False)
        self.viewbox.addItem(self._box, ignoreBounds=True)
        self._marker = pg.ScatterPlotItem(
            size=14, symbol="+", pen=pg.mkPen((255, 60, 200), width=3), brush=None
        )
        self._marker.setZValue(30)
        self.addItem(self._marker, ignoreBounds=True)
        self.viewbox.sigRangeChanged.connect(self._update_images)
        self.viewbox.sigResized.connect(self._update_images)
        self.scene().sigMouseClicked.connect(self._on_click)
        self.scene().sigMouseMoved.connect(self._on_move)

    # --- content ------------------------------------------------------------------------------
    def set_sections(self, sections: Sequence[Section], current: Section) -> None:
        """Show ``sections`` side by side; axes (time/depth) follow the ``current`` one."""
        for image in self._images:
            self.removeItem(image.item)
        for line in self._borders:
            self.removeItem(line)
        self._images, self._borders = [], []
        self.sections = list(sections)
        self.current = current
        for section in self.sections:
            image = DecimatedImage(section.radargram.data, section.x_offset)
            image.item.setColorMap(self._colormap)
            self.addItem(image.item, ignoreBounds=True)
            self._images.append(image)
            if section.x_offset > 0:
                border = pg.InfiniteLine(
                    pos=section.x_offset - 0.5,
                    angle=90,
                    pen=pg.mkPen((255, 80, 80), width=1, style=Qt.PenStyle.DashLine),
                )
                self.addItem(border, ignoreBounds=True)
                self._borders.append(border)
        self._update_axes()
        self._update_images()

    def _update_images(self, *_args: object) -> None:
        """Redraw the visible part of every section at screen resolution."""
        rect = self.viewbox.viewRect()
        px_w, px_h = self.pixel_size()
        for image in self._images:
            image.update(rect, px_w, px_h, self._levels)

    def show_current(self) -> None:
        """Zoom to the full extent of the current section."""
        if self.current is None:
            return
        rg = self.current.radargram
        self.getPlotItem().setRange(
            xRange=(self.current.x_offset - 0.5, self.current.x_end - 0.5),
            yRange=(-0.5, rg.n_samples - 0.5),
            padding=0,
        )

    def set_layers(self, curves: Sequence[LayerCurve]) -> None:
        """Draw ``curves`` (replacing those drawn before)."""
        keep = {c.key for c in curves}
        for key in [k for k in self._curves if k not in keep]:
            line, marks = self._curves.pop(key)
            self.removeItem(line)
            self.removeItem(marks)
        for c in curves:
            if c.key not in self._curves:
                line = pg.PlotDataItem(connect="finite", clipToView=True, autoDownsample=True)
                marks = pg.ScatterPlotItem(symbol="o", size=4, pxMode=True)
                line.setZValue(5)
                marks.setZValue(6)
                self.addItem(line)
                self.addItem(marks)
                self._curves[c.key] = (line, marks)
            line, marks = self._curves[c.key]
            y = np.where(c.picks >= 0, c.picks, np.nan).astype(float)
            width = 4 if c.highlighted else 2
            line.setData(np.asarray(c.x, dtype=float), y)
            line.setPen(pg.mkPen(c.color, width=width))
            line.setShadowPen(pg.mkPen("w", width=width + 3) if c.highlighted else None)
            low = np.asarray(c.low_confidence, dtype=bool) & (c.picks >= 0)
            marks.setData(
                np.asarray(c.x, dtype=float)[low],
                y[low],
                pen=pg.mkPen((230, 0, 0), width=1),
                brush=pg.mkBrush(255, 255, 255, 160),
            )
            line.setVisible(c.visible)
            marks.setVisible(c.visible)

    def curve_item(self, key: object) -> pg.PlotDataItem | None:
        """The line drawn for layer ``key`` (None if not drawn)."""
        pair = self._curves.get(key)
        return None if pair is None else pair[0]

    def set_box(self, x0: float, y0: float, x1: float, y1: float) -> None:
        """Show the selection box with corners (x0, y0) and (x1, y1) in data coordinates."""
        self._box.setRect(QRectF(QPointF(x0, y0), QPointF(x1, y1)).normalized())
        self._box.setVisible(True)

    def clear_box(self) -> None:
        self._box.setVisible(False)

    def set_marker(self, point: tuple[float, float] | None) -> None:
        """Mark one point (a chosen seed or a point about to move); None hides the marker."""
        self._marker.setData(
            [] if point is None else [point[0]], [] if point is None else [point[1]]
        )

    # --- appearance ---------------------------------------------------------------------------
    def set_colormap(self, name: str) -> None:
        """Use colour map ``name`` (see :data:`COLORMAPS`)."""
        self._colormap = colormap(name)
        for image in self._images:
            image.item.setColorMap(self._colormap)

    @property
    def levels(self) -> tuple[float, float]:
        """Amplitudes shown as the lowest and highest colour."""
        return self._levels

    def set_levels(self, low: float, high: float) -> None:
        self._levels = (float(low), float(high))
        for image in self._images:
            image.item.setLevels(self._levels)

    def set_axis_modes(self, x_mode: str, y_mode: str) -> None:
        """Label x as ``"trace"``/``"distance"`` and y as ``"sample"``/``"twtt"``/``"depth"``."""
        if x_mode not in X_AXIS_MODES or y_mode not in Y_AXIS_MODES:
            raise ValueError(f"unknown axis mode {x_mode!r}/{y_mode!r}")
        self.x_mode, self.y_mode = x_mode, y_mode
        self._update_axes()

    def _update_axes(self) -> None:
        item = self.getPlotItem()
        if self.x_mode == "distance" and self.has_distance():
            xs, km = self.distance_table()
            self.x_axis.set_mapping(lambda v: np.interp(v, xs, km), lambda v: np.interp(v, km, xs))
            item.setLabel("bottom", "Along-track distance (km)", color="k")
        else:
            self.x_axis.set_mapping(None, None)
            item.setLabel("bottom", "Trace number", color="k")
        rg = None if self.current is None else self.current.radargram
        if rg is None or self.y_mode == "sample":
            self.y_axis.set_mapping(None, None)
            item.setLabel("left", "Sample", color="k")
            return
        t0 = rg.time_zero_sample
        if self.y_mode == "depth" and self.depth_model is not None:
            self._set_model_depth_axis(rg, t0)
            return
        if self.y_mode == "twtt":
            scale, label = rg.sample_interval_ns, "Two-way travel time (ns)"
        else:
            scale = rg.sample_interval_ns * rg.velocity_m_per_ns / 2.0
            label = f"Depth (m, relative permittivity {rg.permittivity:g})"
        self.y_axis.set_mapping(lambda v: (v - t0) * scale, lambda v: v / scale + t0)
        item.setLabel("left", label, color="k")

    def set_depth_model(self, model: DepthModel | None) -> None:
        """Label the depth axis through ``model`` (None: the radargram's permittivity)."""
        self.depth_model = model
        self._update_axes()

    def _set_model_depth_axis(self, rg: Radargram, t0: float) -> None:
        """Depth axis through :attr:`depth_model` (monotone: inverted by interpolation)."""
        model, dt = self.depth_model, rg.sample_interval_ns
        rows = np.arange(-rg.n_samples, 2 * rg.n_samples + 1, dtype=float)
        depth = model.depth_m((rows - t0) * dt)
        self.y_axis.set_mapping(
            lambda v: model.depth_m((np.asarray(v, float) - t0) * dt),
            lambda v: np.interp(v, depth, rows),
        )
        self.getPlotItem().setLabel("left", f"Depth (m, {model_name(model)})", color="k")

    # --- coordinates --------------------------------------------------------------------------
    def has_distance(self) -> bool:
        """True when every displayed section has along-track distances."""
        return bool(self.sections) and all(
            np.isfinite(s.radargram.distance_m()).any() for s in self.sections
        )

    def distance_table(self) -> tuple[np.ndarray, np.ndarray]:
        """Transect trace index and along-track distance (km) of every displayed trace."""
        xs, km = [], []
        for s in self.sections:
            d = s.radargram.distance_m()
            idx = np.arange(d.size, dtype=float)
            ok = np.isfinite(d)
            d = np.interp(idx, idx[ok], d[ok])
            xs.append(idx + s.x_offset)
            km.append((d + s.distance_offset_m) / 1000.0)
        x, k = np.concatenate(xs), np.maximum.accumulate(np.concatenate(km))
        return x, k

    def section_at(self, x: float) -> Section | None:
        """The displayed section holding transect trace index ``x`` (rounded)."""
        xi = int(round(x))
        return next((s for s in self.sections if s.x_offset <= xi < s.x_end), None)

    def pixel_size(self) -> tuple[float, float]:
        """Size of one screen pixel in data units (traces, rows)."""
        size = self.viewbox.viewPixelSize()
        return float(size[0]), float(size[1])

    def data_to_widget(self, x: float, y: float) -> QPoint:
        """Widget (viewport) position of data point (x, y), for mouse events."""
        scene = self.viewbox.mapViewToScene(QPointF(x, y))
        return self.mapFromScene(scene)

    def _on_click(self, ev) -> None:
        if not self.viewbox.sceneBoundingRect().contains(ev.scenePos()):
            return
        p = self.viewbox.mapSceneToView(ev.scenePos())
        self.clicked.emit(p.x(), p.y(), ev.button(), ev.modifiers())

    def _on_move(self, scene_pos: QPointF) -> None:
        if self.viewbox.sceneBoundingRect().contains(scene_pos):
            p = self.viewbox.mapSceneToView(scene_pos)
            self.cursorMoved.emit(p.x(), p.y())
