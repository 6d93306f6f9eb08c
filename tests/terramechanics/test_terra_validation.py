"""The calculator against the FrostyBoy logs (thesis table 6.2 snow): the bulldozing model the
logs support, the acceptance figures of the default, and the validate command's outputs."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from rover_tools.cli import main
from rover_tools.logio import read_log
from rover_tools.terramechanics import Wheel, load_terrain, solve_wheel
from rover_tools.terramechanics.terrain import DEFAULT_BULLDOZING_MODEL, WheelTerrain
from rover_tools.wheel_design import wheel_load_N
from rover_tools.wheel_design.rovers import load_rover
from rover_tools.wheel_design.validation import VALIDATION_COLUMNS, validate

LOGGED_TORQUE_IQR_NM = (28.7, 50.5)
"""Interquartile range of the wheel torques of the site-1 cruise samples (issue statement)."""


@pytest.fixture(scope="module")
def site1_logs(shared_data: Path) -> list:
    folder = shared_data / "frostyboy_events"
    paths = sorted(folder.glob("event_1_*.mat"))
    if len(paths) != 9:
        pytest.skip("the nine site-1 FrostyBoy events are not in the reference data")
    return [read_log(p) for p in paths]


@pytest.fixture(scope="module")
def validation(site1_logs):
    return validate(site1_logs, load_terrain("simulation"), load_rover("frostyboy"))


def test_logged_cruise_matches_the_published_statistics(validation) -> None:
    log = validation.logged
    assert log.cruise_speed_m_s == pytest.approx(1.44, abs=0.01)
    assert log.cruise_torque_Nm == pytest.approx(39.5, abs=0.5)
    assert log.cruise_torque_iqr_Nm == pytest.approx(LOGGED_TORQUE_IQR_NM, abs=0.3)
    assert 0.08 < log.cruise_slip < 0.11


def test_the_default_bulldozing_model_is_the_one_the_logs_support(validation) -> None:
    assert WheelTerrain().bulldozing_model == DEFAULT_BULLDOZING_MODEL == "thesis-code"
    assert validation.supported_model == DEFAULT_BULLDOZING_MODEL
    rms = {m.bulldozing_model: validation.rms(m.bulldozing_model) for m in validation.models}
    assert rms["thesis-code"]["drawbar_pull_N"] < 20.0
    assert rms["si"]["drawbar_pull_N"] > 200.0  # SI: the rover could not move
    assert rms["none"]["drawbar_pull_N"] > 30.0  # no bulldozing: it would accelerate
    # bulldozing does not enter the torque (eq. 3.13): every model has the same torque
    np.testing.assert_array_equal(
        validation.model("si").torque_Nm, validation.model("none").torque_Nm
    )


def test_frostyboy_cruises_at_9_percent_slip_with_the_default() -> None:
    """Acceptance: steady cruise (drawbar pull within +-30 N of zero) with a logged torque."""
    rover = load_rover("frostyboy")
    snow = load_terrain("simulation")
    load = wheel_load_N(rover.mass_kg, rover.n_wheels)
    state = solve_wheel(rover.wheel, snow, load, 0.09)
    assert abs(state.drawbar_pull_N) <= 30.0
    assert LOGGED_TORQUE_IQR_NM[0] <= state.resistive_torque_Nm <= LOGGED_TORQUE_IQR_NM[1]
    si = solve_wheel(rover.wheel, snow.with_values(bulldozing_model="si"), load, 0.09)
    assert si.drawbar_pull_N < -200.0
    assert si.resistive_torque_Nm == pytest.approx(state.resistive_torque_Nm)


def test_thesis_code_bulldozing_scales_only_the_cohesion_term() -> None:
    """Eq. 3.14 is affine in c: with c = 0 the two evaluations agree, and the thesis code's
    cohesion part is the SI one's divided by 1000."""
    wheel, snow = Wheel(0.265, 0.45), load_terrain("simulation")

    def bulldozing(model: str, c: float) -> float:
        terrain = snow.with_values(bulldozing_model=model, c_kPa=c)
        from rover_tools.terramechanics import wheel_forces

        return float(wheel_forces(wheel, terrain, 0.08, 0.1).bulldozing_resistance_N)

    weight = bulldozing("si", 0.0)
    assert bulldozing("thesis-code", 0.0) == pytest.approx(weight)
    si_cohesion = bulldozing("si", 1.2) - weight
    assert bulldozing("thesis-code", 1.2) - weight == pytest.approx(si_cohesion / 1000, rel=1e-9)
    assert bulldozing("none", 1.2) == 0.0


def test_validate_command_writes_csv_and_png(site1_logs, shared_data, tmp_path, capsys) -> None:
    paths = sorted((shared_data / "frostyboy_events").glob("event_1_*.mat"))
    out_csv, out_png = tmp_path / "v.csv", tmp_path / "v.png"
    code = main(["validate", *map(str, paths), "--csv", str(out_csv), "--plot", str(out_png)])
    assert code == 0
    text = capsys.readouterr().out
    assert "bulldozing_model = 'thesis-code'" in text
    rows = list(csv.DictReader(out_csv.open(encoding="utf-8")))
    assert tuple(rows[0]) == VALIDATION_COLUMNS
    assert {r["bulldozing_model"] for r in rows} == {"thesis-code", "si", "none"}
    for row in rows:
        residual = float(row["torque_residual_Nm"])
        assert residual == pytest.approx(
            float(row["logged_torque_Nm"]) - float(row["model_torque_Nm"]), abs=1e-3
        )
        assert row["snow"] == "simulation" and row["rover"] == "frostyboy"
    assert out_png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
