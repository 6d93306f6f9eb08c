"""Model pieces against closed forms and the direct terramechanics solver."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from rover_tools.errors import LogFormatError, ParameterError
from rover_tools.simulation import (
    BulldozingOptions,
    DriveCommand,
    MotorModel,
    RandomWalkSpec,
    RoverBody,
    Scenario,
    SideCommand,
    TerrainField,
    TerrainStep,
    load_scenario,
    scenario_names,
    simulate,
)
from rover_tools.simulation.chassis import SinkageModel
from rover_tools.simulation.engine import build_table, terrain_field
from rover_tools.simulation.kinematics import G, axle_loads, slip_ratio
from rover_tools.simulation.scenario import scenario_file
from rover_tools.simulation.wheel_model import DirectWheelTerrain, GridWheelTerrain
from rover_tools.terramechanics import load_terrain
from rover_tools.wheel_design.rovers import Drivetrain, load_rover


def frostyboy_motor(**changes) -> MotorModel:
    """The drive of the FrostyBoy preset, some values replaced."""
    return MotorModel.from_drivetrain(load_rover("frostyboy").drivetrain, **changes)


def test_slip_follows_eq_5_3_for_driving_and_braking():
    rim = np.array([1.0, 0.5, 2.0, 0.0])
    ground = np.array([0.75, 1.0, 0.0, 0.5])
    expected = [(1.0 - 0.75) / 1.0, (0.5 - 1.0) / 1.0, 1.0, -1.0]
    np.testing.assert_allclose(slip_ratio(rim, ground), expected)


def test_axle_loads_sum_to_the_weight_and_split_by_the_lever_arms():
    rover = RoverBody.preset()
    front, rear = axle_loads(
        rover.mass_kg, rover.d_front_m, rover.d_rear_m, rover.com_height_m, 0.0, 0.0
    )
    weight = rover.mass_kg * G
    assert front + rear == pytest.approx(weight)
    assert front / weight == pytest.approx(rover.d_rear_m / rover.wheelbase_m)
    # accelerating moves m a h / L from the front to the rear axle (eqs 6.10-6.11)
    f2, r2 = axle_loads(
        rover.mass_kg, rover.d_front_m, rover.d_rear_m, rover.com_height_m, 0.0, 1.0
    )
    shift = rover.mass_kg * 1.0 * rover.com_height_m / rover.wheelbase_m
    assert front - f2 == pytest.approx(shift) and r2 - rear == pytest.approx(shift)


class FreeWheels:
    """No terrain resistance: the snow carries any load at 1 cm and the wheels turn freely."""

    def __call__(self, sinkage_m, slip, k, c):
        z = np.asarray(sinkage_m, dtype=float)
        return 1e5 * z, np.zeros_like(z), np.zeros_like(z)

    def equilibrium_sinkage(self, load_N, slip, k, c):
        return np.asarray(load_N, dtype=float) / 1e5


class IdealTraction(FreeWheels):
    """Traction without resistance: the pull grows with slip, the torque is radius x pull."""

    def __init__(self, radius_m: float, stiffness_N: float) -> None:
        self.radius_m = radius_m
        self.stiffness = stiffness_N

    def __call__(self, sinkage_m, slip, k, c):
        normal, _, _ = super().__call__(sinkage_m, slip, k, c)
        pull = self.stiffness * np.asarray(slip)
        return normal, pull, self.radius_m * pull


def quiet_scenario(**changes) -> Scenario:
    motor = frostyboy_motor(torque_noise_Nm=0.0)
    rover = RoverBody.preset(wheel_damping_Nm_per_rad_s=0.0, restoring_moment_Nm_per_rad_s=0.0)
    base = Scenario(name="test", motor=motor, rover=rover, duration_s=3.0)
    return base.replace(**changes)


def test_open_loop_37_5_percent_spins_free_wheels_at_11_5_rad_s():
    result = simulate(quiet_scenario(duration_s=4.0), model=FreeWheels())
    # thesis section 6.3.2: 37.5 % of 48 V is a no-load wheel speed of 11.5 rad/s
    np.testing.assert_allclose(result.wheel_speed[-1], 11.5, rtol=1e-3)
    assert np.all(result.v_x == 0.0)


def test_free_wheel_kinetic_energy_equals_the_work_of_the_wheel_torques():
    scenario = quiet_scenario(command=DriveCommand("open-loop", (SideCommand(0.0, 0.2, 0.4),)))
    r = simulate(scenario, model=FreeWheels())
    inertia = scenario.rover.wheel_inertia_kg_m2
    kinetic = 0.5 * inertia * np.sum(r.wheel_speed**2, axis=1)
    mid_speed = 0.5 * (r.wheel_speed[1:] + r.wheel_speed[:-1])
    work = np.concatenate(([0.0], np.cumsum(np.sum(r.torque[:-1] * mid_speed, axis=1) * r.dt_s)))
    np.testing.assert_allclose(kinetic - kinetic[0], work, rtol=1e-9, atol=1e-9)


def test_rover_kinetic_energy_follows_torque_work_minus_slip_losses():
    scenario = quiet_scenario(
        command=DriveCommand("open-loop", (SideCommand(0.0, 0.3, 0.375),)),
        sinkage=SinkageModel(chassis="roll-compliant"),
        initial_speed_m_s=1.0,
    )
    model = IdealTraction(scenario.rover.wheel_radius_m, 2000.0)
    r = simulate(scenario, model=model)
    rover = scenario.rover
    half = 0.5 * rover.track_m
    side = np.stack([r.v_x - r.yaw_rate * half, r.v_x + r.yaw_rate * half], axis=1)[:, [0, 1, 0, 1]]
    kinetic = (
        0.5 * rover.mass_kg * r.v_x**2
        + 0.5 * rover.yaw_inertia_kg_m2 * r.yaw_rate**2
        + 0.5 * rover.wheel_inertia_kg_m2 * np.sum(r.wheel_speed**2, axis=1)
    )
    mid_w = 0.5 * (r.wheel_speed[1:] + r.wheel_speed[:-1])
    mid_v = 0.5 * (side[1:] + side[:-1])
    torque_work = np.sum(r.torque[:-1] * mid_w, axis=1) * r.dt_s
    terrain_work = (
        np.sum(r.drawbar_N[:-1] * mid_v - r.resistive_torque_Nm[:-1] * mid_w, axis=1) * r.dt_s
    )
    np.testing.assert_allclose(
        kinetic[-1] - kinetic[0], np.sum(torque_work + terrain_work), rtol=1e-9
    )
    # traction without resistance only dissipates by slipping
    terrain_power = np.sum(r.drawbar_N * side - r.resistive_torque_Nm * r.wheel_speed, axis=1)
    assert np.all(terrain_power <= 1e-9)
    assert np.all(side > 0)  # no clipping of the side speeds interfered
    assert r.yaw_rate[-1] > 0.0  # the faster right side turns it towards +y


def test_same_seed_gives_identical_runs_and_other_seeds_differ():
    scenario = load_scenario("fig6_13").replace(duration_s=5.0)
    a, b = simulate(scenario, seed=7), simulate(scenario, seed=7)
    c = simulate(scenario, seed=8)
    np.testing.assert_array_equal(a.v_x, b.v_x)
    np.testing.assert_array_equal(a.torque, b.torque)
    np.testing.assert_array_equal(a.k_kPa_per_m, b.k_kPa_per_m)
    assert not np.array_equal(a.torque, c.torque)


def test_random_walk_increments_have_the_thesis_standard_deviation():
    spec = RandomWalkSpec(k_floor_kPa_per_m=1e-6, c_floor_kPa=1e-6)
    field = TerrainField.with_random_walk(1e4, 1e4, 1.094, spec, 500.0, np.random.default_rng(1))
    # eq. 6.15/6.16: increments n dx with n ~ N(0, sigma), dx = 0.01 m
    assert np.std(np.diff(field.k_walk)) == pytest.approx(50.0 * 0.01, rel=0.03)
    assert np.std(np.diff(field.c_walk)) == pytest.approx(1.0 * 0.01, rel=0.03)
    assert field.k_walk[0] == 1e4


def test_rear_axle_meets_the_walk_one_wheelbase_after_the_front():
    spec = RandomWalkSpec()
    field = TerrainField.with_random_walk(40.0, 1.2, 1.0, spec, 20.0, np.random.default_rng(2))
    front_k, _ = field.at(10.0, 3.5, 1.0)
    rear_k, _ = field.at(10.0, 4.5, 1.0)
    assert front_k[0] == front_k[1] == rear_k[2] == rear_k[3]
    k_before, _ = field.at(3.0, 0.5, None)
    np.testing.assert_array_equal(k_before, 40.0)


def test_terrain_step_applies_under_the_chosen_wheels_from_its_time():
    field = TerrainField(40.0, 1.2, 1.0, steps=[TerrainStep("k", 65.0, (0, 3), time_s=4.0)])
    np.testing.assert_array_equal(field.at(3.99, 0.0, None)[0], [40, 40, 40, 40])
    np.testing.assert_array_equal(field.at(4.0, 0.0, None)[0], [65, 40, 40, 65])


def test_a_walk_of_k_alone_or_c_alone_varies_that_parameter_only():
    """A field with one walk read it and kept the other parameter nominal; a k walk without a
    c walk failed ("'NoneType' object is not subscriptable") and a c walk alone was ignored."""
    walk = np.linspace(1.0, 2.0, 11)
    k_only = TerrainField(40.0, 1.2, 1.0, walk_start_time_s=0.0, walk_step_m=0.1, k_walk=40 * walk)
    c_only = TerrainField(40.0, 1.2, 1.0, walk_start_time_s=0.0, walk_step_m=0.1, c_walk=walk)
    # front wheels 0.55 m along the walk (point 5), rear wheels 1 m behind (before its start)
    k, c = k_only.at(1.0, 0.55, 0.0)
    np.testing.assert_allclose(k, [60.0, 60.0, 40.0, 40.0])
    np.testing.assert_array_equal(c, 1.2)
    k, c = c_only.at(1.0, 0.55, 0.0)
    np.testing.assert_array_equal(k, 40.0)
    np.testing.assert_allclose(c, [1.5, 1.5, 1.0, 1.0])


def test_grid_model_matches_the_direct_solver():
    scenario = load_scenario("fig6_12")
    field = terrain_field(scenario, np.random.default_rng(0))
    options = BulldozingOptions()
    assert scenario.terrain.wheel_terrain.bulldozing_model == "thesis-code"
    grid = GridWheelTerrain(build_table(scenario, field), scenario.wheel, scenario.terrain, options)
    direct = DirectWheelTerrain(scenario.wheel, scenario.terrain, options)
    z = np.array([0.05, 0.08, 0.1, 0.12])
    i = np.array([0.05, 0.2, 0.5, 0.9])
    k = np.array([40.0, 65.0, 50.0, 45.0])
    c = np.array([1.2, 1.2, 1.0, 1.1])
    for g, d in zip(grid(z, i, k, c), direct(z, i, k, c)):
        np.testing.assert_allclose(g, d, rtol=0.02, atol=1.0)
    load = np.array([180.0, 220.0, 260.0, 300.0])
    np.testing.assert_allclose(
        grid.equilibrium_sinkage(load, i, k, c),
        direct.equilibrium_sinkage(load, i, k, c),
        rtol=0.02,
    )


def test_every_shipped_scenario_loads_and_says_where_it_comes_from(tmp_path):
    names = scenario_names()
    for figure in (
        "fig6_10",
        "fig6_11",
        "fig6_12",
        "fig6_13",
        "fig7_3",
        "fig7_4",
        "fig7_5",
        "fig7_6",
    ):
        assert figure in names
    for name in names:
        scenario = load_scenario(name)
        assert scenario.description.startswith(("Thesis fig.", "Section 6.4", "Section 7.4.2"))
        header = scenario_file(name).read_text(encoding="utf-8").split("\nname = ")[0]
        assert header.startswith("# Reproduces "), name
        assert "# Departures" in header, name


def test_bad_scenario_files_raise_a_typed_error_naming_the_file(tmp_path):
    broken = tmp_path / "broken.toml"
    broken.write_text("name = \n", encoding="utf-8")
    with pytest.raises(LogFormatError, match="broken.toml"):
        load_scenario(broken)
    wrong = tmp_path / "wrong.toml"
    wrong.write_text('name = "x"\n[rover]\nchassis = "wobbly"\n', encoding="utf-8")
    with pytest.raises(LogFormatError, match="chassis"):
        load_scenario(wrong)
    with pytest.raises(LogFormatError, match="no such scenario"):
        load_scenario(tmp_path / "missing.toml")


@pytest.mark.parametrize("field", ["mass_kg", "com_height_m", "wheel_damping_Nm_per_rad_s"])
@pytest.mark.parametrize("value", [float("inf"), float("nan")])
def test_a_rover_body_value_that_is_not_finite_is_refused(field, value):
    # mass_kg = inf in a rover file was accepted and ended deep in the wheel model as
    # "IndexError: index -9223372036854775808" (a NaN sinkage cast to a table index)
    with pytest.raises(ParameterError, match=f"{field} must be finite"):
        RoverBody.preset(**{field: value})


def test_invalid_parameters_are_rejected():
    with pytest.raises(ParameterError):
        RoverBody.preset(mass_kg=-1.0)
    with pytest.raises(ParameterError):
        TerrainStep("k", 65.0, (0,), time_s=1.0, distance_m=2.0)
    with pytest.raises(ParameterError):
        DriveCommand("open-loop", (SideCommand(1.0, 0.3, 0.3),))
    with pytest.raises(ParameterError):
        SinkageModel(hold_margin_m=-0.01)


def test_hold_margin_keeps_the_torque_noise_from_lifting_a_wheel_on_uniform_snow():
    """Without a margin the rigid chassis holds up whichever wheel the noise made sink a little
    deeper; with excavation that wheel loses its load and the rover digs in within seconds.
    With the 1 cm margin the same run on uniform snow keeps moving, while the 5 cm k step of
    fig. 6.12 still lifts FR/RL (see test_signatures)."""
    scenario = load_scenario("fig6_12").replace(steps=(), duration_s=6.0)
    assert scenario.sinkage.hold_margin_m == 0.01
    assert "stop" not in simulate(scenario).events
    rigid = dataclasses.replace(scenario.sinkage, hold_margin_m=0.0)
    result = simulate(scenario.replace(sinkage=rigid))
    assert "stop" in result.events and result.t[result.events["stop"]] < 3.0


def test_scenarios_take_frostyboy_from_the_rover_preset_with_table_6_1_values():
    scenario = load_scenario("fig6_12")
    rover = scenario.rover
    table_6_1 = (90.0, 0.265, 1.142, 0.579, 0.515, 0.140, 36.05, 0.415, 0.3, 0.327)
    values = (
        rover.mass_kg,
        rover.wheel_radius_m,
        rover.track_m,
        rover.d_front_m,
        rover.d_rear_m,
        rover.com_height_m,
        rover.yaw_inertia_kg_m2,
        rover.wheel_inertia_kg_m2,
        rover.restoring_moment_Nm_per_rad_s,
        rover.wheel_damping_Nm_per_rad_s,
    )
    np.testing.assert_allclose(values, table_6_1)
    assert scenario.wheel.width_m == 0.45 and scenario.wheel.n_grousers == 68
    assert scenario.motor.current_limit_A == 40.0


def test_sinkage_grows_no_faster_than_free_fall():
    from rover_tools.simulation.chassis import rate_limited

    dt, depth, speed = 0.01, np.zeros(4), np.zeros(4)
    for _ in range(10):
        depth, speed = rate_limited(depth, speed, np.full(4, 1.0), dt)
    # discrete free fall from rest: g dt^2 (1 + 2 + ... + 10)
    np.testing.assert_allclose(depth, G * dt**2 * 55)
    # and it stops at the target without overshoot
    depth, speed = rate_limited(np.full(4, 0.1), np.full(4, 5.0), np.full(4, 0.12), dt)
    np.testing.assert_allclose(depth, 0.12)


class RecordingModel(FreeWheels):
    def __init__(self) -> None:
        self.slips = []

    def equilibrium_sinkage(self, load_N, slip, k, c):
        self.slips.append(np.array(slip, dtype=float))
        return super().equilibrium_sinkage(load_N, slip, k, c)


def test_front_left_load_slip_option_reproduces_the_matlab_load_loop():
    from rover_tools.simulation.chassis import distribute

    slip = np.array([0.1, 0.4, 0.2, 0.3])
    args = (
        np.full(4, 400.0),
        slip,
        np.full(4, 40.0),
        np.full(4, 1.2),
        np.full(4, 0.05),
        np.zeros(4),
        0.01,
    )
    own, matlab = RecordingModel(), RecordingModel()
    distribute(own, SinkageModel(load_slip="own"), *args)
    distribute(matlab, SinkageModel(load_slip="front-left"), *args)
    np.testing.assert_array_equal(own.slips[0], slip)
    np.testing.assert_array_equal(matlab.slips[0], np.full(4, 0.1))


def test_global_bulldozing_cohesion_ignores_the_wheel_cohesion():
    from rover_tools.simulation.wheel_model import Bulldozing

    scenario = load_scenario("fig6_12")
    depth, c = np.full(2, 0.05), np.array([0.6, 1.8])
    own = Bulldozing(scenario.wheel, scenario.terrain, BulldozingOptions(cohesion="wheel"))
    shared = Bulldozing(scenario.wheel, scenario.terrain, BulldozingOptions(cohesion="global"))
    wheel_values = own.resistance_N(depth, c)
    assert wheel_values[1] > wheel_values[0]
    np.testing.assert_allclose(shared.resistance_N(depth, c), own.resistance_N(depth, 1.2))
    # eq. 3.14 is affine in c: the thesis code's cohesion part is 1000 times the SI one's smaller
    options = BulldozingOptions()
    si = Bulldozing(scenario.wheel, scenario.terrain.with_values(bulldozing_model="si"), options)
    weight_only = Bulldozing(
        scenario.wheel, scenario.terrain.with_values(c_kPa=0.0, bulldozing_model="si"), options
    )
    weight = weight_only.resistance_N(depth, 0.0)
    expected = weight + 0.001 * (si.resistance_N(depth, c) - weight)
    np.testing.assert_allclose(wheel_values, expected)
    none = scenario.terrain.with_values(bulldozing_model="none")
    np.testing.assert_array_equal(
        Bulldozing(scenario.wheel, none, options).resistance_N(depth, c), 0
    )


@pytest.mark.parametrize("model", ["si", "thesis-code"])
def test_simulator_bulldozing_matches_the_calculator_drawbar_pull(model):
    from rover_tools.terramechanics import wheel_forces

    scenario = load_scenario("fig6_12")
    scenario = scenario.replace(terrain=scenario.terrain.with_values(bulldozing_model=model))
    direct = DirectWheelTerrain(scenario.wheel, scenario.terrain, BulldozingOptions())
    z, i = np.array([0.04, 0.09]), np.array([0.1, 0.6])
    k, c = np.array([40.0, 55.0]), np.array([1.2, 0.8])
    _, pull, torque = direct(z, i, k, c)
    for n in range(2):
        terrain = scenario.terrain.with_values(k_kPa_per_m=k[n], c_kPa=c[n], slip_sinkage="none")
        reference = wheel_forces(scenario.wheel, terrain, z[n], i[n])
        assert pull[n] == pytest.approx(reference.drawbar_pull_N, rel=1e-9)
        assert torque[n] == pytest.approx(reference.resistive_torque_Nm, rel=1e-9)


@pytest.mark.parametrize(
    "field",
    ["torque_noise_Nm", "kp_V_per_rad_s", "ki_V_per_rad_s", "closed_loop_base_voltage_V"],
)
def test_a_nan_motor_parameter_is_refused(field):
    """NaN passes every ``x < 0`` check and would turn every torque of a run into NaN."""
    with pytest.raises(ParameterError, match=field):
        frostyboy_motor(**{field: float("nan")})


@pytest.mark.parametrize(
    ("changes", "reason"),
    [
        ({"duration_s": float("inf")}, "duration_s"),
        ({"initial_speed_m_s": float("nan")}, "initial_speed_m_s"),
        ({"stop_speed_m_s": float("nan")}, "stop_speed_m_s"),
        ({"output_rate_Hz": 30.0}, "divide"),
    ],
)
def test_scenario_run_settings_are_checked_before_a_run(changes, reason):
    """An infinite duration, a NaN speed or an output rate that does not divide the 100 Hz
    integration rate must fail when the scenario is built, not during or after the run."""
    with pytest.raises(ParameterError, match=reason):
        load_scenario("fig6_10").replace(**changes)


def test_a_scenario_on_a_bekker_snow_is_refused_when_built():
    """The runs vary the Preston-Thomas stiffness k: a Bekker terrain given in code was
    accepted and failed in the run with "'Bekker' object has no attribute 'k_kPa_per_m'"."""
    with pytest.raises(ParameterError, match="Preston-Thomas stiffness k, but terrain bekker-1"):
        Scenario(name="bekker", terrain=load_terrain("bekker-1"), duration_s=1.0)


@pytest.mark.parametrize(
    "values", [(0.0, float("nan"), 1.0), (0.0, 1.0, float("inf")), (float("nan"), 1.0, 1.0)]
)
def test_a_non_finite_drive_command_is_refused(values):
    with pytest.raises(ParameterError, match="finite"):
        SideCommand(*values)


def test_a_drive_the_preset_does_not_describe_is_refused_not_filled_from_another_rover():
    """Yeti's preset gives no no-load line and no winding resistance: its motor must not be
    simulated with FrostyBoy's values (thesis section 6.3.2) behind the user's back."""
    yeti = load_rover("yeti").drivetrain
    with pytest.raises(ParameterError, match="no_load_speed_rad_s"):
        MotorModel.from_drivetrain(yeti)
    given = MotorModel.from_drivetrain(
        yeti, no_load_speed_rad_s=30.0, torque_speed_slope_Nm_per_rad_s=5.0
    )
    assert given.rated_voltage_V == 48.0 and given.current_limit_A == 40.0
    with pytest.raises(ParameterError, match="torque_per_amp"):
        MotorModel.from_drivetrain(
            Drivetrain(rated_voltage_V=48.0, current_limit_A=40.0),
            no_load_speed_rad_s=30.0,
            torque_speed_slope_Nm_per_rad_s=5.0,
        )
