"""The rest of the picking workflow: processing, export, table edits, settings, closing, modes."""

from __future__ import annotations

import csv

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtGui import QColor, QImage
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QColorDialog

from alps_app.gui import dialogs
from alps_app.gui.app import SCREENSHOT_SIZE, main
from alps_app.gui.layer_table import COLUMNS
from alps_app.io import read_radargram
from alps_app.picking.export import CSV_COLUMNS
from alps_app.picking.transect import session_path
from alps_app.processing import apply_recipe, load_recipe
from tests.gui.gui_driver import click, open_first, seed_by_click, tab_of


def test_processing_runs_in_a_worker_and_records_history(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    seed_by_click(qtbot, tab, transect)
    assert tab.process("default")
    assert tab.task_panel.busy and tab.task_panel.isVisible()
    tab.wait_idle()
    recipe = load_recipe("default")
    expected = apply_recipe(read_radargram(transect[0]), recipe)
    rg = tab.state.radargram
    np.testing.assert_array_equal(rg.data, expected.data)
    assert [s.name for s in rg.history] == [s.name for s in expected.history]
    for step in recipe.steps:
        assert step.name in tab.history.toPlainText()
    assert len(tab.current_layerset()) == 1, "the layer follows the traces through processing"
    assert tab.current_layerset().ref.history == rg.history, "the history goes into the session"


def test_processing_cancel_leaves_the_data_unchanged(qtbot, make_window, transect, answers):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    before = tab.state.radargram
    assert tab.process("default")
    tab.task_panel.cancel()
    tab.wait_idle()
    assert tab.state.radargram is before
    assert answers["errors"] == []


def test_export_writes_the_geolocated_table(qtbot, make_window, transect, monkeypatch, tmp_path):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, _ = seed_by_click(qtbot, tab, transect)
    out = tmp_path / "layers.csv"
    monkeypatch.setattr(dialogs, "save_file_name", lambda *a: str(out))
    QTest.mouseClick(tab.btn["export"], Qt.MouseButton.LeftButton)
    with out.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0]) == CSV_COLUMNS
    valid = np.flatnonzero(layer.picks >= 0)
    assert [int(r["trace"]) for r in rows] == valid.tolist()
    assert [int(r["sample"]) for r in rows] == layer.picks[valid].tolist()
    rg = tab.state.radargram
    assert float(rows[0]["lat"]) == rg.lat[valid[0]]


def test_layer_table_edits_are_undoable_commands(qtbot, make_window, transect, answers):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, _ = seed_by_click(qtbot, tab, transect)
    model = tab.table_model
    n_col, vis_col, low_col = (
        COLUMNS.index("N"),
        COLUMNS.index("Visible"),
        COLUMNS.index("Low conf."),
    )
    assert model.data(model.index(0, low_col)) == int(np.count_nonzero(layer.low_confidence))
    assert model.setData(model.index(0, n_col), 120)
    qtbot.waitUntil(lambda: tab.current_layerset()[layer.id].N == 120, timeout=2000)
    assert answers["asked"][-1] == "retrace", "a new N offers to retrace the layer"
    model.setData(
        model.index(0, vis_col), Qt.CheckState.Unchecked.value, Qt.ItemDataRole.CheckStateRole
    )
    assert not tab.current_layerset()[layer.id].visible
    assert not tab.view.curve_item((0, layer.id)).isVisible()
    assert not model.setData(model.index(0, n_col), 0)
    assert len(answers["errors"]) == 1
    assert tab.current_layerset()[layer.id].N == 120, "an invalid N is refused"
    tab.state.stack.undo()
    tab.state.stack.undo()
    assert tab.current_layerset()[layer.id].N == 200
    assert tab.view.curve_item((0, layer.id)).isVisible()


