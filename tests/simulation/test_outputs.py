"""Outputs: rover-log conversion, files, plot, CLI, detector reaction and Monte Carlo."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from rover_tools.cli import main
from rover_tools.errors import LogFormatError
from rover_tools.idea import replay
from rover_tools.logio import read_log
from rover_tools.logs import WHEELS
from rover_tools.simulation import load_scenario, run_montecarlo, simulate
from rover_tools.simulation.montecarlo import (
    SUMMARY_COLUMNS,
    run_seeds,
    summarize,
    write_summary_csv,
)


@pytest.fixture(scope="module")
def short_run():
    return simulate(load_scenario("fig6_12").replace(duration_s=2.0))


def test_rover_log_at_10_hz_keeps_every_tenth_sample_and_its_units(short_run):
    coarse = short_run.at_rate(10.0)
    assert coarse.n_samples == 21
    np.testing.assert_allclose(coarse.t, np.arange(21) * 0.1, atol=1e-12)
    log = coarse.to_rover_log()
    np.testing.assert_array_equal(log.v_x, short_run.v_x[::10])
    np.testing.assert_array_equal(log.column("slip_fr"), 100.0 * short_run.slip[::10, 1])
    np.testing.assert_allclose(log.column("pitch"), np.degrees(short_run.pitch[::10]))
    for prefix in ("sinkage", "normal_load", "drawbar", "resistive_torque", "k", "c"):
        for wheel in WHEELS:
            assert f"{prefix}_{wheel}" in log.channels
    for name in ("x", "y", "heading", "yaw_rate"):
        assert name in log.channels


def test_rover_log_files_round_trip_through_logio(short_run, tmp_path):
    log = short_run.at_rate(10.0).to_rover_log()
    from rover_tools.logio import write_log

    for suffix in (".h5", ".csv"):
        back = read_log(write_log(tmp_path / f"run{suffix}", log))
        np.testing.assert_allclose(back.torque, log.torque, rtol=1e-9)
        np.testing.assert_allclose(back.channels["k_rr"], log.channels["k_rr"], rtol=1e-9)


def test_simulated_immobilization_log_carries_event_bounds_for_the_metrics():
    """The log of an immobilized run marks where the speed began its last fall (thesis fig. 7.2)
    so that the replay computes the table 7.1 metrics of the run."""
    log = simulate(load_scenario("fig6_13")).at_rate(10.0).to_rover_log()
    start, stop = log.events["start"], log.events["stop"]
    assert 0 < start < stop
    assert log.v_x[start] == log.v_x[: stop + 1][start:].max()
    assert np.all(np.diff(log.v_x[start : stop + 1]) <= 0)
    metrics = replay(log).metrics
    assert metrics.stop_time_s == pytest.approx(log.t[stop] - log.t[start])
    assert metrics.stop_distance_m == pytest.approx(log.distance[stop] - log.distance[start])


def test_cli_simulate_writes_log_csv_and_png(tmp_path, capsys):
    out, csv, png = tmp_path / "run.h5", tmp_path / "run.csv", tmp_path / "run.png"
    scenario = tmp_path / "short.toml"
    text = (load_scenario_path("fig6_10")).read_text(encoding="utf-8")
    scenario.write_text(text.replace("duration_s = 12.0", "duration_s = 1.0"), encoding="utf-8")
    code = main(
        [
            "simulate",
            str(scenario),
            "--seed",
            "3",
            "--out",
            str(out),
            "--csv",
            str(csv),
            "--plot",
            str(png),
        ]
    )
    assert code == 0
    log = read_log(out)
    assert log.n_samples == 11
    assert read_log(csv).n_samples == 11
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "fig6_10" in capsys.readouterr().out


def test_cli_reports_a_bad_scenario_in_one_line(tmp_path, capsys):
    code = main(["simulate", str(tmp_path / "nope.toml"), "--out", str(tmp_path / "x.h5")])
    err = capsys.readouterr().err.strip()
    assert code == 1
    assert len(err.splitlines()) == 1 and "nope.toml" in err


def load_scenario_path(name: str):
    from rover_tools.simulation.scenario import scenario_file

    return scenario_file(name)


@dataclass
class Flag:
    flag: bool


class FlagsBelowSpeed:
    """A stand-in detector that flags once the rover slows below a speed."""

    def __init__(self, speed_m_s: float) -> None:
        self.speed = speed_m_s

    def update(self, torques, speeds, v):
        return Flag(bool(v < self.speed))


def test_detector_reaction_sends_all_wheels_to_the_reaction_setpoint():
    scenario = load_scenario("fig7_6").replace(duration_s=6.5, detector=False)
    turning = simulate(scenario, detector=FlagsBelowSpeed(-1.0))
    reacting = simulate(scenario, detector=FlagsBelowSpeed(10.0))
    assert "detect_imm" not in turning.events
    # the stand-in flags at the first detector sample: every wheel then runs at 3.5 rad/s,
    # so after 4 s the right side does not speed up for the turn and the rover goes straight
    assert reacting.events["detect_imm"] == 0
    late = slice(int(np.searchsorted(reacting.t, 4.5)), None)
    right = [WHEELS.index("fr"), WHEELS.index("rr")]
    assert turning.wheel_speed[late][:, right].mean() > reacting.wheel_speed[late][:, right].mean()
    assert abs(reacting.yaw_rate[late]).mean() < abs(turning.yaw_rate[late]).mean()
    assert np.all(reacting.detector_flag == 1.0)


def test_monte_carlo_on_a_process_pool_matches_serial_runs(tmp_path):
    scenario = load_scenario("fig6_13").replace(duration_s=5.0)
    summaries = run_montecarlo(scenario, 3, seed=11, workers=2, backend="processes")
    assert [s.run for s in summaries] == [0, 1, 2]
    assert [s.seed for s in summaries] == run_seeds(11, 3)
    serial = simulate(scenario, seed=summaries[1].seed)
    assert summaries[1].min_k_kPa_per_m == pytest.approx(serial.k_kPa_per_m.min())
    path = write_summary_csv(tmp_path / "summary.csv", summaries)
    lines = path.read_text(encoding="utf-8").splitlines()
    assert lines[0].split(",") == list(SUMMARY_COLUMNS)
    assert len(lines) == 4


def test_cli_and_summary_tell_a_commanded_stop_from_an_immobilization(tmp_path, capsys):
    code = main(["simulate", "commanded_stop", "--out", str(tmp_path / "stop.h5")])
    assert code == 0
    line = capsys.readouterr().out
    assert "stopped on command at t = " in line and "immobilized" not in line
    log = read_log(tmp_path / "stop.h5")
    assert "commanded_stop" in log.events and "stop" not in log.events
    summary = summarize(simulate(load_scenario("commanded_stop")))
    assert summary.stopped_on_command and not summary.immobilized
    assert np.isnan(summary.stop_time_s) and np.isnan(summary.lead_time_s)


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ('description = "no name"\n', "needs a name"),
        ('name = "x"\nduration_s = 3.0\n', r"unknown top-level key.*duration_s"),
        ('name = "x"\n[run]\nduraton_s = 3.0\n', r"unknown \[run\] key.*duraton_s"),
        ('name = "x"\n[detector]\nenable = true\n', r"unknown \[detector\] key.*enable"),
        (
            'name = "x"\n[[command]]\ntime_s = 0.0\nleft = 1.0\nright = 1.0\nramp = 2.0\n',
            r"unknown \[\[command\]\] key.*ramp",
        ),
        (
            'name = "x"\n[[terrain.steps]]\nparameter = "k"\nvalue = 65.0\nwheels = ["fl"]\n'
            "time = 4.0\n",
            r"unknown \[\[terrain.steps\]\] key.*time",
        ),
    ],
)
def test_a_misspelt_or_missing_scenario_key_is_named_not_ignored(tmp_path, text, reason):
    """A typo in a key would otherwise silently run the default (10 s instead of 3 s...)."""
    path = tmp_path / "typo.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(LogFormatError, match=reason) as info:
        load_scenario(path)
    assert info.value.path == str(path)


def test_asking_for_dask_without_distributed_is_a_parameter_error(monkeypatch):
    from rover_tools.errors import ParameterError
    from rover_tools.simulation import montecarlo

    monkeypatch.setattr(montecarlo, "_dask_available", lambda: False)
    with pytest.raises(ParameterError, match="distributed"):
        run_montecarlo(load_scenario("fig6_13"), 2, backend="dask")


def test_scenario_text_from_an_editor_is_checked_like_a_file():
    from rover_tools.simulation.scenario import parse_scenario_text

    text = load_scenario_path("fig6_10").read_text(encoding="utf-8")
    assert parse_scenario_text(text, "editor") == load_scenario("fig6_10")
    with pytest.raises(LogFormatError, match=r"unknown \[run\] key") as info:
        parse_scenario_text(text.replace("duration_s", "duraton_s"), "editor")
    assert info.value.path == "editor"
    with pytest.raises(LogFormatError, match="not a readable TOML") as info:
        parse_scenario_text("[run", "editor")
    assert info.value.path == "editor"
