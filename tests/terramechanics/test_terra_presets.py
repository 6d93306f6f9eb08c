"""Presets hold the values of the thesis tables and round-trip through TOML."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from alps_app.resources import resource_path
from rover_tools.errors import ParameterError
from rover_tools.terramechanics import (
    Bekker,
    PrestonThomas,
    list_presets,
    load_terrain,
    save_terrain,
)
from rover_tools.wheel_design import list_rovers, load_rover

# thesis table 3.2 (Preston-Thomas k [kPa/m], zm [m])
TABLE_3_2 = [(59.0, 0.06), (65.0, 0.29), (56.4, 0.35), (27.3, 0.50), (19.2, 0.54)]
# thesis table 3.1 (n, kc [kN/m^(n+1)], kphi [kN/m^(n+2)])
TABLE_3_1 = [(1.6, 4.37, 196.72), (1.6, 2.49, 245.90), (1.44, 10.55, 66.08)]


def test_every_preset_loads_and_cites_the_thesis() -> None:
    names = list_presets()
    assert len(names) >= 20
    for name in names:
        terrain = load_terrain(name)
        assert terrain.name == name
        assert "thesis table" in terrain.source


@pytest.mark.parametrize("n", range(5))
def test_preston_presets_are_table_3_2(n: int) -> None:
    pressure = load_terrain(f"preston-{n + 1}").pressure
    assert isinstance(pressure, PrestonThomas)
    assert (pressure.k_kPa_per_m, pressure.zm_m) == TABLE_3_2[n]


@pytest.mark.parametrize("n", range(3))
def test_bekker_presets_are_table_3_1(n: int) -> None:
    pressure = load_terrain(f"bekker-{n + 1}").pressure
    assert isinstance(pressure, Bekker)
    assert (pressure.n, pressure.kc, pressure.kphi) == TABLE_3_1[n]


def test_table_3_3_and_6_2_snows() -> None:
    poor = load_terrain("poorly-bonded-low-stiffness")
    assert (poor.shear.c_kPa, poor.shear.phi_deg, poor.shear.Ks_m) == (0.6, 9.0, 0.05)
    well = load_terrain("well-bonded-high-stiffness")
    assert (well.shear.c_kPa, well.shear.phi_deg, well.shear.Kw_m, well.shear.Kr) == (
        6.0,
        23.0,
        0.022,
        0.66,
    )
    simulation = load_terrain("simulation").wheel_terrain
    assert (simulation.theta2_deg, simulation.S, simulation.slip_sinkage) == (
        -12.0,
        1.82,
        "modified",
    )


def test_terrain_round_trips_through_toml(tmp_path: Path) -> None:
    original = load_terrain("simulation-sinkage-ratio").with_values(c_kPa=1.7, name="mine")
    again = load_terrain(save_terrain(original, tmp_path / "mine.toml"))
    assert again == original


def test_frostyboy_preset_has_table_6_1() -> None:
    rover = load_rover("frostyboy")
    assert (rover.mass_kg, rover.n_wheels) == (90.0, 4)
    assert (rover.wheel.radius_m, rover.wheel.width_m, rover.wheel.n_grousers) == (0.265, 0.45, 68)
    assert rover.wheel.grouser_height_m == pytest.approx(0.05 * 0.265)
    assert (rover.drivetrain.gear_ratio, rover.drivetrain.gearbox_efficiency) == (40.0, 0.8)
    chassis = rover.chassis
    assert chassis["track_m"] == 1.142
    assert (chassis["d_front_m"], chassis["d_rear_m"]) == (0.579, 0.515)
    assert (chassis["yaw_inertia_kg_m2"], chassis["wheel_inertia_kg_m2"]) == (36.05, 0.415)
    assert set(list_rovers()) >= {"cool-robot", "yeti", "frostyboy"}


def test_the_truth_model_reads_frostyboy_from_its_preset_only(tmp_path: Path) -> None:
    """One description of the rover: a changed preset file changes the simulated body, the
    wheel and the drive line (2.079 Nm/A / 0.6389 rad/s/V / 0.436 ohm = 7.46 Nm/(rad/s))."""
    from rover_tools.simulation import RoverBody
    from rover_tools.simulation.scenario import scenario_from_dict

    body = RoverBody.preset("frostyboy")
    assert (body.mass_kg, body.track_m, body.restoring_moment_Nm_per_rad_s) == (90.0, 1.142, 0.3)
    text = resource_path("rovers", "frostyboy.toml").read_text(encoding="utf-8")
    heavier = tmp_path / "heavy.toml"
    heavier.write_text(
        text.replace("mass_kg = 90.0", "mass_kg = 120.0").replace(
            "track_m = 1.142", "track_m = 1.3"
        ),
        encoding="utf-8",
    )
    scenario = scenario_from_dict({"name": "x", "rover": {"preset": str(heavier)}})
    assert (scenario.rover.mass_kg, scenario.rover.track_m) == (120.0, 1.3)
    assert scenario.wheel == load_rover("frostyboy").wheel
    assert scenario.motor.torque_speed_slope_Nm_per_rad_s == pytest.approx(7.46, abs=0.01)
    assert scenario.motor.torque_limit_Nm == pytest.approx(83.2, abs=0.1)
    with pytest.raises(ParameterError, match="lacks"):
        RoverBody.preset("cool-robot")


def test_frostyboy_torque_constant_matches_the_logged_torque_per_current(shared_data: Path) -> None:
    """The rover logs derive wheel torque from motor current (thesis section 5.3): the preset's
    torque constant through the 40:1, 80 % gearbox must reproduce that ratio."""
    from scipy.io import loadmat

    event = loadmat(
        shared_data / "frostyboy_events" / "event_1_1.mat", squeeze_me=True, struct_as_record=False
    )["e"]
    current = np.asarray(event.current_fl, dtype=float)
    torque = np.asarray(event.T_fl, dtype=float)
    loaded = np.abs(current) > 2.0
    logged = np.median(torque[loaded] / current[loaded])
    drive = load_rover("frostyboy").drivetrain
    wheel_torque_per_amp = (
        drive.torque_constant_Nm_per_A * drive.gear_ratio * drive.gearbox_efficiency
    )
    assert wheel_torque_per_amp == pytest.approx(logged, rel=1e-3)
