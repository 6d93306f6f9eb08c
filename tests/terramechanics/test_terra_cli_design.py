"""The calculator and the ``rover-tools`` wheel commands."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from rover_tools.cli import main
from rover_tools.terramechanics import Terrain, Wheel, solve_wheel
from rover_tools.wheel_design import Drivetrain, design_point

WHEEL_ARGS = ["--mass", "90", "--wheels", "4", "--radius", "0.265", "--width", "0.45"]
JSON_KEYS = {
    "normal_load_N",
    "sinkage_m",
    "theta1_rad",
    "thetam_rad",
    "theta2_rad",
    "compaction_resistance_N",
    "bulldozing_resistance_N",
    "thrust_N",
    "drawbar_pull_N",
    "resistive_torque_Nm",
    "mobility_efficiency",
    "traction_coefficient",
    "motor_torque_Nm",
}


def test_design_point_derived_quantities(frostyboy_wheel: Wheel, poorly_bonded: Terrain) -> None:
    drive = Drivetrain(gear_ratio=40.0, gearbox_efficiency=0.8, torque_constant_Nm_per_A=0.065)
    point = design_point(90.0, 4, frostyboy_wheel, poorly_bonded, 0.25, drive)
    state = solve_wheel(frostyboy_wheel, poorly_bonded, 90.0 * 9.80665 / 4, 0.25)
    assert point.normal_load_N == pytest.approx(90.0 * 9.80665 / 4)
    assert point.sinkage_m == pytest.approx(state.sinkage_m)
    torque = state.resistive_torque_Nm
    assert point.motor_torque_Nm == pytest.approx(torque / (40.0 * 0.8))
    assert point.motor_current_A == pytest.approx(torque / (40.0 * 0.8) / 0.065)
    assert point.mobility_efficiency == pytest.approx(state.drawbar_pull_N / torque)
    assert point.traction_coefficient == pytest.approx(state.drawbar_pull_N / point.normal_load_N)
    assert point.drawbar_pull_N == pytest.approx(
        point.thrust_N - point.compaction_resistance_N - point.bulldozing_resistance_N
    )
    assert point.grousers_sufficient == (point.grousers_required < 68)


def test_wheel_json(capsys: pytest.CaptureFixture[str], poorly_bonded: Terrain) -> None:
    args = ["wheel", *WHEEL_ARGS, "--snow", "poorly-bonded-low-stiffness", "--slip", "0.25"]
    assert main([*args, "--json"]) == 0
    values = json.loads(capsys.readouterr().out)
    assert set(values) >= JSON_KEYS
    assert values["sinkage_m"] == pytest.approx(0.126, rel=0.01)
    assert values["resistive_torque_Nm"] == pytest.approx(23.4, rel=0.01)
    assert values["motor_torque_Nm"] == pytest.approx(values["resistive_torque_Nm"] / 32.0)
    assert values["status"] == "ok"


def test_wheel_with_a_bad_snow_prints_one_line_and_fails(capsys) -> None:
    assert main(["wheel", *WHEEL_ARGS, "--snow", "no-such-snow"]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no-such-snow" in err


def test_wheel_with_a_negative_width_fails_cleanly(capsys) -> None:
    args = ["wheel", "--width", "-0.2", "--snow", "simulation"]
    assert main(args) == 1
    assert "width" in capsys.readouterr().err


def test_sweep_writes_csv_and_png(tmp_path: Path, capsys) -> None:
    out, plot = tmp_path / "sweep.csv", tmp_path / "sweep.png"
    args = ["sweep", "--width", "0.1:0.5:3", "--radius", "0.2:0.5:2", "--mass", "60,90"]
    assert (
        main(
            [*args, "--snow", "well-bonded-high-stiffness", "--out", str(out), "--plot", str(plot)]
        )
        == 0
    )
    with out.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 2 * 3 * 2
    assert {float(r["width_m"]) for r in rows} == {0.1, 0.3, 0.5}
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "12 wheel designs solved" in capsys.readouterr().out


def test_slip_curve_covers_both_table_3_3_snows(tmp_path: Path) -> None:
    out, plot = tmp_path / "curve.csv", tmp_path / "curve.png"
    assert main(["slip-curve", "--slips", "0:1:6", "--out", str(out), "--plot", str(plot)]) == 0
    with out.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert {r["snow"] for r in rows} == {
        "well-bonded-high-stiffness",
        "poorly-bonded-low-stiffness",
    }
    assert len(rows) == 12 and plot.stat().st_size > 0


def test_presets_lists_snows_and_rovers(capsys) -> None:
    assert main(["presets"]) == 0
    out = capsys.readouterr().out
    assert "poorly-bonded-low-stiffness" in out and "frostyboy" in out
