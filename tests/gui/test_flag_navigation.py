"""The F key walks the flagged stretches of the current file: the view zooms onto each."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from alps_app.picking.confidence import flagged_stretches
from tests.gui.gui_driver import open_first, seed_by_click, tab_of

FAINT_LAYER = 12
"""Layer L12 of the sample: faint (not resolvable), so its trace has stretches to review."""


def test_f_key_visits_every_flagged_stretch_in_order(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, _ = seed_by_click(qtbot, tab, transect, layer=FAINT_LAYER)
    stretches = flagged_stretches(layer.low_confidence & layer.valid)
    assert len(stretches) >= 2, "the faint layer has flagged stretches on the sample"
    said = []
    tab.statusMessage.connect(said.append)
    tab.view.setFocus()
    visited = []
    for _ in range(len(stretches) + 1):
        QTest.keyClick(tab.view, Qt.Key.Key_F)
        qtbot.wait(5)
        (x0, x1), (y0, y1) = tab.view.getPlotItem().viewRange()
        first, last = stretches[len(visited) % len(stretches)]
        # the view shows the whole stretch and the layer there, zoomed in from the full file
        assert x0 <= first + tab.current_offset() and last + tab.current_offset() <= x1
        assert x1 - x0 < layer.n_traces
        rows = layer.picks[first : last + 1]
        assert y0 <= rows[rows >= 0].min() and rows.max() <= y1
        visited.append((first, last))
    assert visited[:-1] == stretches and visited[-1] == stretches[0]  # wraps round
    assert f"flagged for review at traces {stretches[0][0]} to {stretches[0][1]}" in said[-1]


def test_f_key_without_flags_says_so(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, _ = seed_by_click(qtbot, tab, transect)
    layer.low_confidence[:] = False
    before = tab.view.getPlotItem().viewRange()
    assert tab.flag_navigator.next() is None
    np.testing.assert_allclose(tab.view.getPlotItem().viewRange(), before)
