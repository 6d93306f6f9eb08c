"""The recipe editor: steps added, removed, reordered and edited with real clicks and keys, a
live preview on the traces in view (in a worker, the last edit winning), TOML saved and loaded,
and Apply as the undoable step."""

from __future__ import annotations

import math
import threading
import tomllib

from PySide6.QtCore import Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QAbstractItemView, QLineEdit

from alps_app.gui import dialogs, recipe_editor
from alps_app.processing.recipe_parameters import parameter_unit, parse_value, step_defaults
from tests.gui.gui_driver import open_first, tab_of


def click(widget) -> None:
    QTest.mouseClick(widget, Qt.MouseButton.LeftButton)


def step_names(editor) -> list[str]:
    items = (editor.steps_list.item(i) for i in range(editor.steps_list.count()))
    return [item.text().split(" ")[1] for item in items]


def type_value(qtbot, editor, parameter: str, text: str) -> None:
    """Double-click the value cell of ``parameter``, replace its text, press Enter."""
    table = editor.params
    row = next(r for r in range(table.rowCount()) if table.item(r, 0).text() == parameter)
    rect = table.visualItemRect(table.item(row, 1))
    QTest.mouseClick(table.viewport(), Qt.MouseButton.LeftButton, pos=rect.center())
    QTest.mouseDClick(table.viewport(), Qt.MouseButton.LeftButton, pos=rect.center())
    editing = QAbstractItemView.State.EditingState
    qtbot.waitUntil(lambda: table.state() == editing, timeout=2_000)
    line = next(w for w in table.viewport().findChildren(QLineEdit) if w.isVisible())
    QTest.keyClick(line, Qt.Key.Key_A, Qt.KeyboardModifier.ControlModifier)
    QTest.keyClicks(line, text)
    QTest.keyClick(line, Qt.Key.Key_Return)
    qtbot.waitUntil(lambda: table.state() != editing, timeout=2_000)  # committed (queued)


def test_parameters_have_units_defaults_and_typed_errors():
    assert parameter_unit("low_mhz") == "MHz" and parameter_unit("window_ns") == "ns"
    assert parameter_unit("spacing_m") == "m" and parameter_unit("factor") == "traces"
    assert step_defaults("stack") == {"factor": 7}
    assert step_defaults("bandpass")["low_mhz"] is None
    assert parse_value("stack", "factor", "5") == 5 and parse_value("dewow", "window_ns", "2.5")
    assert parse_value("bandpass", "low_mhz", "auto") is None
    assert parse_value("point_gain", "gains_db", "0, 6, 12") == [0.0, 6.0, 12.0]


