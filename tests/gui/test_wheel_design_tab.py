"""The "Wheel design" tab shows what the core computes, follows edits and rejects bad values."""

from __future__ import annotations

import pytest
from PySide6.QtWidgets import QMessageBox

from alps_app.gui.tabs import wheel_design, wheel_results
from rover_tools.terramechanics import Wheel, load_terrain
from rover_tools.wheel_design import Drivetrain, design_point


@pytest.fixture
def tab(qtbot):
    """The tab, left alone once its worker thread is idle (so no result lands after it is gone)."""
    widget = wheel_design.create_tab()
    qtbot.waitUntil(lambda: widget.point is not None, timeout=5000)
    yield widget
    qtbot.waitUntil(lambda: not widget.tasks.busy and not widget._timer.isActive(), timeout=10000)
    widget.close()
    widget.deleteLater()


def test_title() -> None:
    assert wheel_design.TITLE == "Wheel design"


def test_changing_the_width_shows_the_cores_sinkage(tab, qtbot) -> None:
    with qtbot.waitSignal(tab.resultsUpdated, timeout=5000):
        tab.fields["width_m"].setText("0.3")
    drive = Drivetrain(40.0, 0.8, 0.06497)
    wheel = Wheel(0.265, 0.3, 68, 0.05 * 0.265)
    expected = design_point(
        90.0, 4, wheel, load_terrain("poorly-bonded-low-stiffness"), 0.25, drive
    )
    shown = tab.result_labels["sinkage_m"].text()
    assert shown == wheel_results.format_result("sinkage_m", expected.sinkage_m)
    assert float(shown) == pytest.approx(expected.sinkage_m, abs=1e-4)
    torque = tab.result_labels["resistive_torque_Nm"].text()
    assert float(torque) == pytest.approx(expected.resistive_torque_Nm, abs=0.01)


def test_invalid_value_is_rejected_inline(tab, qtbot) -> None:
    with qtbot.waitSignal(tab.resultsUpdated, timeout=5000):
        tab.fields["zm_m"].setText("-0.2")
    assert not tab.fields["zm_m"].is_valid()
    assert "zm_m" in tab.message.text()
    assert tab.result_labels["sinkage_m"].text() == "-"
    with qtbot.waitSignal(tab.resultsUpdated, timeout=5000):
        tab.fields["zm_m"].setText("0.54")
    assert tab.point is not None


def test_snow_preset_fills_the_form_and_draws_curves(tab, qtbot) -> None:
    with qtbot.waitSignal(tab.resultsUpdated, timeout=5000):
        tab.snow_combo.setCurrentText("well-bonded-high-stiffness")
    assert tab.pressure_combo.currentText() == "bekker"
    assert tab.fields["Kw_m"].value() == pytest.approx(0.022)
    qtbot.waitUntil(lambda: len(tab.slip_plot.getPlotItem().listDataItems()) == 2, timeout=10000)


def test_malformed_terrain_file_shows_the_dialog_and_the_form_keeps_working(
    tab, qtbot, tmp_path, monkeypatch
) -> None:
    shown = []
    monkeypatch.setattr(QMessageBox, "critical", lambda parent, title, text: shown.append(text))
    before = {key: field.text() for key, field in tab.fields.items()}
    bad = tmp_path / "broken_terrain.toml"
    bad.write_text("[pressure\nmodel = 'bekker'\n")
    assert not tab.open_terrain(bad)
    assert len(shown) == 1 and "broken_terrain.toml" in shown[0]
    assert "Unexpected error" not in shown[0]
    assert {key: field.text() for key, field in tab.fields.items()} == before
    with qtbot.waitSignal(tab.resultsUpdated, timeout=5000):
        tab.fields["width_m"].setText("0.3")
    assert tab.point is not None and tab.result_labels["sinkage_m"].text() != "-"


def test_integers_show_as_integers(tab) -> None:
    assert tab.fields["n_wheels"].text() == "4"
    assert tab.fields["n_grousers"].text() == "68"


def test_si_bulldozing_is_labelled_and_warned_with_emphasis(tab, qtbot) -> None:
    with qtbot.waitSignal(tab.resultsUpdated, timeout=5000):
        tab.snow_combo.setCurrentText("simulation")
    assert tab.bulldozing_combo.currentData() == "thesis-code"
    with qtbot.waitSignal(tab.resultsUpdated, timeout=5000):
        tab.bulldozing_combo.setCurrentIndex(tab.bulldozing_combo.findData("si"))
    assert "SI" in tab.bulldozing_combo.currentText()
    assert tab.point.bulldozing_model == "si" and tab.point.drawbar_pull_N < -200
    warnings = tab.results.warnings
    assert "negative drawbar pull" in warnings.text() and not warnings.isHidden()
    assert "bold" in tab.result_labels["drawbar_pull_N"].styleSheet()
    assert tab.result_labels["grousers_sufficient"].text() == "no"


def test_immobilized_point_shows_no_forces_and_no_curve_legend(tab, qtbot) -> None:
    with qtbot.waitSignal(tab.resultsUpdated, timeout=5000):
        tab.fields["mass_kg"].setText("4000")
    assert tab.point.status == "immobilized"
    assert tab.result_labels["drawbar_pull_N"].text() == "-"
    assert "bold" in tab.result_labels["status"].styleSheet()
    assert tab.results.warnings.text().startswith("Warning: immobilized")

    def drawn() -> list[str]:
        legend = tab.slip_plot.getPlotItem().legend
        return [label.text for _, label in legend.items]

    qtbot.waitUntil(lambda: drawn() == ["immobilized at every slip"], timeout=10000)
