"""Honest outputs of the calculator: immobilized points without forces, warnings, settings in
every CSV, and plots that show what was dropped."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from rover_tools.cli import main
from rover_tools.terramechanics import Wheel, load_terrain
from rover_tools.wheel_design import design_point, load_rover, slip_curve, sweep
from rover_tools.wheel_design.plots import slip_curves_figure
from rover_tools.wheel_design.sweeps import SLIP_COLUMNS, SWEEP_COLUMNS

FORCE_COLUMNS = ("sinkage_m", "thrust_N", "drawbar_pull_N", "resistive_torque_Nm")


def test_an_overloaded_wheel_is_immobilized_without_forces(capsys) -> None:
    """900 kg on FrostyBoy's wheels: the table 6.2 snow cannot carry 2.2 kN above the axle."""
    args = ["wheel", "--mass", "900", "--snow", "simulation", "--slip", "0.09", "--json"]
    assert main(args) == 0
    values = json.loads(capsys.readouterr().out)
    assert values["status"] == "immobilized"
    for key in ("sinkage_m", "drawbar_pull_N", "resistive_torque_Nm", "thrust_N"):
        assert values[key] is None
    assert values["warnings"] and values["warnings"][0].startswith("immobilized")
    assert values["normal_load_N"] == pytest.approx(900 * 9.80665 / 4)


def test_warnings_name_negative_pull_motor_limit_and_grousers() -> None:
    rover = load_rover("frostyboy")
    si = load_terrain("simulation").with_values(bulldozing_model="si")
    point = design_point(90, 4, rover.wheel, si, 0.09, rover.drivetrain)
    assert point.status == "ok" and point.drawbar_pull_N < 0
    assert any(w.startswith("negative drawbar pull") for w in point.warnings)
    # eq. 3.16: FrostyBoy's 68 grousers suffice only above about 26 % slip
    assert not point.grousers_sufficient
    assert any(w.startswith("grousers insufficient") for w in point.warnings)
    # table 3.3 well-bonded snow at 20 % slip: 160 Nm, beyond the 83 Nm of the 40 A limit
    best = design_point(
        90, 4, rover.wheel, load_terrain("well-bonded-high-stiffness"), 0.2, rover.drivetrain
    )
    assert best.resistive_torque_Nm > rover.drivetrain.torque_limit_Nm
    assert any("above the motor's limit 83.2 Nm" in w for w in best.warnings)
    assert not any(w.startswith("negative") for w in best.warnings)


def test_wheel_text_output_flags_the_warnings(capsys) -> None:
    assert main(["wheel", "--snow", "simulation", "--slip", "0.09", "--bulldozing", "si"]) == 0
    captured = capsys.readouterr()
    assert "bulldozing_model           si" in captured.out
    assert "WARNING: negative drawbar pull" in captured.err


def test_sweep_csv_has_settings_and_empty_forces_where_immobilized(tmp_path) -> None:
    result = sweep(
        load_terrain("poorly-bonded-low-stiffness"), [0.1, 0.45], [0.2, 0.265], [60.0, 300.0], 0.25
    )
    assert (result.status == "immobilized").any() and (result.status == "ok").any()
    rows = list(csv.DictReader(result.to_csv(tmp_path / "s.csv").open(encoding="utf-8")))
    assert tuple(rows[0]) == SWEEP_COLUMNS
    for row in rows:
        assert (row["snow"], row["bulldozing_model"], row["slip"], row["n_wheels"]) == (
            "poorly-bonded-low-stiffness",
            "thesis-code",
            "0.25",
            "4",
        )
        empty = [row[c] == "" for c in ("sinkage_m", "drawbar_pull_N", "resistive_torque_Nm")]
        assert all(empty) == (row["status"] == "immobilized")
        assert any(empty) == all(empty)


def test_slip_curve_csv_records_rover_load_and_models(tmp_path) -> None:
    out = tmp_path / "c.csv"
    args = ["slip-curve", "--snow", "simulation", "--mass", "400", "--slips", "0,0.1,0.5", "--out"]
    assert main([*args, str(out)]) == 0
    rows = list(csv.DictReader(out.open(encoding="utf-8")))
    assert tuple(rows[0]) == SLIP_COLUMNS
    assert {(r["rover"], r["bulldozing_model"], r["slip_sinkage"]) for r in rows} == {
        ("frostyboy", "thesis-code", "modified")
    }
    assert float(rows[0]["load_N"]) == pytest.approx(400 * 9.80665 / 4, rel=1e-5)
    assert rows[-1]["status"] == "immobilized"
    assert all(rows[-1][c] == "" for c in FORCE_COLUMNS)


def test_a_fully_immobilized_curve_has_no_line_in_the_legend() -> None:
    wheel = Wheel(0.265, 0.45)
    slips = np.linspace(0.0, 1.0, 5)
    mobile = slip_curve(wheel, load_terrain("simulation"), 220.0, slips)
    stuck = slip_curve(wheel, load_terrain("poorly-bonded-low-stiffness"), 4000.0, slips)
    assert stuck.immobilized and not mobile.immobilized
    figure = slip_curves_figure([mobile, stuck])
    labels = figure.axes[0].get_legend_handles_labels()[1]
    assert "simulation: drawbar pull" in labels
    assert "poorly-bonded-low-stiffness: immobilized" in labels
    assert not any(label.startswith("poorly-bonded-low-stiffness: d") for label in labels)
    assert not any(label == "poorly-bonded-low-stiffness: thrust" for label in labels)


def test_help_states_the_departures_from_the_thesis(capsys) -> None:
    with pytest.raises(SystemExit):
        main(["wheel", "--help"])
    text = capsys.readouterr().out
    assert "eq. 3.5" in text and "fig. 3.6b" in text and "SI" in text
