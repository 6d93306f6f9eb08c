"""A new N/H/P/mode/polarity typed in the layer table offers to retrace the layer with it, through
all its seeds, in a worker: one undoable step that restores the old picks and settings
together."""

from __future__ import annotations

import threading

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QComboBox, QSpinBox

from alps_app.gui.layer_table import COLUMNS
from alps_app.io import write_radargram
from alps_app.picking import commands
from alps_app.picking.commands import AddLayer, RetraceRegion
from alps_app.picking.tracer import trace_layer
from tests.gui.gui_driver import assert_undo_redo, open_first, seed_by_click, tab_of
from tests.picking.forked_layer import SPLIT_TRACE, STEM_ROW, forked_reflector


def _open_editor(qtbot, tab, column: str, editor_type):
    """Double-click the cell of the first layer in ``column``; returns its editor."""
    cell = tab.table_model.index(0, COLUMNS.index(column))
    centre = tab.table.visualRect(cell).center()
    assert tab.table.viewport().rect().contains(centre)
    QTest.mouseClick(tab.table.viewport(), Qt.MouseButton.LeftButton, pos=centre)
    QTest.mouseDClick(tab.table.viewport(), Qt.MouseButton.LeftButton, pos=centre)
    qtbot.waitUntil(lambda: tab.table.findChild(editor_type) is not None, timeout=2000)
    return tab.table.findChild(editor_type)


