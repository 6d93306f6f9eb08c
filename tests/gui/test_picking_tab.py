"""Drive the real ALPS window offscreen: seed, retrace, move, undo/redo, next file, save, recover.

Every dialog is answered by monkeypatching :mod:`alps_app.gui.dialogs` (and ``QMessageBox`` for
error dialogs), so no test blocks. Layers are checked against the sample transect's ground truth
and against the picking core called directly.
"""

from __future__ import annotations

import time

import numpy as np
import pytest
import shiboken6
from PySide6.QtCore import Qt
from PySide6.QtGui import QUndoStack
from PySide6.QtTest import QTest

from alps_app.picking.autosave import AutosavePolicy
from alps_app.picking.commands import AddLayer, MovePoint
from alps_app.picking.propagation import propagate_layerset
from alps_app.picking.session import load_session
from alps_app.picking.tracer import retrace, trace_layer
from alps_app.picking.transect import Transect, session_path
from tests.gui.gui_driver import (
    LAYER,
    SEED_TRACE,
    click,
    drag,
    open_first,
    row_at,
    seed_by_click,
    tab_of,
    truth_rows,
)


def test_click_seeds_a_layer_that_follows_the_ground_truth(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, truth = seed_by_click(qtbot, tab, transect)
    clicked = layer.seeds[0][1]
    data = tab.current_layerset().radargram.data
    np.testing.assert_array_equal(layer.picks, trace_layer(data, SEED_TRACE, clicked).picks)
    err = np.abs(layer.picks - truth)
    near = slice(SEED_TRACE - 150, SEED_TRACE + 150)
    assert np.all(err[near] <= 3), "around the seed the layer must sit on the reflector"
    assert np.mean(err <= 3) >= 0.75
    assert tab.state.modified and not tab.state.stack.is_clean()


def test_box_retrace_repairs_a_displaced_region(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, truth = seed_by_click(qtbot, tab, transect)
    layerset = tab.current_layerset()
    region = np.arange(250, 351)
    assert tab.push(MovePoint(layerset, layer.id, region, truth[region] + 25))
    damaged = layerset[layer.id].picks.copy()
    assert np.all(np.abs(damaged[region] - truth[region]) >= 23)

    tab.set_mode("modify")
    click(qtbot, tab, 300, truth[300])  # on the true reflector, near the displaced layer
    assert tab.interaction.sel.layer_id == layer.id
    seed = tab.interaction.sel.seed
    assert seed[0] == 300 and abs(seed[1] - truth[300]) <= 3
    drag(qtbot, tab, (240, truth[240] - 150), (360, truth[360] + 150))
    t0, t1 = tab.interaction.sel.region
    assert t0 <= 250 and t1 >= 350
    QTest.keyClick(tab.view, Qt.Key.Key_Return)

    picks = layerset[layer.id].picks
    expected = retrace(layerset.radargram.data, damaged, (t0, t1), seed, N=200, H=20, P=4).picks
    np.testing.assert_array_equal(picks, expected)
    assert np.mean(np.abs(picks[region] - truth[region]) <= 3) >= 0.95
    outside = np.ones(picks.size, bool)
    outside[t0 : t1 + 1] = False
    np.testing.assert_array_equal(picks[outside], damaged[outside])


def test_move_a_point_by_clicks_and_by_drag(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, truth = seed_by_click(qtbot, tab, transect)
    layerset = tab.current_layerset()
    before = layerset[layer.id].picks.copy()

    tab.set_mode("modify")
    click(qtbot, tab, 600, before[600], mod=Qt.KeyboardModifier.ControlModifier)
    assert tab.interaction.sel.moving_trace == 600
    landed = click(qtbot, tab, 600, before[600] + 60)
    after = layerset[layer.id].picks
    assert after[600] == landed
    assert abs(after[600] - (before[600] + 60)) <= 4
    changed = np.flatnonzero(after != before)
    np.testing.assert_array_equal(changed, [600])

    tab.set_mode("move")
    n_commands = tab.state.stack.count
    landed = row_at(tab, 700, before[700] - 50)
    drag(qtbot, tab, (700, before[700]), (700, before[700] - 50))
    assert layerset[layer.id].picks[700] == landed
    assert tab.state.stack.count == n_commands + 1, "a drag is one undo step"


def test_undo_redo_restore_exact_states(qtbot, make_window, transect, answers):
    window = make_window()
    tab = tab_of(window)
    open_first(qtbot, tab, transect)
    layerset = tab.current_layerset()
    states = [layerset.snapshot()]
    layer, _ = seed_by_click(qtbot, tab, transect)
    states.append(layerset.snapshot())
    seed_by_click(qtbot, tab, transect, layer=3, trace=200)
    states.append(layerset.snapshot())
    tab.set_mode("smooth")
    click(qtbot, tab, 400, layer.picks[400])
    states.append(layerset.snapshot())
    tab.set_mode("delete")
    second = layerset[layerset.ids[-1]]
    click(qtbot, tab, 200, second.picks[200])
    states.append(layerset.snapshot())
    assert len(layerset) == 1 and answers["asked"].count("confirm") == 2
    assert all(a != b for a, b in zip(states, states[1:])), "every edit changed the layers"

    window.activateWindow()
    stack = tab.state.stack
    assert stack.count == stack.index == len(states) - 1  # one command per edit, on the stack
    for steps, expected in enumerate(reversed(states[:-1]), start=1):
        QTest.keyClick(window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
        assert layerset.snapshot() == expected
        assert stack.index == len(states) - 1 - steps
    assert stack.is_clean() and not stack.can_undo() and stack.count == len(states) - 1
    redo_keys = [
        (Qt.Key.Key_Y, Qt.KeyboardModifier.ControlModifier),
        (Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier),
    ]
    for i, expected in enumerate(states[1:]):
        QTest.keyClick(window, *redo_keys[i % 2])
        assert layerset.snapshot() == expected
        assert stack.index == i + 1
    assert not stack.can_redo()


def test_next_file_propagates_and_prev_file_keeps_edits(qtbot, make_window, transect, answers):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, _ = seed_by_click(qtbot, tab, transect)
    first = tab.current_layerset()
    first_state = first.snapshot()

    QTest.mouseClick(tab.btn["next"], Qt.MouseButton.LeftButton)
    tab.wait_idle()
    assert tab.current == 1 and "next" in answers["asked"]
    second = tab.current_layerset()
    expected = propagate_layerset(first, second.radargram)
    assert len(second) == 1
    np.testing.assert_array_equal(second[layer.id].picks, expected[layer.id].picks)
    truth2 = truth_rows(transect[1], LAYER)
    assert np.mean(np.abs(second[layer.id].picks - truth2) <= 2) >= 0.75
    offsets = [s.x_offset for s in tab.view.sections]
    assert offsets == [0, first.n_traces], "the files are shown side by side"

    QTest.mouseClick(tab.btn["prev"], Qt.MouseButton.LeftButton)
    assert tab.current == 0 and tab.current_layerset().snapshot() == first_state
    QTest.mouseClick(tab.btn["next"], Qt.MouseButton.LeftButton)
    assert tab.current == 1 and tab.current_layerset() is second
    tab.state.stack.undo()
    assert len(second) == 0, "propagation is one undoable step"


def test_save_and_reopen_gives_identical_layers(qtbot, make_window, transect):
    window = make_window()
    tab = tab_of(window)
    open_first(qtbot, tab, transect)
    seed_by_click(qtbot, tab, transect)
    seed_by_click(qtbot, tab, transect, layer=4, trace=300)
    saved = tab.current_layerset().snapshot()
    window.activateWindow()
    QTest.keyClick(window, Qt.Key.Key_S, Qt.KeyboardModifier.ControlModifier)
    session = session_path(transect[0])
    assert session.is_file() and not tab.state.modified

    other = tab_of(make_window())
    open_first(qtbot, other, transect)
    assert other.state.session_path == session
    assert other.current_layerset().snapshot() == saved
    assert not other.state.modified


def test_corrupted_file_shows_error_and_window_stays_usable(
    qtbot, make_window, transect, answers, tmp_path
):
    bad = tmp_path / "broken.DZT"
    bad.write_bytes(transect[0].read_bytes()[:700])
    tab = tab_of(make_window())
    assert tab.open_files([bad], wait=True)
    assert len(answers["errors"]) == 1 and "broken.DZT" in answers["errors"][0]
    assert tab.state is None or not tab.state.loaded
    open_first(qtbot, tab, transect)
    seed_by_click(qtbot, tab, transect)


def test_crash_then_recovery_restores_edits(qtbot, make_window, transect, answers, tmp_path):
    crashed = make_window(register=False)
    tab = tab_of(crashed)
    open_first(qtbot, tab, transect)
    seed_by_click(qtbot, tab, transect)
    edited = tab.current_layerset().snapshot()
    recovery = tmp_path / "recovery"
    qtbot.waitUntil(lambda: any(recovery.glob("*")), timeout=10_000)
    crashed.hide()
    crashed.deleteLater()  # no closeEvent: nothing saved or cleaned up, as in a crash
    qtbot.waitUntil(lambda: not shiboken6.isValid(crashed))

    tab = tab_of(make_window())
    assert tab.offer_recovery()
    tab.wait_idle()
    assert "restore" in answers["asked"]
    assert tab.current_layerset().snapshot() == edited
    assert tab.state.modified, "restored edits are unsaved until saved"
    assert not session_path(transect[0]).exists()


@pytest.mark.parametrize("replace", [False, True])
def test_saving_a_stale_recovery_asks_before_replacing_the_newer_session(
    qtbot, make_window, transect, answers, tmp_path, replace
):
    crashed = make_window(register=False)
    tab = tab_of(crashed)
    open_first(qtbot, tab, transect)
    seed_by_click(qtbot, tab, transect)
    recovery = tmp_path / "recovery"
    qtbot.waitUntil(lambda: any(recovery.glob("*")), timeout=10_000)
    crashed.hide()
    crashed.deleteLater()  # killed: the recovery file stays
    qtbot.waitUntil(lambda: not shiboken6.isValid(crashed))
    time.sleep(0.05)
    newer = Transect()  # then the file is picked again elsewhere and saved
    newer.open(transect[:1])
    newer.push(AddLayer(newer.layerset, (0, 120), N=100, H=10, P=4))
    newer.push(AddLayer(newer.layerset, (0, 300), N=100, H=10, P=4))
    saved = newer.save()
    saved_bytes = saved.read_bytes()

    tab = tab_of(make_window())
    assert tab.offer_recovery()  # the user accepts the stale recovery...
    tab.wait_idle()
    recovered = tab.current_layerset().snapshot()
    answers["confirm"] = replace
    asked = len(answers["asked"])
    assert tab.save_layers() is replace  # ...and saves: asked first
    assert answers["asked"][asked:] == ["confirm"]
    if replace:
        assert load_session(saved).snapshot() == recovered
        assert not tab.state.modified
    else:
        assert saved.read_bytes() == saved_bytes, "the newer session is intact"
        assert tab.state.modified and tab.current_layerset().snapshot() == recovered


def test_next_file_comes_from_the_folder_on_one_distance_axis(
    qtbot, make_window, transect, answers
):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    answers["next"] = "cancel"
    tab.next_file()
    assert tab.current == 0 and not tab.files[-1].loaded
    answers["next"] = "propagate"
    tab.next_file()
    tab.wait_idle()
    assert tab.current == 1 and tab.state.path == transect[1]
    tab.display.combo_x.setCurrentIndex(tab.display.combo_x.findData("distance"))
    first, second = (f.radargram for f in tab.files)
    km = tab.view.x_axis.forward(np.array([998.0, 999.0, 1000.0, 1001.0]))
    step_within = km[1] - km[0]
    assert km[2] > km[1] and km[2] - km[1] == pytest.approx(step_within, rel=0.5)
    assert km[1] == pytest.approx(first.distance_m()[999] / 1000, rel=1e-9)
    assert km[3] - km[2] == pytest.approx(
        (second.distance_m()[1] - second.distance_m()[0]) / 1000, rel=1e-9
    )


def test_ctrl_z_and_ctrl_y_run_the_files_command_stack(qtbot, make_window, transect):
    window = make_window()
    tab = tab_of(window)
    open_first(qtbot, tab, transect)
    assert window.findChildren(QUndoStack) == [], "one undo history: the core CommandStack"
    stack = tab.state.stack
    assert not tab.act_undo.isEnabled() and not tab.act_redo.isEnabled()
    layer, _ = seed_by_click(qtbot, tab, transect)
    assert (stack.index, stack.count) == (1, 1) and stack.undo_text() == f"Add {layer.name}"
    assert tab.act_undo.isEnabled() and layer.name in tab.act_undo.text()

    window.activateWindow()
    QTest.keyClick(window, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert (stack.index, stack.count) == (0, 1) and len(tab.current_layerset()) == 0
    assert stack.is_clean() and not tab.state.modified
    assert not tab.act_undo.isEnabled() and tab.act_redo.isEnabled()
    QTest.keyClick(window, Qt.Key.Key_Y, Qt.KeyboardModifier.ControlModifier)
    assert stack.index == 1 and tab.current_layerset()[layer.id] == layer
    assert tab.state.modified


def test_steady_edits_are_autosaved_within_the_maximum_wait(qtbot, make_window, transect, tmp_path):
    tab = tab_of(make_window())
    tab.autosave_timer.policy = AutosavePolicy(delay_s=0.6, max_wait_s=1.5)
    open_first(qtbot, tab, transect)
    layer, truth = seed_by_click(qtbot, tab, transect)
    recovery = tmp_path / "recovery"
    for k in range(8):  # an edit every 0.3 s for 2.4 s: never a 0.6 s pause
        tab.push(MovePoint(tab.current_layerset(), layer.id, 100 + k, truth[100 + k] + 2))
        qtbot.wait(300)
    assert list(recovery.glob("*")), "no recovery file although edits went on for 2.4 s"


def test_failed_autosave_says_so_and_keeps_the_edits(
    qtbot, make_window, transect, tmp_path, monkeypatch
):
    blocker = tmp_path / "blocked"
    blocker.write_text("a file where the recovery folder should be")
    monkeypatch.setenv("ALPS_RECOVERY_DIR", str(blocker))
    tab = tab_of(make_window())
    tab.autosave_timer.policy = AutosavePolicy(delay_s=0.1, max_wait_s=0.2)
    open_first(qtbot, tab, transect)
    seed_by_click(qtbot, tab, transect)
    edited = tab.current_layerset().snapshot()
    qtbot.waitUntil(lambda: "Autosave failed" in tab.file_label.text(), timeout=5000)
    assert "kept in memory" in tab.file_label.text()
    assert tab.current_layerset().snapshot() == edited and tab.state.modified
