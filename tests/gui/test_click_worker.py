"""A new layer seeded by a click (or at a typed depth) on a large file is traced in a worker:
the click handler returns at once with the seed marked as pending, the window keeps working,
the layer lands as one undoable step; a second click is queued, Cancel drops them, an error is
shown, closing the window lets the layer land first.

The tracer is held on a gate (an event), so these tests would hang or fail if the trace ran on
the GUI thread: the click would not return, and no timer would fire while it traces.
"""

from __future__ import annotations

import threading

import numpy as np
import pytest
from PySide6.QtCore import Qt, QTimer
from PySide6.QtTest import QTest

from alps_app.errors import ALPSParameterError
from alps_app.gui import new_layers
from alps_app.picking import commands
from alps_app.picking.session import load_session
from alps_app.picking.transect import session_path
from tests.gui.gui_driver import SEED_TRACE, open_first, tab_of, truth_rows, widget_pos


@pytest.fixture
def gate(monkeypatch):
    """Hold every one-click trace until ``gate.set()``; records the threads it ran on."""
    event, real = threading.Event(), commands.trace_layer
    event.threads = []

    def held(*args, **kw):
        event.threads.append(threading.current_thread())
        assert event.wait(60), "the gate was never opened"
        return real(*args, **kw)

    monkeypatch.setattr(commands, "trace_layer", held)
    yield event
    event.set()  # a failed test does not leave a worker waiting


def _press(tab, trace: int, row: float) -> None:
    """A real click in the view, without waiting for the layer."""
    QTest.mouseClick(
        tab.view.viewport(), Qt.MouseButton.LeftButton, pos=widget_pos(tab, trace, row)
    )