def test_changing_the_mode_retraces_as_one_undoable_step(qtbot, make_window, transect, answers):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, _ = seed_by_click(qtbot, tab, transect)
    layerset, stack = tab.current_layerset(), tab.state.stack
    before, steps = layerset.snapshot(), stack.count
    assert layer.mode == "global"
    answers["retrace"] = "retrace"

    combo = _open_editor(qtbot, tab, "Mode", QComboBox)
    QTest.keyClick(combo, Qt.Key.Key_Up)  # "global" -> "alps", the original ALPS tracer
    qtbot.waitUntil(lambda: layerset[layer.id].mode == "alps", timeout=3000)

    assert answers["asked"].count("retrace") == 1
    (trace, row) = layer.seeds[0]
    expected = trace_layer(tab.state.radargram.data, trace, row, N=200, H=20, P=4, mode="alps")
    retraced = layerset[layer.id]
    np.testing.assert_array_equal(retraced.picks, expected.picks)
    np.testing.assert_array_equal(retraced.low_confidence, expected.low_confidence)
    assert not np.array_equal(retraced.picks, before[0].picks), "the picks were retraced"
    assert stack.count == steps + 1 and "new settings" in stack.undo_text()
    assert tab.table_model.data(tab.table_model.index(0, COLUMNS.index("Mode"))) == "alps"

    QTest.keyClick(tab.view, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert layerset.snapshot() == before, "undo restores the old picks and settings"
    QTest.keyClick(tab.view, Qt.Key.Key_Y, Qt.KeyboardModifier.ControlModifier)
    np.testing.assert_array_equal(layerset[layer.id].picks, expected.picks)
    assert layerset[layer.id].mode == "alps"


def test_keeping_the_picks_or_cancelling_a_new_peak_window(qtbot, make_window, transect, answers):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, _ = seed_by_click(qtbot, tab, transect)
    layerset, stack = tab.current_layerset(), tab.state.stack
    picks, steps = layer.picks.copy(), stack.count

    answers["retrace"] = "cancel"
    spin = _open_editor(qtbot, tab, "P", QSpinBox)
    spin.selectAll()
    QTest.keyClicks(spin, "8")
    QTest.keyClick(spin, Qt.Key.Key_Return)
    qtbot.waitUntil(lambda: "retrace" in answers["asked"], timeout=2000)
    qtbot.wait(20)
    assert layerset[layer.id].P == 4 and stack.count == steps, "cancel changes nothing"
    assert tab.table_model.data(tab.table_model.index(0, COLUMNS.index("P"))) == 4

    answers["retrace"] = "settings"
    spin = _open_editor(qtbot, tab, "P", QSpinBox)
    spin.selectAll()
    QTest.keyClicks(spin, "8")
    QTest.keyClick(spin, Qt.Key.Key_Return)
    qtbot.waitUntil(lambda: layerset[layer.id].P == 8, timeout=2000)
    np.testing.assert_array_equal(layerset[layer.id].picks, picks)
    assert stack.count == steps + 1
    stack.undo()
    assert layerset[layer.id].P == 4


def test_polarity_column_retraces_on_the_troughs(qtbot, make_window, transect, answers):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, _ = seed_by_click(qtbot, tab, transect)
    layerset = tab.current_layerset()
    assert tab.table_model.data(tab.table_model.index(0, COLUMNS.index("Pol."))) == "+"
    answers["retrace"] = "retrace"
    combo = _open_editor(qtbot, tab, "Pol.", QComboBox)
    QTest.keyClick(combo, Qt.Key.Key_Down)  # "+" -> "-"
    qtbot.waitUntil(lambda: layerset[layer.id].polarity == -1, timeout=3000)
    data = tab.state.radargram.data
    picks = layerset[layer.id].picks
    traces = np.flatnonzero(picks >= 0)
    assert np.mean(data[picks[traces], traces] < 0) > 0.95, "the retraced layer follows troughs"
    assert tab.table_model.data(tab.table_model.index(0, COLUMNS.index("Pol."))) == "-"


def _forked_layer(qtbot, make_window, tmp_path):
    """The forked reflector opened in the window, a layer seeded on its stem and fixed onto the
    branch a retrace from the stem alone with H = 12 does not take (a region retrace)."""
    rg, upper, lower = forked_reflector()
    path = tmp_path / "fork.h5"
    write_radargram(path, rg)
    tab = tab_of(make_window())
    open_first(qtbot, tab, [path])
    layerset = tab.current_layerset()
    assert tab.push(AddLayer(layerset, (30, STEM_ROW), N=40, H=8, P=4))
    layer_id = layerset.ids[-1]
    alone = trace_layer(tab.state.radargram.data, 30, STEM_ROW, N=40, H=12, P=4).picks
    branch = upper if abs(alone[200] - lower[200]) < abs(alone[200] - upper[200]) else lower
    fix = (175, int(round(branch[175])))
    assert tab.push(RetraceRegion(layerset, layer_id, (SPLIT_TRACE, 299), fix))
    return tab, layerset, layer_id, branch, alone


def _type_h(qtbot, tab, value: str) -> None:
    spin = _open_editor(qtbot, tab, "H", QSpinBox)
    spin.selectAll()
    QTest.keyClicks(spin, value)
    QTest.keyClick(spin, Qt.Key.Key_Return)


def test_retrace_with_settings_in_a_worker_keeps_both_seeds(
    qtbot, make_window, tmp_path, answers, monkeypatch
):
    """A new H retraces the layer through both of its seeds in a worker (the window keeps
    working, Cancel changes nothing); the retrace is one step that Ctrl+Z undoes exactly."""
    tab, layerset, layer_id, branch, alone = _forked_layer(qtbot, make_window, tmp_path)
    before, steps = layerset.snapshot(), tab.state.stack.count
    gate, real = threading.Event(), commands.trace_from_seeds

    def held(*args, **kw):
        assert gate.wait(60)
        return real(*args, **kw)

    monkeypatch.setattr(commands, "trace_from_seeds", held)
    answers["retrace"] = "retrace"
    _type_h(qtbot, tab, "12")
    qtbot.waitUntil(lambda: tab.task_panel.busy, timeout=3000)
    assert tab.task_panel.isVisible() and "Retracing" in tab.task_panel._label.text()
    assert not tab.table.isEnabled(), "no layer edit while the worker traces"
    full = tab.view.getPlotItem().viewRange()  # the window keeps working: Home fits again
    tab.view.getPlotItem().setRange(xRange=(10, 60), yRange=(100, 150), padding=0)
    tab.view.setFocus()
    QTest.keyClick(tab.view, Qt.Key.Key_Home)
    np.testing.assert_allclose(tab.view.getPlotItem().viewRange(), full)
    QTest.mouseClick(tab.task_panel._cancel, Qt.MouseButton.LeftButton)
    gate.set()
    tab.wait_idle()
    assert layerset.snapshot() == before and tab.state.stack.count == steps, "cancel: unchanged"

    _type_h(qtbot, tab, "12")
    tab.wait_idle()
    qtbot.waitUntil(lambda: layerset[layer_id].H == 12, timeout=3000)
    layer = layerset[layer_id]
    assert tab.state.stack.count == steps + 1 and "new settings" in tab.state.stack.undo_text()
    for t, row in layer.seeds:
        assert abs(layer.picks[t] - row) <= 2, "both seeds are on the retraced layer"
    assert np.mean(np.abs(layer.picks[:145] - STEM_ROW) <= 2) >= 0.95
    assert np.mean(np.abs(layer.picks[160:] - branch[160:]) <= 2) >= 0.95
    assert np.mean(np.abs(alone[160:] - branch[160:]) <= 2) == 0, "the second seed matters"
    assert answers["errors"] == []
    assert_undo_redo(tab, layerset, before, "undo restores the picks and settings exactly")
