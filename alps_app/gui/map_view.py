"""A small map of the transect's GPS track: every file, the current one highlighted, the cursor."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QWidget

from alps_app.gui.mapped_axis import MappedAxis

MIN_EXTENT_DEG = 0.004
"""Smallest latitude extent shown (about 450 m), so a stationary track is not a blown-up dot."""


class TrackMap(pg.PlotWidget):
    """Longitude/latitude plot of the files of a transect (equal metric scale on both axes).

    The plot's x coordinate is longitude scaled by ``cos(latitude)`` of the track's centre, so
    distances look the same in both directions; the axis labels show the true longitude.
    """

    def __init__(self, parent: QWidget | None = None) -> None:
        self.lon_axis = MappedAxis("bottom")
        super().__init__(parent=parent, background="w", axisItems={"bottom": self.lon_axis})
        item = self.getPlotItem()
        item.setAspectLocked(True)
        item.hideButtons()
        item.showGrid(x=True, y=True, alpha=0.2)
        for side in ("bottom", "left"):
            item.getAxis(side).setPen("k")
            item.getAxis(side).setTextPen("k")
        item.setLabel("bottom", "Longitude (deg)", color="k")
        item.setLabel("left", "Latitude (deg)", color="k")
        self._coslat = 1.0
        self._tracks: list[pg.PlotDataItem] = []
        self._cursor = pg.ScatterPlotItem(size=10, brush=(255, 60, 200), pen="k")
        self._cursor.setZValue(10)
        self.addItem(self._cursor)
        self._crossings = pg.ScatterPlotItem(
            size=11, symbol="x", brush=(255, 0, 200), pen=pg.mkPen((255, 0, 200), width=2)
        )
        self._crossings.setZValue(9)
        self.addItem(self._crossings)
        self._crossing_at: tuple[Any, ...] = ([], [], ())
        self._others: list[pg.PlotDataItem] = []
        self.no_track = pg.TextItem("No GPS\npositions", color="k", anchor=(0.5, 0.5))
        self.no_track.setPos(0.0, 0.0)
        self.no_track.setVisible(False)
        self.addItem(self.no_track, ignoreBounds=True)
        self.setMinimumSize(160, 140)

    def set_tracks(
        self, tracks: Sequence[tuple[np.ndarray, np.ndarray] | None], current: int
    ) -> None:
        """Draw one ``(lat, lon)`` track per file (None: no GPS); file ``current`` in red."""
        for t in self._tracks:
            self.removeItem(t)
        self._tracks = []
        lats = [t[0][np.isfinite(t[0])] for t in tracks if t is not None]
        finite = np.concatenate(lats) if lats else np.zeros(0)
        self._coslat = float(np.cos(np.radians(finite.mean()))) if finite.size else 1.0
        c = self._coslat
        self.lon_axis.set_mapping(lambda v: v / c, lambda v: v * c)
        for i, track in enumerate(tracks):
            if track is None:
                continue
            lat, lon = track
            is_current = i == current
            pen = pg.mkPen(
                (220, 30, 30) if is_current else (120, 120, 120), width=3 if is_current else 2
            )
            curve = pg.PlotDataItem(np.asarray(lon) * self._coslat, lat, pen=pen, connect="finite")
            curve.setZValue(2 if is_current else 1)
            self.addItem(curve)
            self._tracks.append(curve)
        xs = [np.asarray(t[1]) * c for t in tracks if t is not None]
        x = np.concatenate(xs) if xs else np.zeros(0)
        x = x[np.isfinite(x)]
        has_track = bool(finite.size and x.size)
        self.no_track.setVisible(not has_track)
        for side in ("bottom", "left"):  # no numbers on the axes of an empty map
            self.getPlotItem().getAxis(side).setStyle(showValues=has_track)
        if not has_track:
            self.getPlotItem().setRange(xRange=(-1, 1), yRange=(-1, 1), padding=0)
        elif max(np.ptp(finite), np.ptp(x)) < MIN_EXTENT_DEG:
            cx, cy, half = float(np.mean(x)), float(np.mean(finite)), MIN_EXTENT_DEG / 2
            self.getPlotItem().setRange(
                xRange=(cx - half, cx + half), yRange=(cy - half, cy + half), padding=0
            )
        else:
            self.getPlotItem().autoRange(padding=0.08)
        self.set_crossings(*self._crossing_at)

    def set_crossings(
        self,
        lat: Sequence[float],
        lon: Sequence[float],
        others: Sequence[tuple[np.ndarray, np.ndarray]] = (),
    ) -> None:
        """Mark the crossovers of the current file (decimal degrees), and draw the ``(lat, lon)``
        tracks of crossing files that are not part of the transect (dotted)."""
        self._crossing_at = (list(lat), list(lon), list(others))
        self._crossings.setData(np.asarray(lon, float) * self._coslat, np.asarray(lat, float))
        for item in self._others:
            self.removeItem(item)
        pen = pg.mkPen((255, 0, 200), width=1.5, style=Qt.PenStyle.DotLine)
        self._others = [
            pg.PlotDataItem(np.asarray(o[1]) * self._coslat, o[0], pen=pen, connect="finite")
            for o in others
        ]
        for item in self._others:
            self.addItem(item)
        if self._others:
            self.getPlotItem().autoRange(padding=0.08)

    def crossing_points(self) -> tuple[np.ndarray, np.ndarray]:
        """``(lat, lon)`` of the crossover marks shown."""
        x, y = self._crossings.getData()
        return np.asarray(y, float), np.asarray(x, float) / self._coslat

    def set_cursor(self, lat: float, lon: float) -> None:
        """Mark the position under the radargram cursor (NaN hides the mark)."""
        if np.isfinite(lat) and np.isfinite(lon):
            self._cursor.setData([lon * self._coslat], [lat])
        else:
            self._cursor.setData([], [])
