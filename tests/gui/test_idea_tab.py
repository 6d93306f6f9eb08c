"""The "IDeA replay" tab shows what the core computes: detections, bounds, metrics, exports."""

from __future__ import annotations

import csv

import pytest
from PySide6.QtGui import QImage
from PySide6.QtWidgets import QMessageBox

from alps_app.gui.tabs import idea_replay
from alps_app.resources import sample_data_path
from rover_tools.idea import default_bank, load_log, replay

IMMOBILIZATION = sample_data_path("rover_logs", "immobilization_run.csv")


@pytest.fixture
def tab(qtbot):
    widget = idea_replay.create_tab()
    qtbot.addWidget(widget)
    return widget


def _open(qtbot, tab, paths):
    with qtbot.waitSignal(tab.replayed, timeout=60000):
        assert tab.open_paths(paths)
    # the worker's "finished" arrives after "replayed": wait for it before the next task
    qtbot.waitUntil(lambda: not tab.task_panel.busy, timeout=60000)


def test_markers_match_the_core_detections(qtbot, tab):
    _open(qtbot, tab, [IMMOBILIZATION])
    expected = replay(load_log(IMMOBILIZATION))
    assert expected.detections, "the sample immobilization must be detected"
    assert tab.detection_times() == pytest.approx([d.t_s for d in expected.detections])
    log = expected.log
    bounds = sorted({line.value() for line in tab.bound_lines})
    assert bounds == pytest.approx([log.t[log.events["start"]], log.t[log.events["stop"]]])
    assert tab.table.rowCount() == 1
    assert tab.table.item(0, 1).text() == str(len(expected.detections))
    speed = expected.metrics.velocity_at_detect_mps
    assert float(tab.table.item(0, 4).text()) == pytest.approx(speed, abs=0.005)


def test_many_logs_settings_and_exports(qtbot, tab, tmp_path):
    qtbot.waitUntil(lambda: not tab.task_panel.busy)
    with qtbot.waitSignal(tab.replayed, timeout=60000):
        assert tab.open_sample_logs()
    assert tab.table.rowCount() == len(idea_replay.SAMPLE_LOGS)
    tab.table.selectRow(1)
    assert tab.current.endswith("commanded_stop.h5")
    assert tab.detection_times() == []
    tab.edit_gate.setValue(0.05)
    tab.replay_again()
    name = str(IMMOBILIZATION)
    assert (
        tab.replays[name].detection_indices
        == replay(load_log(IMMOBILIZATION), gate_speed=0.05).detection_indices
    )
    png = tab.export_png(tmp_path / "plots.png")
    assert not QImage(str(png)).isNull()
    rows = list(
        csv.reader((tmp_path / "m.csv").open() if tab.export_csv(tmp_path / "m.csv") else [])
    )
    assert len(rows) == 1 + len(idea_replay.SAMPLE_LOGS)


def test_bad_files_show_one_error_and_keep_the_rest(qtbot, tab, tmp_path, monkeypatch):
    shown = []
    monkeypatch.setattr(idea_replay, "show_error", lambda parent, msg: shown.append(msg))
    bad = tmp_path / "bad.csv"
    bad.write_text("t,v_X\n0,1\n")
    _open(qtbot, tab, [bad, IMMOBILIZATION])
    assert len(shown) == 1 and "bad.csv" in shown[0] and "missing column" in shown[0]
    assert list(tab.replays) == [str(IMMOBILIZATION)]
    bank = tmp_path / "bank.json"
    bank.write_text("{}")
    assert not tab.set_bank_file(bank)
    assert len(shown) == 2


def test_malformed_log_and_bank_show_the_dialog_and_the_tab_keeps_working(
    qtbot, tab, tmp_path, monkeypatch
):
    shown = []
    monkeypatch.setattr(QMessageBox, "critical", lambda parent, title, text: shown.append(text))
    garbage = tmp_path / "garbage_log.h5"
    garbage.write_bytes(b"this is not an HDF5 file" * 10)
    _open(qtbot, tab, [garbage])
    assert len(shown) == 1 and "garbage_log.h5" in shown[0]
    assert "Unexpected error" not in shown[0] and tab.replays == {}

    bank = tmp_path / "broken_bank.json"
    bank.write_text('{"hypotheses": [')
    assert not tab.set_bank_file(bank)
    assert len(shown) == 2 and "broken_bank.json" in shown[1]
    assert "Unexpected error" not in shown[1]
    assert tab.bank.name == default_bank().name

    _open(qtbot, tab, [IMMOBILIZATION])
    expected = replay(load_log(IMMOBILIZATION))
    assert tab.detection_times() == pytest.approx([d.t_s for d in expected.detections])
    assert len(shown) == 2
