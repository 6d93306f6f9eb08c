"""Edit > Retrace All Layers Together: the layers of a file clicked one at a time retraced
jointly in a worker with progress and Cancel, one undoable step, against the truth of a hard
synthetic radargram (``synthetic_close_firn(512, 1000, seed=19)``: clicked one at a time, two
layers follow a neighbour; retraced together, none)."""

from __future__ import annotations

import threading

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from alps_app.gui.layer_settings import retrace_all
from alps_app.io import write_radargram
from alps_app.picking import commands
from alps_app.picking.commands import AddLayer
from alps_app.synthetic import synthetic_close_firn
from tests.gui.gui_driver import assert_undo_redo, open_first, tab_of
from tests.picking.test_click_joint import figures


def test_retrace_all_layers_together_in_a_worker(
    qtbot, make_window, tmp_path, answers, monkeypatch
):
    rg, truth = synthetic_close_firn(512, 1000, seed=19)
    path = tmp_path / "close_firn.h5"
    write_radargram(path, rg)
    tab = tab_of(make_window())
    open_first(qtbot, tab, [path])
    layerset, stack = tab.current_layerset(), tab.state.stack
    for k in range(truth.n_layers):
        assert tab.push(AddLayer(layerset, truth.visible_seed(k, rg.n_traces // 2)))
    assert figures(np.array([layer.picks for layer in layerset]), truth)[1] >= 1
    before, steps = layerset.snapshot(), stack.count

    gate, real = threading.Event(), commands.trace_layers

    def held(*args, **kw):
        assert gate.wait(60)
        return real(*args, **kw)

    monkeypatch.setattr(commands, "trace_layers", held)
    assert tab.act_retrace_all in tab.table.actions(), "offered in the layer table's menu"
    tab.act_retrace_all.trigger()
    qtbot.waitUntil(lambda: tab.task_panel.busy, timeout=3000)
    assert "Retracing 14 layers together" in tab.task_panel._label.text()
    assert not tab.act_undo.isEnabled() and not tab.act_retrace_all.isEnabled()
    QTest.mouseClick(tab.task_panel._cancel, Qt.MouseButton.LeftButton)
    gate.set()
    tab.wait_idle()
    assert layerset.snapshot() == before and stack.count == steps, "cancel changes nothing"

    tab.act_retrace_all.trigger()
    tab.wait_idle()
    within, following = figures(np.array([layer.picks for layer in layerset]), truth)
    assert following == 0 and within >= 0.95
    assert stack.count == steps + 1 and stack.undo_text() == "Retrace 14 layers together"
    assert answers["errors"] == []
    assert_undo_redo(tab, layerset, before, "undo restores every layer's picks exactly")


def test_retrace_all_without_global_layers_says_why(qtbot, make_window, transect, answers):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    assert not retrace_all(tab)
    assert "no global layer" in answers["errors"][-1]
