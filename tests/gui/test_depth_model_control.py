"""The Depth model control of the Display panel: load a density profile, see it on the depth
axis and in the exports of every file, refuse a bad file, go back to the permittivity."""

from __future__ import annotations

import csv
import re

import numpy as np
import pytest
from PySide6.QtTest import QTest

from alps_app.gui import dialogs
from tests.gui.gui_driver import open_first, seed_by_click, tab_of, widget_pos

C = 0.299792458


def two_layer_depth(t):
    """350 kg/m^3 down to 4 m, 500 below (Kovacs), by hand."""
    n1, n2 = 1 + 0.845 * 0.35, 1 + 0.845 * 0.5
    t1 = 2 * 4 * n1 / C
    return np.where(t <= t1, t * C / (2 * n1), 4 + (t - t1) * C / (2 * n2))


def test_density_profile_drives_depth_axis_and_exports(
    qtbot, make_window, transect, tmp_path, monkeypatch, answers
):
    core = tmp_path / "core.csv"
    core.write_text("depth_m,density_kg_m3\n0,350\n4,350\n4,500\n30,500\n")
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    tab.display.combo_y.setCurrentIndex(tab.display.combo_y.findData("depth"))
    control = tab.display.depth_model
    assert not control.button_clear.isEnabled()
    monkeypatch.setattr(dialogs, "open_file_name", lambda *a: str(core))
    control.button_load.click()
    assert "core.csv" in control.label.text() and control.button_clear.isEnabled()
    assert all("core.csv" in s.layerset.depth_model.description for s in tab.files if s.layerset)
    rg = tab.state.radargram
    surface = tab.view.axis_surface_row()  # the axis counts from the surface pick
    rows = np.array([surface, 300.0, 900.0, 1200.0])  # above the last row, 30 m
    t = (rows - surface) * rg.sample_interval_ns
    np.testing.assert_allclose(tab.view.y_axis.forward(rows), two_layer_depth(t), atol=1e-9)
    np.testing.assert_allclose(tab.view.y_axis.inverse(two_layer_depth(t)), rows, atol=1e-6)
    assert "core.csv" in tab.view.getPlotItem().getAxis("left").labelText
    # the exports of the session use the model too
    layer_csv = tmp_path / "layers.csv"
    seed_by_click(qtbot, tab, transect)
    assert tab.export(layer_csv)
    with open(layer_csv, newline="") as fh:
        rows_out = list(csv.DictReader(fh))
    assert len(rows_out) > 100
    twtt = np.array([float(r["twtt_ns"]) for r in rows_out])
    depth = np.array([float(r["depth_m"]) for r in rows_out])
    above = two_layer_depth(twtt) < 30  # below 30 m the fitted Herron-Langway extension
    assert above.sum() > 100
    np.testing.assert_allclose(depth[above], two_layer_depth(twtt[above]))

    # a bad profile is refused with its line; the model stays
    bad = tmp_path / "pit.csv"
    bad.write_text("depth_m,density_kg_m3\n0,300\n0.5,980\n")
    monkeypatch.setattr(dialogs, "open_file_name", lambda *a: str(bad))
    control.button_load.click()
    assert any("line 3" in e and "980" in e for e in answers["errors"])
    assert "core.csv" in tab.state.layerset.depth_model.description

    # back to the constant permittivity of the Permittivity box
    control.button_clear.click()
    assert tab.state.layerset.chosen_depth_model is None and "constant" in control.label.text()
    constant = (rows - surface) * rg.sample_interval_ns * rg.velocity_m_per_ns / 2
    np.testing.assert_allclose(tab.view.y_axis.forward(rows), constant, rtol=1e-9)


def readout_at(qtbot, tab, trace, row):
    """The status text with the mouse over data point (trace, row), and the point under it."""
    with qtbot.waitSignal(tab.statusMessage, timeout=2000) as blocker:
        QTest.mouseMove(tab.view.viewport(), widget_pos(tab, trace, row))
    p = tab.view.viewbox.mapSceneToView(tab.view.mapToScene(widget_pos(tab, trace, row)))
    return blocker.args[0], int(round(p.x())), int(round(p.y()))


def metres_below_surface(text):
    return float(re.search(r"([-\d.]+) m below the surface", text).group(1))


def test_status_readout_follows_the_depth_model_and_undo(qtbot, make_window, transect, tmp_path):
    core = tmp_path / "core.csv"
    core.write_text("depth_m,density_kg_m3\n0,350\n4,350\n4,500\n30,500\n")
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    ref = tab.state.layerset.ref
    dt = ref.sample_interval_ns

    def hand(trace, row, model):
        t = (row - ref.surface_rows()[trace]) * dt
        return two_layer_depth(t) if model else t * C / (2 * np.sqrt(2.0))

    text, trace, row = readout_at(qtbot, tab, 300, 700)
    assert metres_below_surface(text) == pytest.approx(hand(trace, row, False), abs=0.006)
    tab.display.depth_model.load(core)
    assert tab.transect.depth_model is not None and tab.act_undo.isEnabled()
    text, trace, row = readout_at(qtbot, tab, 301, 700)
    with_model = hand(trace, row, True)
    assert abs(with_model - hand(trace, row, False)) > 0.1  # 28 cm apart at this depth
    assert metres_below_surface(text) == pytest.approx(with_model, abs=0.006)
    # the change of model is one undo step: back to permittivity 2 in the read-out
    tab.act_undo.trigger()
    assert tab.transect.depth_model is None and "constant" in tab.display.depth_model.label.text()
    text, trace, row = readout_at(qtbot, tab, 302, 700)
    assert metres_below_surface(text) == pytest.approx(hand(trace, row, False), abs=0.006)
    tab.act_redo.trigger()
    assert "core.csv" in tab.display.depth_model.label.text()
