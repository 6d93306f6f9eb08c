"""``rover-tools idea replay`` and ``rover-tools idea identify``."""

from __future__ import annotations

import json

import pytest

from alps_app.resources import sample_data_path
from rover_tools.cli import main
from rover_tools.idea import load_bank, load_log, replay

IMMOBILIZATION = sample_data_path("rover_logs", "immobilization_run.csv")
STOP = sample_data_path("rover_logs", "commanded_stop.h5")


def test_replay_json_to_stdout(capsys):
    assert main(["idea", "replay", str(IMMOBILIZATION), str(STOP), "--json", "-"]) == 0
    doc = json.loads(capsys.readouterr().out)
    first, second = doc["logs"]
    expected = replay(load_log(IMMOBILIZATION))
    assert first["log"] == str(IMMOBILIZATION)
    assert first["n_samples"] == expected.log.n_samples
    assert [d["index"] for d in first["detections"]] == expected.detection_indices
    assert set(first["detections"][0]) == {"index", "t_s", "v_mps", "pair"}
    assert set(first["metrics"]) == {
        "detection_index",
        "alarms",
        "stop_distance_m",
        "stop_time_s",
        "velocity_at_detect_mps",
        "distance_to_stop_m",
        "time_to_stop_s",
        "early",
    }
    assert first["metrics"]["early"] is False
    assert second["detections"] == []
    assert doc["summary"]["velocity_at_detect_mps"]["n"] == 1


def test_replay_files_and_plots(tmp_path, capsys):
    out = tmp_path / "r.json"
    table = tmp_path / "m.csv"
    code = main(
        [
            "idea",
            "replay",
            str(IMMOBILIZATION),
            "--json",
            str(out),
            "--csv",
            str(table),
            "--plot",
            str(tmp_path / "png"),
            "--average",
            "2",
        ]
    )
    assert code == 0
    assert "detection" in capsys.readouterr().out
    doc = json.loads(out.read_text())
    expected = replay(load_log(IMMOBILIZATION), average=2).detection_indices
    assert [d["index"] for d in doc["logs"][0]["detections"]] == expected
    header, row = table.read_text().splitlines()
    assert header.split(",")[:4] == ["log", "n_samples", "n_detections", "detections"]
    assert row.split(",")[3] == " ".join(map(str, expected))
    for name in ("bank.png", "immobilization_run_replay.png"):
        assert (tmp_path / "png" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_replay_of_a_malformed_log_is_one_line_and_exit_1(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,v_X\n0,1\n")
    assert main(["idea", "replay", str(bad)]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "bad.csv" in err and "missing column" in err


def test_invalid_setting_is_an_error(capsys):
    assert main(["idea", "replay", str(IMMOBILIZATION), "--average", "0"]) == 1
    assert "average" in capsys.readouterr().err


def test_identify_writes_a_bank(tmp_path, capsys):
    out = tmp_path / "bank.json"
    code = main(
        [
            "idea",
            "identify",
            str(IMMOBILIZATION),
            "--segments",
            "nominal:40:start,immobilization:start:stop",
            "--out",
            str(out),
            "--plot",
            str(tmp_path),
        ]
    )
    assert code == 0
    bank = load_bank(out)
    assert bank.n_nominal >= 1 and bank.n_immobilization >= 1
    assert bank.phi[bank.n_nominal :].mean() > bank.phi[: bank.n_nominal].mean()
    assert (tmp_path / "bank.png").is_file()
    assert "nominal" in capsys.readouterr().out


def test_identify_segment_count_must_match(tmp_path, capsys):
    code = main(
        [
            "idea",
            "identify",
            str(IMMOBILIZATION),
            str(IMMOBILIZATION),
            "--segments",
            "nominal:0:9",
            "--segments",
            "nominal:0:9",
            "--segments",
            "nominal:0:9",
            "--out",
            str(tmp_path / "b.json"),
        ]
    )
    assert code == 1
    assert "segments" in capsys.readouterr().err


@pytest.mark.parametrize("spec", ["nominal:0:5000", "nominal:0:50"])
def test_identify_bad_segments(tmp_path, capsys, spec):
    assert (
        main(
            [
                "idea",
                "identify",
                str(IMMOBILIZATION),
                "--segments",
                spec,
                "--out",
                str(tmp_path / "b.json"),
            ]
        )
        == 1
    )
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