def test_double_click_on_the_colour_cell_recolours_the_layer_undoably(
    qtbot, make_window, transect, monkeypatch
):
    """The colour column opens Qt's colour dialog (answered here, it is modal); the choice
    reaches the layer model, the drawn curve and the undo stack."""
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, _ = seed_by_click(qtbot, tab, transect)
    before = tuple(layer.colour)
    asked = []

    def choose(current, parent, title):
        asked.append(title)
        return QColor(255, 0, 0)

    monkeypatch.setattr(QColorDialog, "getColor", staticmethod(choose))
    cell = tab.table_model.index(0, COLUMNS.index("Colour"))
    centre = tab.table.visualRect(cell).center()
    assert tab.table.viewport().rect().contains(centre)
    # a double click is a press and release followed by a double-click event
    QTest.mouseClick(tab.table.viewport(), Qt.MouseButton.LeftButton, pos=centre)
    QTest.mouseDClick(tab.table.viewport(), Qt.MouseButton.LeftButton, pos=centre)
    assert asked == ["Layer colour"]
    assert tuple(tab.current_layerset()[layer.id].colour) == (1.0, 0.0, 0.0)
    pen = tab.view.curve_item((0, layer.id)).opts["pen"]
    assert pen.color().getRgb()[:3] == (255, 0, 0)
    tab.state.stack.undo()
    assert tuple(tab.current_layerset()[layer.id].colour) == before


def test_settings_persist_between_runs(qtbot, make_window):
    tab = tab_of(make_window())
    tab.display.combo_cmap.setCurrentText("viridis")
    tab.tracing.spin_n.setValue(300)
    tab.settings.sync()
    again = tab_of(make_window())
    assert again.display.combo_cmap.currentText() == "viridis"
    assert again.tracing.spin_n.value() == 300


def test_closing_with_unsaved_edits_asks_to_save(qtbot, make_window, transect, answers):
    window = make_window()
    tab = tab_of(window)
    open_first(qtbot, tab, transect)
    seed_by_click(qtbot, tab, transect)
    answers["save"] = "cancel"
    window.close()
    assert window.isVisible() and answers["asked"].count("save") == 1
    answers["save"] = "save"
    window.close()
    assert not window.isVisible()
    assert session_path(transect[0]).is_file()


def test_escape_right_click_and_modes(qtbot, make_window, transect, answers):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, _ = seed_by_click(qtbot, tab, transect)
    tab.set_mode("modify")
    assert "Modify" in tab.mode_label.text()
    click(qtbot, tab, 400, layer.picks[400])
    assert tab.interaction.sel.layer_id == layer.id
    QTest.keyClick(tab.view, Qt.Key.Key_Escape)
    assert tab.interaction.sel.layer_id is None and tab.interaction.mode == "modify"
    QTest.keyClick(tab.view, Qt.Key.Key_Escape)
    assert tab.interaction.mode == "view"
    answers["confirm"] = False
    click(qtbot, tab, 450, layer.picks[450], button=Qt.MouseButton.RightButton)
    assert len(tab.current_layerset()) == 1, "deletion not confirmed"
    answers["confirm"] = True
    click(qtbot, tab, 450, layer.picks[450], button=Qt.MouseButton.RightButton)
    assert len(tab.current_layerset()) == 0


def test_import_layers_from_a_saved_session(qtbot, make_window, transect, monkeypatch, tmp_path):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    seed_by_click(qtbot, tab, transect)
    saved = tab.current_layerset().snapshot()
    elsewhere = tmp_path / "elsewhere.h5"
    monkeypatch.setattr(dialogs, "save_file_name", lambda *a: str(elsewhere))
    assert tab.save_layers_as() and elsewhere.is_file()
    tab.state.stack.undo()
    assert len(tab.current_layerset()) == 0
    monkeypatch.setattr(dialogs, "open_file_name", lambda *a: str(elsewhere))
    QTest.mouseClick(tab.btn["import"], Qt.MouseButton.LeftButton)
    assert tab.current_layerset().snapshot() == saved


def test_demo_screenshot_renders_and_exits(qtbot, tmp_path, monkeypatch):
    monkeypatch.setenv("ALPS_CONFIG_DIR", str(tmp_path / "config"))
    monkeypatch.setenv("ALPS_RECOVERY_DIR", str(tmp_path / "recovery"))
    out = tmp_path / "shot.png"
    assert main(["--demo", "--screenshot", str(out), "--mode", "add"]) == 0
    image = QImage(str(out))
    assert (image.width(), image.height()) == SCREENSHOT_SIZE
    # full colour, not a 256-colour palette that speckles the radargram
    assert image.format() != QImage.Format.Format_Indexed8
    rgb = image.convertToFormat(QImage.Format.Format_RGB32)
    pixels = np.frombuffer(rgb.constBits(), np.uint32, rgb.width() * rgb.height())
    assert len(np.unique(pixels)) > 256
    assert not any((tmp_path / "recovery").glob("*")), "a screenshot leaves nothing behind"