def test_recipe_editor_with_real_events(qtbot, make_window, transect, tmp_path, monkeypatch):
    window = make_window()
    tab = tab_of(window)
    open_first(qtbot, tab, transect[:1])
    raw = tab.state.radargram
    tab.view.getPlotItem().setXRange(100, 399, padding=0)  # traces 100..399 in view
    QTest.keyClick(window, Qt.Key.Key_R, Qt.KeyboardModifier.ControlModifier)
    editor = tab.recipe_editor
    qtbot.waitExposed(editor)
    # it starts from the default preset, the file having never been processed
    assert step_names(editor)[:3] == ["distance_normalise", "time_zero", "bandpass"]

    editor.steps_list.setCurrentRow(0)
    while editor.steps_list.count():
        click(editor.buttons["remove"])
    editor.step_choice.setCurrentText("stack")
    click(editor.buttons["add"])
    type_value(qtbot, editor, "factor", "5")
    assert editor.recipe().steps[0].params == {"factor": 5}
    type_value(qtbot, editor, "factor", "five")  # refused, named, the value kept
    assert "stack" in editor.message.text() and "factor" in editor.message.text()
    assert editor.recipe().steps[0].params == {"factor": 5}
    editor.step_choice.setCurrentText("dewow")
    click(editor.buttons["add"])
    assert step_names(editor) == ["stack", "dewow"]
    click(editor.buttons["up"])
    assert step_names(editor) == ["dewow", "stack"]
    units = {editor.params.item(r, 0).text(): editor.params.item(r, 2).text() for r in range(1)}
    assert units == {"window_ns": "ns"}

    # the preview: the 300 traces in view, stacked by 5
    qtbot.waitUntil(lambda: editor.previewed is not None and len(editor.previewed.history) > 2)
    assert editor.previewed.n_traces == 60
    assert [s.name for s in editor.previewed.history][-2:] == ["dewow", "stack"]
    assert editor.preview.current.radargram is editor.previewed

    saved = tmp_path / "mine.toml"
    monkeypatch.setattr(dialogs, "save_file_name", lambda *a: str(saved))
    click(editor.buttons["save"])
    steps = tomllib.loads(saved.read_text())["step"]
    assert steps == [{"name": "dewow"}, {"name": "stack", "factor": 5}]

    other = tmp_path / "agc.toml"
    other.write_text('[[step]]\nname = "agc"\nwindow_ns = 30.0\n')
    monkeypatch.setattr(dialogs, "open_file_name", lambda *a: str(other))
    click(editor.buttons["load"])
    assert step_names(editor) == ["agc"]
    assert editor.params.item(0, 1).text() == "30" and editor.params.item(0, 2).text() == "ns"
    monkeypatch.setattr(dialogs, "open_file_name", lambda *a: str(saved))
    click(editor.buttons["load"])
    assert step_names(editor) == ["dewow", "stack"]

    click(editor.apply_button)
    qtbot.waitUntil(lambda: tab.state.radargram is not raw, timeout=60_000)
    tab.wait_idle()
    processed = tab.state.radargram
    assert [s.name for s in processed.history] == ["dewow", "stack"]
    assert processed.n_traces == math.ceil(raw.n_traces / 5)
    assert not editor.isVisible()
    assert tab.state.stack.undo_text() == "Process the radargram"
    window.activateWindow()
    qtbot.waitUntil(window.isActiveWindow)
    QTest.keyClick(tab.view, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert tab.state.radargram is raw


def test_preview_says_why_a_recipe_cannot_work(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    tab.edit_recipe()
    editor = tab.recipe_editor
    while editor.steps_list.count():
        editor.steps_list.setCurrentRow(0)
        click(editor.buttons["remove"])
    editor.step_choice.setCurrentText("bandpass")
    click(editor.buttons["add"])
    type_value(qtbot, editor, "low_mhz", "5000")
    type_value(qtbot, editor, "high_mhz", "6000")
    qtbot.waitUntil(lambda: "Preview:" in editor.message.text(), timeout=5_000)
    assert "bandpass" in editor.message.text() and "MHz" in editor.message.text()
    assert tab.state.radargram.history == ()  # nothing was applied


def test_preview_runs_in_a_worker_and_shows_the_last_edit(
    qtbot, make_window, transect, monkeypatch
):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    tab.edit_recipe()
    editor = tab.recipe_editor
    qtbot.waitExposed(editor)
    qtbot.waitUntil(lambda: not editor.preview_tasks.busy, timeout=60_000)
    # the recipe runs on a worker thread, held there until the test lets it go
    gate, calls, real = threading.Event(), [], recipe_editor.apply_recipe

    def held(rg, recipe, task=None):
        calls.append((recipe, threading.current_thread() is threading.main_thread()))
        assert gate.wait(60)
        return real(rg, recipe, task=task)

    monkeypatch.setattr(recipe_editor, "apply_recipe", held)
    while editor.steps_list.count():
        editor.steps_list.setCurrentRow(0)
        click(editor.buttons["remove"])
    editor.step_choice.setCurrentText("stack")
    click(editor.buttons["add"])
    type_value(qtbot, editor, "factor", "2")
    qtbot.waitUntil(lambda: len(calls) == 1, timeout=5_000)
    assert calls[0][1] is False, "the preview is not computed on the GUI thread"
    assert editor.preview_tasks.busy and editor.preview_tasks.isVisible()
    # the dialog keeps taking edits while the preview runs; they cancel it and the last wins
    type_value(qtbot, editor, "factor", "4")
    type_value(qtbot, editor, "factor", "5")
    qtbot.waitUntil(lambda: editor.preview_tasks._label.text() == "Cancelling", timeout=5_000)
    gate.set()
    qtbot.waitUntil(lambda: not editor.preview_tasks.busy and len(calls) == 2, timeout=60_000)
    qtbot.waitUntil(lambda: editor.previewed is not None, timeout=5_000)
    assert [r.steps[0].params for r, _ in calls] == [{"factor": 2}, {"factor": 5}]
    stacked = [s.params["factor"] for s in editor.previewed.history if s.name == "stack"]
    assert stacked == [5] and editor.preview.current.radargram is editor.previewed
    assert "-> " in editor.message.text()
