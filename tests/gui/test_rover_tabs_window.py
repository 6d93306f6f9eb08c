"""The rover tabs inside the main window: truth-model runs reach IDeA, demo content, status."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.gui.main_window import MainWindow
from alps_app.gui.tabs.idea_replay import event_window
from alps_app.gui.tabs.truth_model import DEFAULT_SCENARIO
from alps_app.resources import sample_data_path
from rover_tools.idea import load_log, replay
from rover_tools.simulation import simulate
from rover_tools.simulation.scenario import parse_scenario_text

IMMOBILIZATION = sample_data_path("rover_logs", "immobilization_run.csv")


@pytest.fixture
def window(qtbot):
    win = MainWindow(tab_names=("truth_model", "idea_replay"))
    qtbot.addWidget(win)
    yield win
    for panel in (win.tab("truth_model").tasks, win.tab("idea_replay").task_panel):
        qtbot.waitUntil(lambda p=panel: not p.busy, timeout=60000)


def test_send_to_replay_adds_the_run_to_idea_and_shows_that_tab(qtbot, window):
    simulator, idea = window.tab("truth_model"), window.tab("idea_replay")
    simulator.presets.setCurrentText("fig7_5")
    with qtbot.waitSignal(simulator.resultReady, timeout=60000):
        assert simulator.run()
    assert window.tabs.currentWidget() is simulator
    with qtbot.waitSignal(idea.replayed, timeout=10000):
        simulator.replay_button.click()
    assert window.tabs.currentWidget() is idea

    scenario = parse_scenario_text(simulator.editor.toPlainText())
    expected_log = simulate(scenario).at_rate(scenario.output_rate_Hz).to_rover_log()
    assert len(idea.replays) == 1
    held = next(iter(idea.replays.values()))
    np.testing.assert_array_equal(held.log.v_x, expected_log.v_x)
    np.testing.assert_array_equal(held.log.torque, expected_log.torque)
    expected = replay(expected_log)
    assert expected.detection_indices, "the fig 7.5 run ends in a detected immobilization"
    assert held.detection_indices == expected.detection_indices
    assert idea.detection_times() == pytest.approx([d.t_s for d in expected.detections])


def test_demo_runs_a_thesis_scenario_and_replays_the_sample_immobilization(qtbot, window):
    simulator, idea = window.tab("truth_model"), window.tab("idea_replay")
    assert DEFAULT_SCENARIO.startswith("fig")
    assert simulator.presets.currentText() == DEFAULT_SCENARIO
    with qtbot.waitSignal(simulator.resultReady, timeout=60000):
        assert simulator.show_demo()
    curve = simulator.plots["velocity"].getPlotItem().listDataItems()[0]
    assert len(curve.getData()[0]) == len(simulator.result.t) > 1
    with qtbot.waitSignal(idea.replayed, timeout=60000):
        assert idea.show_demo()
    assert idea.current == str(IMMOBILIZATION)
    expected = replay(load_log(IMMOBILIZATION))
    assert idea.detection_times() == pytest.approx([d.t_s for d in expected.detections])
    lo, hi = idea.panels[0].viewRange()[0]
    log = expected.log
    marks = [log.t[log.events["start"]], log.t[log.events["stop"]]]
    marks += [d.t_s for d in expected.detections]
    assert lo <= min(marks) and max(marks) <= hi, "the opening view shows the whole event"
    assert hi - lo < log.t[-1] - log.t[0], "the opening view zooms on the event"


def test_event_window_spans_the_marks_with_a_margin_inside_the_log():
    r = replay(load_log(IMMOBILIZATION))
    log = r.log
    marks = [log.t[log.events["start"]], log.t[log.events["stop"]]]
    marks += [d.t_s for d in r.detections]
    first, last = min(marks), max(marks)
    lo, hi = event_window(r, margin_s=0.5)
    span = last - first
    assert lo == pytest.approx(max(log.t[0], first - max(0.5, span)))
    assert hi == pytest.approx(min(log.t[-1], last + max(0.5, span)))
    lo, hi = event_window(r, margin_s=1e3)
    assert (lo, hi) == (pytest.approx(log.t[0]), pytest.approx(log.t[-1]))


def test_status_bar_shows_the_message_of_the_tab_in_front(qtbot, window):
    idea = window.tab("idea_replay")
    idea.statusMessage.emit("from idea")
    assert window._status.text() == ""
    window.show_tab("idea_replay")
    assert window._status.text() == "from idea"
    window.show_tab("truth_model")
    assert window._status.text() == ""