def test_axes_label_distance_and_depth_from_the_radargram(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    rg = tab.state.radargram
    tab.display.combo_x.setCurrentIndex(tab.display.combo_x.findData("distance"))
    tab.display.combo_y.setCurrentIndex(tab.display.combo_y.findData("depth"))
    traces = np.array([0.0, 250.0, 999.0])
    km = tab.view.x_axis.forward(traces)
    np.testing.assert_allclose(km, rg.distance_m()[traces.astype(int)] / 1000.0, rtol=1e-9)
    rows = np.array([0.0, 500.0, 2000.0])
    # depth counts from the surface (the direct wave), not from row 0
    surface = float(np.median(tab.state.layerset.ref.surface_rows()))
    assert surface > 10

    def depth(rows, eps):
        return (rows - surface) * rg.sample_interval_ns * 0.299792458 / np.sqrt(eps) / 2

    np.testing.assert_allclose(tab.view.y_axis.forward(rows), depth(rows, 2.0), rtol=1e-9)
    tab.display.spin_eps.setValue(3.0)
    assert all(
        s.layerset.depth_model.to_dict()["permittivity"] == 3.0 for s in tab.files if s.loaded
    )
    np.testing.assert_allclose(tab.view.y_axis.forward(rows), depth(rows, 3.0), rtol=1e-9)
    tab.act_undo.trigger()  # a change of permittivity is an undoable change of depth model
    np.testing.assert_allclose(tab.view.y_axis.forward(rows), depth(rows, 2.0), rtol=1e-9)
    assert tab.display.spin_eps.value() == 2.0
    assert "Depth" in tab.view.getPlotItem().getAxis("left").labelText


def test_cursor_readout_names_trace_sample_time_and_position(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    rg = tab.state.radargram
    with qtbot.waitSignal(tab.statusMessage, timeout=2000) as blocker:
        QTest.mouseMove(tab.view.viewport(), tab.view.data_to_widget(321, 654))
    text = blocker.args[0]
    scene = tab.view.mapToScene(tab.view.data_to_widget(321, 654))
    p = tab.view.viewbox.mapSceneToView(scene)
    trace, row = int(round(p.x())), int(round(p.y()))
    assert f"trace {trace}" in text and f"sample {row}" in text
    surface = tab.state.layerset.ref.surface_rows()[trace]
    assert f"{(row - surface) * rg.sample_interval_ns:.1f} ns" in text  # below the surface
    assert f"{rg.lat[trace]:.5f}" in text and f"{rg.data[row, trace]:.4g}" in text


def test_delete_key_deletes_the_selected_layer(qtbot, make_window, transect, answers):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, _ = seed_by_click(qtbot, tab, transect)
    tab.set_mode("modify")
    click(qtbot, tab, 400, layer.picks[400])
    QTest.keyClick(tab.view, Qt.Key.Key_Delete)
    assert len(tab.current_layerset()) == 0 and "confirm" in answers["asked"]


def test_processed_session_reopens_on_the_same_processed_data(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    assert tab.process("default")
    tab.wait_idle()
    processed = tab.state.radargram
    tab.set_mode("add")
    trace = processed.n_traces // 2
    click(qtbot, tab, trace, 150 + int(np.argmax(processed.data[150:, trace])))
    assert len(tab.current_layerset()) == 1
    assert tab.save_layers()
    saved = tab.current_layerset().snapshot()

    again = tab_of(make_window())
    open_first(qtbot, again, transect)
    np.testing.assert_array_equal(again.state.radargram.data, processed.data)
    assert again.state.radargram.history == processed.history
    assert again.current_layerset().snapshot() == saved


def test_next_file_gets_the_processing_of_the_current_one(qtbot, make_window, transect, answers):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    assert tab.process("default")
    tab.wait_idle()
    processed = tab.state.radargram
    trace = processed.n_traces // 2
    tab.set_mode("add")
    click(qtbot, tab, trace, 150 + int(np.argmax(processed.data[150:, trace])))
    tab.next_file()
    tab.wait_idle()
    nxt = tab.state.radargram
    expected = apply_recipe(read_radargram(transect[1]), load_recipe("default"))
    np.testing.assert_array_equal(nxt.data, expected.data)
    assert nxt.history == expected.history
    assert len(tab.current_layerset()) == 1
