"""The thesis' immobilization signatures, each from a shipped scenario (thesis section 6.4)."""

from __future__ import annotations

import numpy as np
import pytest

from rover_tools.logs import WHEELS
from rover_tools.simulation import load_scenario, scenario_names, simulate
from rover_tools.simulation.montecarlo import run_seeds

FL, FR, RL, RR = (WHEELS.index(w) for w in WHEELS)


def window(result, start_s: float, end_s: float) -> slice:
    return slice(int(np.searchsorted(result.t, start_s)), int(np.searchsorted(result.t, end_s)))


@pytest.fixture(scope="module")
def fig6_10():
    return simulate(load_scenario("fig6_10"))


@pytest.fixture(scope="module")
def fig6_12():
    return simulate(load_scenario("fig6_12"))


def test_fig6_10_k_step_without_excavation_reaches_a_new_steady_state(fig6_10):
    before, after = window(fig6_10, 3.0, 4.0), window(fig6_10, 9.0, 12.0)
    assert "stop" not in fig6_10.events
    # the rover speeds up: the stiffer diagonal sinks less and resists less (section 6.4)
    assert fig6_10.v_x[after].mean() > fig6_10.v_x[before].mean()
    # steady: the speed no longer drifts over the last seconds
    late = fig6_10.v_x[after]
    assert abs(late[-50:].mean() - late[:50].mean()) < 0.05
    # weight moves to the stiffer front-left / rear-right diagonal
    load = fig6_10.normal_load_N[after].mean(axis=0)
    assert load[FL] > load[FR] and load[RR] > load[RL]
    assert fig6_10.slip[after].max() < 0.5


def test_fig6_11_cohesion_drop_without_excavation_does_not_immobilize():
    result = simulate(load_scenario("fig6_11"))
    assert "stop" not in result.events
    after = window(result, 8.0, 12.0)
    slip = result.slip[after].mean(axis=0)
    # the low-cohesion diagonal slips more than the other one
    assert slip[FR] + slip[RL] > slip[FL] + slip[RR]


def test_fig6_12_k_step_with_excavation_immobilizes_the_rigid_rover(fig6_12):
    scenario = load_scenario("fig6_12")
    assert "stop" in fig6_12.events
    stop = fig6_12.events["stop"]
    stop_t = fig6_12.t[stop]
    assert 4.0 < stop_t < scenario.duration_s
    weight = scenario.rover.mass_kg * 9.81
    # weight transfer (eq. 6.12 with excavation): from 0.5 s after the step to the stop the
    # stiffer FL/RR diagonal carries nearly all the weight, the lifted FR/RL slip more
    transfer = window(fig6_12, 4.5, stop_t)
    load = fig6_12.normal_load_N[transfer]
    assert np.all(load[:, FL] + load[:, RR] > 0.9 * load.sum(axis=1))
    slip = fig6_12.slip[transfer].mean(axis=0)
    assert min(slip[FR], slip[RL]) > max(slip[FL], slip[RR])
    # after the stop: FL/RR stalled at the controllers' current limit, FR/RL spinning freely
    # (near the 11.5 rad/s no-load speed of the 18 V command, no load, 100 % slip)
    late = window(fig6_12, stop_t + 0.5, scenario.duration_s)
    torque = fig6_12.torque[late].mean(axis=0)
    speed = fig6_12.wheel_speed[late].mean(axis=0)
    limit = scenario.motor.torque_limit_Nm
    assert torque[FL] > 0.9 * limit and torque[RR] > 0.9 * limit
    assert speed[FL] < 1.0 and speed[RR] < 1.0
    no_load = 0.375 * scenario.motor.no_load_speed_rad_s
    assert speed[FR] > 0.9 * no_load and speed[RL] > 0.9 * no_load
    late_load = fig6_12.normal_load_N[late].mean(axis=0)
    assert late_load[FR] + late_load[RL] < 0.01 * weight
    late_slip = fig6_12.slip[late].mean(axis=0)
    assert late_slip[FR] > 0.95 and late_slip[RL] > 0.95


def test_wheels_of_the_stopped_rover_stay_in_their_ruts(fig6_12):
    """At rest no fresh snow comes under the wheels: their sinkage may grow but not shrink, and
    a stalled wheel does not chatter between rest and full slip."""
    rest = slice(fig6_12.events["stop"], None)
    assert np.all(np.diff(fig6_12.sinkage_m[rest], axis=0) >= -1e-12)
    settled = window(fig6_12, fig6_12.t[fig6_12.events["stop"]] + 0.5, fig6_12.t[-1])
    jumps = np.abs(np.diff(fig6_12.slip[settled], axis=0)) > 0.5
    assert not jumps.any()


