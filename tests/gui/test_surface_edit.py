"""The surface pick is editable by dragging it in move mode or retracing a box of it in modify
mode, undoably, and processing keeps the edited surface instead of detecting a new one."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from alps_app.errors import ALPSParameterError
from alps_app.picking.commands import CommandStack
from alps_app.picking.layers import LayerSet
from alps_app.picking.session import load_session, save_session
from alps_app.picking.surface_edit import EditSurface, RetraceSurface, swept_rows
from alps_app.processing.recipe import Recipe, validate_step
from alps_app.synthetic import synthetic_firn
from tests.gui.gui_driver import click, drag, open_first, tab_of


def test_swept_rows_follow_the_line_between_two_mouse_positions():
    traces, rows = swept_rows(10, 100.0, 14, 104.0)
    np.testing.assert_array_equal(traces, [10, 11, 12, 13, 14])
    np.testing.assert_allclose(rows, [100, 101, 102, 103, 104])
    traces, rows = swept_rows(14, 104.0, 12, 100.0)  # dragging to the left
    np.testing.assert_allclose(rows, [100, 102, 104])


def test_edit_surface_merges_one_drag_and_undoes_it(tmp_path):
    rg, _ = synthetic_firn(1024, 50, seed=3)
    layerset = LayerSet(radargram=rg)
    detected = layerset.ref.surface_rows().copy()
    stack = CommandStack()
    stack.push(EditSurface(layerset, [5, 6], [30.0, 31.0], drag=1))
    stack.push(EditSurface(layerset, [6, 7], [32.0, 33.0], drag=1))
    stack.push(EditSurface(layerset, [20], [50.0], drag=2))
    assert stack.undo_text() == "Edit the surface"
    surface = layerset.ref.surface_rows()
    np.testing.assert_allclose(surface[[5, 6, 7, 20]], [30, 32, 33, 50])
    assert layerset.ref.surface_edited
    path = save_session(tmp_path / "s.h5", layerset)
    again = load_session(path)
    assert again.ref.surface_edited
    np.testing.assert_allclose(again.ref.surface_rows(), surface)
    stack.undo()  # the second drag
    np.testing.assert_allclose(layerset.ref.surface_rows()[[7, 20]], [33, detected[20]])
    stack.undo()  # the whole first drag at once
    np.testing.assert_allclose(layerset.ref.surface_rows(), detected)
    assert not layerset.ref.surface_edited


def test_drag_the_surface_then_process_keeps_it(qtbot, make_window, transect):
    window = make_window()
    tab = tab_of(window)
    open_first(qtbot, tab, transect[:1])
    detected = tab.current_layerset().ref.surface_rows().copy()
    tab.view.getPlotItem().setRange(xRange=(150, 350), yRange=(0, 300), padding=0)
    qtbot.wait(50)
    tab.set_mode("move")
    start = detected[200]
    drag(qtbot, tab, (200, start), (260, start + 30), steps=12)
    edited = tab.current_layerset().ref.surface_rows().copy()
    # the surface follows the mouse's straight path, within a row or so of screen rounding
    line = start + 30 * (np.arange(200, 261) - 200) / 60
    assert np.abs(edited[200:261] - line).max() <= 2.0
    assert (
        np.array_equal(edited[:199], detected[:199]) and tab.current_layerset().ref.surface_edited
    )
    assert tab.view.surface_of(tab.view.current)[230] == edited[230]  # redrawn in the view

    QTest.keyClick(tab.view, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    np.testing.assert_allclose(tab.current_layerset().ref.surface_rows(), detected)
    QTest.keyClick(
        tab.view,
        Qt.Key.Key_Z,
        Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier,
    )
    np.testing.assert_allclose(tab.current_layerset().ref.surface_rows(), edited)

    raw = tab.state.radargram
    assert tab.process(Recipe((validate_step("stack", {"factor": 5}),), "stack"))
    qtbot.waitUntil(lambda: tab.state.radargram is not raw, timeout=60_000)
    tab.wait_idle()
    processed = tab.current_layerset().ref
    assert processed.n_traces == math.ceil(raw.n_traces / 5) and processed.surface_edited
    # stacked trace 46 averages raw traces 230..234: its surface is the edited one there
    assert abs(processed.surface_rows()[46] - edited[232]) <= 0.5


def _jumped(layerset, traces, by: float = 40.0) -> np.ndarray:
    """The surface as if its detection had jumped ``by`` rows down (to a multiple) there."""
    stack = CommandStack()
    stack.push(EditSurface(layerset, traces, layerset.ref.surface_rows()[traces] + by))
    return layerset.ref.surface_rows().copy()


def test_retrace_surface_detects_the_rise_again_near_the_clicked_row():
    rg, _ = synthetic_firn(1024, 200, seed=3, direct_row=40.0)
    layerset = LayerSet(radargram=rg)
    detected = layerset.ref.surface_rows().copy()
    jumped = _jumped(layerset, np.arange(80, 120))
    command = RetraceSurface(layerset, (70, 130), (75, detected[75]))
    command.do()
    surface = layerset.ref.surface_rows()
    # the rise of the direct wave centred on row 40, within a period of the antenna
    period_rows = 1000 / rg.frequency_mhz / rg.sample_interval_ns
    assert np.all((surface[70:131] > 40 - period_rows) & (surface[70:131] < 40))
    np.testing.assert_allclose(surface[70:131], detected[70:131], atol=1.0)
    np.testing.assert_array_equal(surface[:70], jumped[:70])
    np.testing.assert_array_equal(surface[131:], jumped[131:])
    assert command.text == "Retrace the surface" and command.merge_id == -1
    command.undo()
    np.testing.assert_array_equal(layerset.ref.surface_rows(), jumped)
    with pytest.raises(ALPSParameterError, match="contain"):
        RetraceSurface(layerset, (70, 130), (150, detected[150]))


def test_retrace_the_surface_in_a_box_with_the_mouse_as_one_undo_step(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    layerset = tab.current_layerset()
    detected = layerset.ref.surface_rows().copy()
    jumped = _jumped(layerset, np.arange(300, 400))
    tab.view.set_surface(tab.view.current, jumped)
    tab.view.getPlotItem().setRange(xRange=(250, 450), yRange=(0, 150), padding=0)
    qtbot.wait(50)
    QTest.keyClick(tab.view, Qt.Key.Key_M)  # modify mode
    assert tab.interaction.mode == "modify"
    click(qtbot, tab, 290, detected[290])  # on the dashed surface line where it is right
    assert tab.interaction.sel.surface and tab.interaction.sel.seed[0] == 290
    drag(qtbot, tab, (280, 120), (420, 130))  # the box over the traces to retrace
    assert tab.interaction.sel.region == (280, 420)
    steps = tab.state.stack.count
    QTest.keyClick(tab.view, Qt.Key.Key_Return)
    surface = tab.current_layerset().ref.surface_rows()
    np.testing.assert_allclose(surface[280:421], detected[280:421], atol=1.0)
    np.testing.assert_array_equal(surface[:280], jumped[:280])
    assert tab.state.stack.count == steps + 1
    assert tab.state.stack.undo_text() == "Retrace the surface"
    assert tab.view.surface_of(tab.view.current)[350] == surface[350]  # redrawn in the view
    QTest.keyClick(tab.view, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    np.testing.assert_array_equal(tab.current_layerset().ref.surface_rows(), jumped)
