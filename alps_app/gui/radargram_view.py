"""The radargram image view: one or more adjacent files, their layers, and mouse interaction.

Scene coordinates are always *transect trace index* (x, the files of a transect laid side by side)
and *row* (y, 0-based sample row of ``Radargram.data``), so a click maps straight to a trace and a
sample. The axes only *label* those coordinates in the unit the user chose: trace number or
along-track distance (km) horizontally, sample, two-way time (ns) or depth (m) vertically.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QPoint, QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QColor
from PySide6.QtWidgets import QGraphicsRectItem, QWidget

from alps_app.depth import DepthModel
from alps_app.gui.decimated_curve import DecimatedCurve
from alps_app.gui.decimated_image import DecimatedImage
from alps_app.gui.depth_control import model_name
from alps_app.gui.display_cache import DisplayCache
from alps_app.gui.layer_drawing import LayerDrawing
from alps_app.gui.mapped_axis import MappedAxis
from alps_app.gui.pick_viewbox import PickViewBox
from alps_app.io.radargram import Radargram
from alps_app.processing.display import DisplayTransform
from alps_app.processing.display_pyramid import DisplayPyramid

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
        self._layers = LayerDrawing(lambda i: self.addItem(i, ignoreBounds=True), self.removeItem)
        self._colormap = colormap("grey")
        self._display = DisplayTransform()
        self._surfaces: list[np.ndarray] = []
        self._levels: list[tuple[float, float]] = []
        self._cache = DisplayCache()
        self._surface_lines: list[DecimatedCurve] = []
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
        self._pending = pg.ScatterPlotItem(
            size=16, symbol="o", pen=pg.mkPen((255, 140, 0), width=2.5), brush=None
        )
        self._pending.setZValue(31)
        self.addItem(self._pending, ignoreBounds=True)
        self.viewbox.sigRangeChanged.connect(self._update_images)
        self.viewbox.sigResized.connect(self._update_images)
        self.scene().sigMouseClicked.connect(self._on_click)
        self.scene().sigMouseMoved.connect(self._on_move)

    # --- content ------------------------------------------------------------------------------
    def set_sections(
        self,
        sections: Sequence[Section],
        current: Section,
        surfaces: Sequence[np.ndarray] | None = None,
    ) -> None:
        """Show ``sections`` side by side; axes (time/depth) follow the ``current`` one.

        ``surfaces`` holds the surface row of every trace of each section (detected when
        None); two-way time and depth count from it and it is drawn as a dashed line.
        """
        for image in self._images:
            self.removeItem(image.item)
        for item in (*self._borders, *(line.item for line in self._surface_lines)):
            self.removeItem(item)
        self._images, self._borders, self._surface_lines = [], [], []
        self.sections = list(sections)
        self.current = current
        if surfaces is None:
            surfaces = [self._cache.surface(s.radargram) for s in self.sections]
        self._surfaces = [np.asarray(v, dtype=float) for v in surfaces]
        for section, surface in zip(self.sections, self._surfaces):
            if section.x_offset > 0:
                border = pg.InfiniteLine(
                    pos=section.x_offset - 0.5,
                    angle=90,
                    pen=pg.mkPen((255, 80, 80), width=2, style=Qt.PenStyle.DashLine),
                    label=section.radargram.sources[0].rsplit("/", 1)[-1]
                    if section.radargram.sources
                    else None,
                    labelOpts={"position": 0.03, "color": (255, 80, 80), "movable": False},
                )
                self.addItem(border, ignoreBounds=True)
                self._borders.append(border)
            line = DecimatedCurve(z=4)
            line.item.setPen(pg.mkPen((0, 200, 255), width=1, style=Qt.PenStyle.DashLine))
            line.set_data(section.x_offset, surface)
            self.addItem(line.item, ignoreBounds=True)
            self._surface_lines.append(line)
        self._rebuild_images()
        self._update_axes()

    def _rebuild_images(self) -> None:
        for image in self._images:
            self.removeItem(image.item)
        self._images, self._levels = [], []
        for section, surface in zip(self.sections, self._surfaces):
            pyramid, levels = self._cache.image(section.radargram, self._display, surface)
            image = DecimatedImage(pyramid, section.x_offset)
            image.item.setColorMap(self._colormap)
            self.addItem(image.item, ignoreBounds=True)
            self._images.append(image)
            self._levels.append(levels)
        self._update_images()

    def offer(
        self,
        rg: Radargram,
        surface: np.ndarray,
        entry: tuple[DisplayPyramid, tuple[float, float]],
    ) -> None:
        """Take the detected ``surface`` and the display ``entry`` of ``rg`` through the
        view's transform, computed elsewhere (a worker:
        :func:`~alps_app.gui.display_cache.display_entry`), so showing ``rg`` next costs no
        processing on the GUI thread."""
        self._cache.add_surface(rg, surface)
        self._cache.add(rg, self._display, surface, entry)

    def set_display(self, transform: DisplayTransform) -> None:
        """Draw every section through the display-only ``transform`` (data are not changed)."""
        if transform == self._display:
            return
        self._display = transform
        self._rebuild_images()

    @property
    def display(self) -> DisplayTransform:
        return self._display

    def _index_of(self, section: Section | None) -> int | None:
        """Position of ``section`` (by identity) among the displayed ones, or None."""
        return next((i for i, s in enumerate(self.sections) if s is section), None)

    def surface_of(self, section: Section) -> np.ndarray:
        """Surface row of every trace of a displayed section."""
        return self._surfaces[self._index_of(section)]

    def set_surface(self, section: Section, surface: np.ndarray) -> None:
        """Redraw the surface line of a displayed section (the axes count from it)."""
        index = self._index_of(section)
        self._surfaces[index] = np.asarray(surface, dtype=float)
        self._surface_lines[index].set_data(section.x_offset, self._surfaces[index])
        self._update_images()
        self._update_axes()

    def _update_images(self, *_args: object) -> None:
        """Redraw the visible part of every section at screen resolution."""
        rect = self.viewbox.viewRect()
        px_w, px_h = self.pixel_size()
        for image, levels in zip(self._images, self._levels):
            image.update(rect, px_w, px_h, levels)
        for line in self._surface_lines:
            line.update(rect, px_w)
        self._layers.update(rect, px_w)

    def show_current(self, axes: str = "xy") -> None:
        """Zoom to the full extent of the current section along ``axes`` (``"x"``, ``"y"`` or
        both; the other axis keeps its zoom)."""
        if self.current is None:
            return
        rg = self.current.radargram
        ranges = {}
        if "x" in axes:
            ranges["xRange"] = (self.current.x_offset - 0.5, self.current.x_end - 0.5)
        if "y" in axes:
            ranges["yRange"] = (-0.5, rg.n_samples - 0.5)
        self.getPlotItem().setRange(**ranges, padding=0)

    def set_layers(self, curves: Sequence[LayerCurve]) -> None:
        """Draw ``curves`` (replacing those drawn before; unchanged layers are not redrawn)."""
        self._layers.set_layers(curves)

    def curve_item(self, key: object) -> pg.PlotCurveItem | None:
        """The line drawn for layer ``key`` (None if not drawn)."""
        return self._layers.curve_item(key)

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

    def set_pending(self, points: Sequence[tuple[float, float]]) -> None:
        """Mark the seeds of the new layers still being traced (hollow orange circles)."""
        self._pending.setData([x for x, _ in points], [y for _, y in points])

    def pending_points(self) -> list[tuple[float, float]]:
        """The seeds marked as still being traced (view coordinates)."""
        x, y = self._pending.getData()
        return [(float(a), float(b)) for a, b in zip(x, y)]

    # --- appearance ---------------------------------------------------------------------------
    def set_colormap(self, name: str) -> None:
        """Use colour map ``name`` (see :data:`COLORMAPS`)."""
        self._colormap = colormap(name)
        for image in self._images:
            image.item.setColorMap(self._colormap)

    @property
    def levels(self) -> tuple[float, float]:
        """Amplitudes (after the display transform) of the current section's colour-map ends."""
        index = self._index_of(self.current)
        return (0.0, 1.0) if index is None else self._levels[index]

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
            self.x_axis.set_segments(
                [
                    (
                        -np.inf if i == 0 else s.x_offset - 0.5,
                        np.inf if i == len(self.sections) - 1 else s.x_end - 0.5,
                        lambda v, o=s.x_offset: v - o,
                        lambda v, o=s.x_offset: v + o,
                    )
                    for i, s in enumerate(self.sections)
                ]
            )
            item.setLabel("bottom", "Trace (of each file)", color="k")
        rg = None if self.current is None else self.current.radargram
        if rg is None or self.y_mode == "sample":
            self.y_axis.set_mapping(lambda v: v, lambda v: v)
            item.setLabel("left", "Sample (row of the data)", color="k")
            return
        t0 = self.axis_surface_row()
        if self.y_mode == "depth" and self.depth_model is not None:
            self._set_model_depth_axis(rg, t0)
            return
        if self.y_mode == "twtt":
            scale, label = rg.sample_interval_ns, "Two-way time below the surface (ns)"
        else:
            scale = rg.sample_interval_ns * rg.velocity_m_per_ns / 2.0
            label = f"Depth below the surface (m, relative permittivity {rg.permittivity:g})"
        self.y_axis.set_mapping(lambda v: (v - t0) * scale, lambda v: v / scale + t0)
        item.setLabel("left", label, color="k")

    def axis_surface_row(self) -> float:
        """The row the vertical time/depth axis counts from: the current file's median surface
        (the read-out and the exports use the surface of each trace)."""
        index = self._index_of(self.current)
        return 0.0 if index is None else float(np.median(self._surfaces[index]))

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
        self.getPlotItem().setLabel(
            "left", f"Depth below the surface (m, {model_name(model)})", color="k"
        )

    # --- coordinates --------------------------------------------------------------------------
    def has_distance(self) -> bool:
        """True when every displayed section has along-track distances and the track moves
        (a stationary recording has no distance axis)."""
        return (
            bool(self.sections)
            and all(
                np.nanmax(d) > np.nanmin(d)
                for d in (s.radargram.distance_m() for s in self.sections)
                if np.isfinite(d).any()
            )
            and all(np.isfinite(s.radargram.distance_m()).any() for s in self.sections)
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