def test_fig6_12_rover_without_the_k_step_keeps_moving():
    """The immobilization of fig. 6.12 is caused by the k step, not by the torque noise."""
    scenario = load_scenario("fig6_12").replace(steps=(), duration_s=30.0)
    result = simulate(scenario)
    assert "stop" not in result.events
    assert result.v_x[-100:].mean() > 0.5


def test_every_scenario_simulates_the_same_frostyboy_drive():
    motors = {name: load_scenario(name).motor for name in scenario_names()}
    reference = motors["fig7_3"]
    for name, motor in motors.items():
        assert motor.torque_per_amp_Nm_per_A == reference.torque_per_amp_Nm_per_A, name
        assert motor.torque_speed_slope_Nm_per_rad_s == reference.torque_speed_slope_Nm_per_rad_s
        assert motor.current_limit_A == reference.current_limit_A, name


def test_roll_compliant_rover_keeps_moving_after_the_same_k_step():
    result = simulate(load_scenario("roll_compliant_k_step"))
    assert "stop" not in result.events
    after = window(result, 10.0, 15.0)
    assert result.v_x[after].min() > 0.5
    assert result.slip[after].max() < 0.5
    # each wheel carries half its axle load: no weight transfer across an axle
    load = result.normal_load_N[after]
    np.testing.assert_allclose(load[:, FL], load[:, FR], rtol=1e-9)
    np.testing.assert_allclose(load[:, RL], load[:, RR], rtol=1e-9)


def test_fig6_13_random_walk_of_k_immobilizes_by_high_slip_without_stall():
    scenario = load_scenario("fig6_13")
    result = simulate(scenario)
    assert "stop" in result.events
    stop = result.events["stop"]
    # nominal snow is 40 kPa/m; the rover stops once the front wheels met snow softer than about
    # the 19.2 kPa/m the thesis names
    assert result.k_kPa_per_m[: stop + 1, FL].min() < 21.0
    assert np.all(result.c_kPa == scenario.c_nominal_kPa)
    # after the stop every wheel keeps turning (100 % slip) below the current limit: no stall
    after = window(result, result.t[stop] + 0.5, result.t[stop] + 1.5)
    assert np.all(result.wheel_speed[after].mean(axis=0) > 1.0)
    assert np.all(result.torque[after].mean(axis=0) < 0.95 * scenario.motor.torque_limit_Nm)
    assert np.all(result.slip[after].mean(axis=0) > 0.95)


def test_fig6_13_walks_immobilize_only_where_k_falls_low():
    """Thesis section 6.4: with k alone varying, the roll-compliant rover was immobilized only
    where k fell below about 19 kPa/m; walks that stay stiffer do not stop it."""
    scenario = load_scenario("fig6_13")
    outcomes = []
    for seed in run_seeds(0, 8):
        result = simulate(scenario, seed=seed)
        stop = result.events.get("stop", result.n_samples - 1)
        outcomes.append(("stop" in result.events, result.k_kPa_per_m[: stop + 1, :2].min()))
    assert any(stopped for stopped, _ in outcomes) and not all(s for s, _ in outcomes)
    for stopped, k_min in outcomes:
        if stopped:
            assert k_min < 21.0, outcomes


def test_fig6_13_walk_that_stays_stiff_does_not_immobilize():
    scenario = load_scenario("fig6_13")
    result = simulate(scenario, seed=4118645239)
    assert result.k_kPa_per_m.min() > 33.0
    assert "stop" not in result.events


def test_straight_driving_steady_state_sits_on_the_open_loop_torque_speed_line():
    """Issue signature: on uniform snow in open loop each wheel settles where the 18 V line
    (37.5 % of 48 V) meets the snow's resistive torque plus the drivetrain damping, and the
    drawbar pulls of the four wheels cancel (constant speed)."""
    scenario = load_scenario("fig6_10")
    result = simulate(scenario.replace(duration_s=4.0))
    steady = window(result, 3.0, 4.0)
    speed = result.wheel_speed[steady].mean(axis=0)
    torque = result.torque[steady].mean(axis=0)
    line = scenario.motor.line_torque(0.375 * scenario.motor.rated_voltage_V, speed)
    # 100 samples of the 2.26 Nm torque noise: the mean is within 1 Nm of the line
    np.testing.assert_allclose(torque, line, atol=1.0)
    # loaded: well below the 11.5 rad/s no-load speed of that line (thesis section 6.3.2)
    assert np.all(speed < 0.9 * 0.375 * scenario.motor.no_load_speed_rad_s)
    load = result.resistive_torque_Nm[steady] + (
        scenario.rover.wheel_damping_Nm_per_rad_s * result.wheel_speed[steady]
    )
    np.testing.assert_allclose(torque, load.mean(axis=0), rtol=0.01)
    weight = scenario.rover.mass_kg * 9.81
    assert abs(result.drawbar_N[steady].sum(axis=1).mean()) < 0.01 * weight
