"""IDeA on the truth model (thesis section 7.4.2): simulated immobilizations are flagged before
the rover stops (figs 7.3-7.6), a commanded stop is not flagged."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pytest

from rover_tools.errors import ParameterError
from rover_tools.idea import replay
from rover_tools.logio import read_log
from rover_tools.simulation import DriveCommand, SideCommand, load_scenario, simulate

NO_LOAD_SPEED_RAD_S = 11.5
"""Wheel no-load speed of FrostyBoy's open-loop command, rad/s (thesis section 6.3.2)."""


@cache
def run(name: str):
    """The shipped scenario ``name`` run with its own seed (once per session)."""
    return simulate(load_scenario(name))


def detection(result) -> int:
    assert "detect_imm" in result.events, "the detector did not flag"
    return result.events["detect_imm"]


def lead(result) -> tuple[float, float]:
    """Time [s] and distance [m] from the first detection to the stop."""
    det, stop = detection(result), result.events["stop"]
    return result.t[stop] - result.t[det], result.distance[stop] - result.distance[det]


@pytest.fixture(scope="module")
def frostyboy_cruise(shared_data: Path) -> tuple[np.ndarray, np.ndarray]:
    """Torques [Nm] and wheel speeds [rad/s] of the nine FrostyBoy events, from 3 s after the
    start of each log to the start of its immobilization."""
    folder = shared_data / "frostyboy_events"
    logs = [read_log(p) for p in sorted(folder.glob("event_*.mat"))]
    if not logs:
        pytest.skip("the FrostyBoy events are not in the reference data")
    torque = np.concatenate([log.torque[30 : log.events["start"]].ravel() for log in logs])
    speed = np.concatenate([log.wheel_speed[30 : log.events["start"]].ravel() for log in logs])
    return torque, speed


def test_torque_speed_slope_matches_the_frostyboy_logs(frostyboy_cruise):
    """Where the wheels turn at 3-11 rad/s they run on the open-loop line through the 11.5 rad/s
    no-load speed: the median of T / (11.5 - omega) is the drive's slope."""
    torque, speed = frostyboy_cruise
    turning = (speed > 3.0) & (speed < 11.0)
    ratio = np.median(torque[turning] / (NO_LOAD_SPEED_RAD_S - speed[turning]))
    motor = load_scenario("fig7_3").motor
    assert motor.torque_speed_slope_Nm_per_rad_s == pytest.approx(ratio, rel=0.03)


def test_stalled_wheels_sit_at_the_current_limit_in_the_logs_and_the_model(shared_data: Path):
    """Thesis section 5.3: the stalled wheels' torques climb to the controllers' 40 A limit. The
    18 V line of the drive reaches that limit before standstill, so a stalled simulated wheel
    is held at it too."""
    folder = shared_data / "frostyboy_events"
    logs = [read_log(p) for p in sorted(folder.glob("event_*.mat"))]
    if not logs:
        pytest.skip("the FrostyBoy events are not in the reference data")
    torque = np.concatenate([log.torque.ravel() for log in logs])
    speed = np.concatenate([log.wheel_speed.ravel() for log in logs])
    motor = load_scenario("fig7_3").motor
    stalled = np.percentile(torque[speed < 1.0], 90)
    assert stalled == pytest.approx(motor.torque_limit_Nm, rel=0.03)
    volts = 0.375 * motor.rated_voltage_V
    assert motor.line_torque(volts, 0.0) == pytest.approx(motor.torque_limit_Nm)
    assert motor.line_torque(volts, 1.0) < motor.torque_limit_Nm


def test_simulated_cruise_lies_where_the_frostyboy_logs_are(frostyboy_cruise):
    """On nominal snow the open-loop rover runs at a (torque, speed) point of the field logs,
    the region of the plane in which the IDeA hypotheses were identified: at the simulated
    wheel speed the logs hold cruise samples, and the simulated torque is within their
    interquartile range."""
    torque, speed = frostyboy_cruise
    result = run("fig7_3")
    cruise = slice(int(np.searchsorted(result.t, 2.0)), int(np.searchsorted(result.t, 4.0)))
    sim_torque = np.median(result.torque[cruise])
    sim_speed = np.median(result.wheel_speed[cruise])
    near = np.abs(speed - sim_speed) < 0.3
    assert near.sum() > 100
    assert np.percentile(torque[near], 25) < sim_torque < np.percentile(torque[near], 75)
    assert np.percentile(speed, 5) < sim_speed < np.percentile(speed, 95)


