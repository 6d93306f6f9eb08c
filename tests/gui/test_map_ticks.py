"""The track map's tick labels never run together, and a stationary or missing track gets a
sensible view."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtGui import QImage, QPainter

from alps_app.gui.map_view import MIN_EXTENT_DEG, TrackMap

STATIONARY = (np.full(100, 75.601234), np.full(100, -36.123456))
SHORT = (np.linspace(-75.60001, -75.6021, 100), np.linspace(123.45, 123.4513, 100))


def labels(track_map: TrackMap, side: str):
    image = QImage(10, 10, QImage.Format.Format_ARGB32)
    painter = QPainter(image)
    specs = track_map.getPlotItem().getAxis(side).generateDrawSpecs(painter)
    painter.end()
    return [(rect, text) for rect, _flags, text in specs[2]]


def shown_map(qtbot, tracks, width=220, height=160) -> TrackMap:
    track_map = TrackMap()
    qtbot.addWidget(track_map)
    track_map.resize(width, height)
    track_map.show()
    qtbot.waitExposed(track_map)
    track_map.set_tracks(tracks, 0)
    qtbot.wait(20)
    return track_map


@pytest.mark.parametrize("track", [STATIONARY, SHORT], ids=["stationary", "short"])
def test_tick_labels_do_not_overlap_on_a_small_map(qtbot, track):
    track_map = shown_map(qtbot, [track])
    for side in ("bottom", "left"):
        drawn = labels(track_map, side)
        assert len(drawn) >= 2, f"{side}: too few labels"
        rects = [r for r, _ in drawn]
        for i, a in enumerate(rects):
            assert not any(a.intersects(b) for b in rects[i + 1 :]), f"{side} labels overlap"
    # the longitude labels are true longitudes around the track
    values = [float(t) for _, t in labels(track_map, "bottom")]
    assert min(values) - 0.01 < float(np.mean(track[1])) < max(values) + 0.01


def test_stationary_track_gets_a_minimum_extent_around_it(qtbot):
    track_map = shown_map(qtbot, [STATIONARY])
    (_x0, _x1), (y0, y1) = track_map.getPlotItem().viewRange()
    assert y1 - y0 == pytest.approx(MIN_EXTENT_DEG, rel=0.05)
    assert y0 < STATIONARY[0][0] < y1


def test_missing_track_says_so_and_shows_no_numbers(qtbot):
    track_map = shown_map(qtbot, [None, None])
    assert track_map.no_track.isVisible()
    assert labels(track_map, "bottom") == [] and labels(track_map, "left") == []
    track_map.set_tracks([STATIONARY], 0)
    qtbot.wait(20)
    assert not track_map.no_track.isVisible() and labels(track_map, "left")
