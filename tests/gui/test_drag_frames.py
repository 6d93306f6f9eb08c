"""A point drag is throttled to the frame: a burst of mouse moves becomes one edit per frame
with the latest position, and the release puts the point where the mouse let go."""

from __future__ import annotations

import pyqtgraph as pg
import pytest
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from tests.gui.gui_driver import open_first, row_at, seed_by_click, tab_of, widget_pos

LEFT, NONE = Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier


@pytest.fixture
def every_mouse_move():
    """pyqtgraph drops moves closer than 10 ms together; here each one reaches the view."""
    limit = pg.getConfigOption("mouseRateLimit")
    pg.setConfigOption("mouseRateLimit", 0)
    yield
    pg.setConfigOption("mouseRateLimit", limit)


def test_a_burst_of_mouse_moves_is_merged_into_one_edit_per_frame(
    qtbot, make_window, transect, every_mouse_move
):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    layer, _ = seed_by_click(qtbot, tab, transect)
    trace = 400
    row = int(tab.current_layerset()[layer.id].picks[trace])
    tab.view.getPlotItem().setRange(xRange=(300, 500), yRange=(row - 50, row + 50), padding=0)
    qtbot.wait(50)
    tab.set_mode("move")
    viewbox, viewport = tab.view.viewbox, tab.view.viewport()
    moves: list[tuple] = []
    viewbox.dragMoved.connect(lambda *args: moves.append(args))
    viewbox._frame.setInterval(60_000)  # a frame far longer than the burst: nothing is timed
    QTest.mousePress(viewport, LEFT, NONE, widget_pos(tab, trace, row))
    for i in range(1, 11):  # faster than any frame: no event loop turn in between
        QTest.mouseMove(viewport, widget_pos(tab, trace, row + 2 * i))
    assert len(moves) == 1, "the first move at once, the others wait for the frame"
    picks = tab.current_layerset()[layer.id].picks
    assert picks[trace] != row, "the first move was applied"
    # the frame comes: the latest position is handed on, and the next frame is again a minute
    # away (restarting the timer with interval 0 raced the next move under load)
    viewbox._hand_on()
    assert len(moves) == 2
    assert abs(moves[-1][3] - (row + 20)) < 1.0
    assert tab.current_layerset()[layer.id].picks[trace] == row_at(tab, trace, row + 20)
    QTest.mouseMove(viewport, widget_pos(tab, trace, row + 24))
    QTest.mouseRelease(viewport, LEFT, NONE, widget_pos(tab, trace, row + 26))
    assert len(moves) == 2, "the pending move is dropped: the release carries the last place"
    assert tab.current_layerset()[layer.id].picks[trace] == row_at(tab, trace, row + 26)
    tab.state.stack.undo()
    assert tab.current_layerset()[layer.id].picks[trace] == row, "one undo step for the drag"