def test_open_loop_immobilization_is_flagged_before_the_rover_stops():
    result = run("fig7_3")
    assert "stop" in result.events
    det = detection(result)
    assert det < result.events["stop"]
    assert result.v_x[det] > 0.2
    assert result.t[det] > load_scenario("fig7_3").random_walk.start_time_s


def test_closed_loop_flags_earlier_and_further_from_the_stop_than_open_loop():
    open_loop, closed_loop = run("fig7_3"), run("fig7_4")
    assert "stop" in closed_loop.events
    assert detection(closed_loop) < detection(open_loop)
    assert closed_loop.v_x[detection(closed_loop)] > open_loop.v_x[detection(open_loop)]
    (t_open, d_open), (t_closed, d_closed) = lead(open_loop), lead(closed_loop)
    assert t_closed > t_open > 0
    assert d_closed > d_open > 0


def test_turn_is_flagged_before_the_rover_stops():
    result = run("fig7_5")
    det = detection(result)
    assert "stop" in result.events and det < result.events["stop"]
    assert result.v_x[det] > 0.2
    turning = slice(int(np.searchsorted(result.t, 4.0)), det)
    assert result.yaw_rate[turning].mean() > 0, "the rover must turn towards +y"
    assert result.y[det] > 0.5


def test_straight_and_slow_reaction_goes_further_than_the_turn():
    turn, reaction = run("fig7_5"), run("fig7_6")
    det = detection(turn)
    assert detection(reaction) == det
    np.testing.assert_array_equal(reaction.wheel_speed[: det + 1], turn.wheel_speed[: det + 1])
    # after the flag every wheel is driven towards the one reaction setpoint
    late = slice(det + 50, None)
    assert np.ptp(reaction.wheel_speed[late].mean(axis=0)) < np.ptp(
        turn.wheel_speed[late].mean(axis=0)
    )
    assert reaction.events.get("stop", reaction.n_samples) > turn.events["stop"]
    assert reaction.distance[-1] > turn.distance[-1]


def test_commanded_stop_is_not_flagged():
    result = run("commanded_stop")
    assert result.v_x[-1] < 0.02, "the commanded stop must bring the rover to rest"
    assert "detect_imm" not in result.events
    log = result.at_rate(10.0).to_rover_log()
    assert not replay(log).flags.any()


def test_commanded_stop_is_reported_as_a_stop_on_command_not_an_immobilization():
    result = run("commanded_stop")
    assert not result.immobilized and "stop" not in result.events
    halt = result.events["commanded_stop"]
    ramp_start = load_scenario("commanded_stop").command.schedule[-1].time_s
    assert result.t[halt] >= ramp_start
    assert result.outcome() == f"stopped on command at t = {result.t[halt]:.1f} s"


def test_closed_loop_setpoints_ramped_to_zero_are_a_commanded_stop():
    scenario = load_scenario("fig7_4").replace(
        random_walk=None,
        detector=False,
        duration_s=8.0,
        command=DriveCommand(
            "closed-loop", (SideCommand(0.0, 5.0, 5.0), SideCommand(1.5, 0.0, 0.0, ramp_s=0.5))
        ),
    )
    result = simulate(scenario)
    assert "commanded_stop" in result.events and not result.immobilized
    assert result.t[result.events["commanded_stop"]] >= 1.5


def test_detector_in_the_loop_matches_the_replay_of_the_10_hz_log():
    result = run("fig7_4")
    log = result.at_rate(10.0).to_rover_log()
    first = replay(log).detections[0].index
    assert log.events["detect_imm"] == first
    assert result.t[detection(result)] == pytest.approx(log.t[first])


def test_command_ramp_is_linear_from_the_previous_command():
    command = DriveCommand(
        "closed-loop", (SideCommand(0.0, 4.0, 6.0), SideCommand(2.0, 0.0, 0.0, ramp_s=2.0))
    )
    np.testing.assert_allclose(command.values(1.0), [4.0, 6.0, 4.0, 6.0])
    np.testing.assert_allclose(command.values(3.0), [2.0, 3.0, 2.0, 3.0])
    np.testing.assert_allclose(command.values(4.5), 0.0)
    with pytest.raises(ParameterError):
        SideCommand(0.0, 1.0, 1.0, ramp_s=-1.0)
