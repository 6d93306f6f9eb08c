"""The "Truth model" tab runs a scenario off the GUI thread and plots the core's result."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtWidgets import QMessageBox

pytest.importorskip("pytestqt")

from alps_app.gui.tabs.truth_model import TITLE, create_tab  # noqa: E402
from rover_tools.simulation import simulate  # noqa: E402
from rover_tools.simulation.scenario import parse_scenario_text  # noqa: E402


def shorten(text: str) -> str:
    return text.replace("duration_s = 12.0", "duration_s = 1.0")


def test_tab_plots_the_core_velocity_and_sends_a_rover_log(qtbot):
    tab = create_tab()
    qtbot.addWidget(tab)
    assert TITLE == "Truth model"
    tab.presets.setCurrentText("fig6_10")
    tab.editor.setPlainText(shorten(tab.editor.toPlainText()))
    tab.seed.setValue(5)
    with qtbot.waitSignal(tab.resultReady, timeout=60000):
        assert tab.run()
    expected = simulate(parse_scenario_text(tab.editor.toPlainText()), seed=5)
    curve = tab.plots["velocity"].getPlotItem().listDataItems()[0]
    x, y = curve.getData()
    np.testing.assert_array_equal(x, expected.t)
    np.testing.assert_array_equal(y, expected.v_x)
    assert len(tab.plots["slip"].getPlotItem().listDataItems()) == 4
    with qtbot.waitSignal(tab.sendToReplay) as sent:
        tab.replay_button.click()
    log = sent.args[0]
    np.testing.assert_array_equal(log.v_x, expected.v_x[::10])


def test_bad_scenario_text_does_not_start_a_run(qtbot, monkeypatch):
    tab = create_tab()
    qtbot.addWidget(tab)
    shown = []
    monkeypatch.setattr("alps_app.gui.tabs.truth_model.show_error", lambda _w, e: shown.append(e))
    tab.editor.setPlainText("name = \n")
    assert not tab.run()
    assert shown and "TOML" in str(shown[0])


def test_malformed_scenario_file_shows_the_dialog_and_the_tab_still_runs(
    qtbot, tmp_path, monkeypatch
):
    shown = []
    monkeypatch.setattr(QMessageBox, "critical", lambda parent, title, text: shown.append(text))
    tab = create_tab()
    qtbot.addWidget(tab)
    bad = tmp_path / "broken_scenario.toml"
    bad.write_text('name = "x"\n[run]\nduration_s = [1, \n')
    tab.load_preset(str(bad))
    assert not tab.run()
    assert len(shown) == 1
    assert "broken_scenario.toml" in shown[0] and "TOML" in shown[0]
    assert tab.result is None and tab.run_button.isEnabled()

    tab.presets.setCurrentText("fig6_11")
    tab.editor.setPlainText(shorten(tab.editor.toPlainText()))
    with qtbot.waitSignal(tab.resultReady, timeout=60000):
        assert tab.run()
    assert tab.result is not None and len(shown) == 1