def _add_mode(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    state = tab.state
    assert state.layerset.n_traces * state.layerset.ref.n_samples > new_layers.SYNC_CELLS
    tab.set_mode("add")
    return tab


def test_a_click_returns_at_once_and_lands_as_one_undoable_step(qtbot, make_window, transect, gate):
    tab = _add_mode(qtbot, make_window, transect)
    layerset, stack = tab.current_layerset(), tab.state.stack
    steps, truth = stack.count, truth_rows(transect[0], 1)
    _press(tab, SEED_TRACE, truth[SEED_TRACE])
    assert not gate.is_set(), "the click handler returned while the trace is held"
    assert len(layerset) == 0 and tab.new_layers.busy and tab.task_panel.isVisible()
    ((x, y),) = tab.view.pending_points()
    assert x == SEED_TRACE and abs(y - truth[SEED_TRACE]) <= 3, "the seed is shown as pending"
    ticks = []
    timer = QTimer(tab)
    timer.timeout.connect(lambda: ticks.append(1))
    timer.start(5)
    qtbot.waitUntil(lambda: len(ticks) >= 3 and bool(gate.threads), timeout=5000)
    assert threading.main_thread() not in gate.threads, "traced off the GUI thread"
    assert not tab.act_undo.isEnabled(), "no undo while a worker reads the layers"
    gate.set()
    qtbot.waitUntil(lambda: len(layerset) == 1 and not tab.new_layers.busy, timeout=30_000)
    timer.stop()
    layer = layerset[layerset.ids[0]]
    assert np.mean(np.abs(layer.picks - truth) <= 2) >= 0.95
    assert stack.count == steps + 1 and stack.undo_text() == f"Add {layer.name}"
    assert tab.view.pending_points() == [] and not tab.task_panel.isVisible()
    assert tab.act_undo.isEnabled()
    QTest.keyClick(tab.view, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert len(layerset) == 0, "undo removes the layer"


def test_a_second_click_is_queued_and_traced_with_the_first(qtbot, make_window, transect, gate):
    tab = _add_mode(qtbot, make_window, transect)
    layerset, stack = tab.current_layerset(), tab.state.stack
    first, second = truth_rows(transect[0], 1), truth_rows(transect[0], 2)
    _press(tab, SEED_TRACE, first[SEED_TRACE])
    _press(tab, SEED_TRACE + 100, second[SEED_TRACE + 100])
    assert len(tab.view.pending_points()) == 2 and tab.new_layers.pending == 2
    gate.set()
    qtbot.waitUntil(lambda: len(layerset) == 2 and not tab.new_layers.busy, timeout=30_000)
    a, b = (layerset[i] for i in layerset.ids)
    assert a.seeds[0][0] == SEED_TRACE and b.seeds[0][0] == SEED_TRACE + 100
    assert np.mean(np.abs(a.picks - first) <= 2) >= 0.95
    assert np.mean(np.abs(b.picks - second) <= 2) >= 0.95
    assert stack.count == 2, "one undo step per click"
    stack.undo()
    assert layerset.ids == (a.id,)


def test_cancel_drops_the_clicks_and_an_error_is_shown(
    qtbot, make_window, transect, gate, answers, monkeypatch
):
    tab = _add_mode(qtbot, make_window, transect)
    layerset, truth = tab.current_layerset(), truth_rows(transect[0], 1)
    _press(tab, SEED_TRACE, truth[SEED_TRACE])
    _press(tab, SEED_TRACE + 50, truth[SEED_TRACE + 50])
    QTest.mouseClick(tab.task_panel._cancel, Qt.MouseButton.LeftButton)
    gate.set()
    qtbot.waitUntil(lambda: not tab.new_layers.busy, timeout=30_000)
    assert len(layerset) == 0 and tab.state.stack.count == 0
    assert tab.view.pending_points() == [] and answers["errors"] == []

    def broken(*args, **kw):
        raise ALPSParameterError("the tracer refused this seed")

    held = commands.trace_layer
    monkeypatch.setattr(commands, "trace_layer", broken)
    _press(tab, SEED_TRACE, truth[SEED_TRACE])
    qtbot.waitUntil(lambda: answers["errors"] != [], timeout=30_000)
    assert "refused this seed" in answers["errors"][0]
    assert len(layerset) == 0 and not tab.new_layers.busy and tab.view.pending_points() == []
    monkeypatch.setattr(commands, "trace_layer", held)  # the gate is open: the app keeps working
    _press(tab, SEED_TRACE, truth[SEED_TRACE])
    qtbot.waitUntil(lambda: len(layerset) == 1 and not tab.new_layers.busy, timeout=30_000)


def test_closing_the_window_while_tracing_lets_the_layer_land_and_be_saved(
    qtbot, make_window, transect, gate, answers
):
    window = make_window()
    tab = tab_of(window)
    open_first(qtbot, tab, transect)
    tab.set_mode("add")
    truth = truth_rows(transect[0], 1)
    _press(tab, SEED_TRACE, truth[SEED_TRACE])
    assert tab.new_layers.busy
    answers["save"] = "save"
    QTimer.singleShot(50, gate.set)
    window.close()
    assert not window.isVisible() and "save" in answers["asked"]
    saved = load_session(session_path(transect[0]))
    (layer,) = saved
    assert layer.seeds[0][0] == SEED_TRACE
    assert np.mean(np.abs(layer.picks - truth) <= 2) >= 0.95


def test_a_typed_depth_is_traced_in_the_worker(qtbot, make_window, transect, gate):
    tab = _add_mode(qtbot, make_window, transect)
    layerset, control = tab.current_layerset(), tab.typed_seed
    control.combo_unit.setCurrentIndex(control.combo_unit.findData("twtt"))
    control.spin_trace.setValue(SEED_TRACE)
    truth = truth_rows(transect[0], 1)
    row = np.array([truth[SEED_TRACE]])
    twtt = layerset.ref.twtt_below_surface_ns(row, np.array([SEED_TRACE]))[0]
    control.spin_value.setValue(float(twtt))
    QTest.mouseClick(control.button, Qt.MouseButton.LeftButton)
    assert len(layerset) == 0 and len(tab.view.pending_points()) == 1
    gate.set()
    qtbot.waitUntil(lambda: len(layerset) == 1 and not tab.new_layers.busy, timeout=30_000)
    layer = layerset[layerset.ids[0]]
    assert "ns at trace" in layer.name
    assert np.mean(np.abs(layer.picks - truth) <= 2) >= 0.95
    tab.state.stack.undo()
    assert len(layerset) == 0
