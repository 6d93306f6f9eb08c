"""Time integration of the four-wheel truth model (thesis section 6.3.4).

Each step of ``dt``:

1. terrain ``k`` and ``c`` under each wheel (:class:`TerrainField`), slips from the wheel speeds
   and side speeds (eq. 5.3);
2. pitch from the axle sinkages (eqs 6.7-6.9) and axle loads with the acceleration of the
   previous step (eqs 6.10-6.11);
3. load sharing and rate-limited sinkages (:func:`~rover_tools.simulation.chassis.distribute`);
4. drawbar pulls and resistive torques at those sinkages;
5. motor torques (open-loop line or PI speed control, current limit, Gaussian noise);
6. rigid-body dynamics (eqs 6.1-6.6), integrated by semi-implicit Euler: the speeds are updated
   first and the positions with the new speeds.

A run records when the speed first falls below the scenario's stop speed after
:data:`STOP_AFTER_S`: as a commanded stop (:data:`COMMANDED_STOP`) while the command in force
(the end value of a ramp, or the detector reaction) asks for a ground speed below the stop
speed, and as an immobilization (:data:`STOP`) otherwise, i.e. while the wheels are driven.

The terrain's compaction and bulldozing resistance can stop the rover and a wheel, but not drive
them backwards: when every command drives forwards, the wheel speeds and the ground speeds of
both sides of the rover are kept >= 0 (so a stopped rover neither backs up nor spins on its
resistances).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from alps_app.progress import Task, ensure_task
from rover_tools.simulation.chassis import distribute
from rover_tools.simulation.kinematics import LEFT, axle_loads, pitch_angle, side_speeds, slip_ratio
from rover_tools.simulation.motor import SpeedController
from rover_tools.simulation.result import SimulationResult
from rover_tools.simulation.scenario import Scenario
from rover_tools.simulation.terrain_field import TerrainField
from rover_tools.simulation.wheel_model import (
    DirectWheelTerrain,
    GridWheelTerrain,
    WheelTerrainModel,
)
from rover_tools.terramechanics.tables import WheelForceTable

SLIP_SPEED_FLOOR_M_S = 0.05
"""Smallest denominator of the slip ratio, m/s (keeps eq. 5.3 continuous at standstill)."""

STOP_AFTER_S = 1.0
"""Time before which a low speed (a start from rest) does not count as immobilization, s."""

STOP = "stop"
"""Event of an immobilization: the rover's speed below the stop speed while it is driven."""

COMMANDED_STOP = "commanded_stop"
"""Event of a commanded stop: the speed below the stop speed when the command asks for it."""


class DetectorSample(Protocol):
    """What the integrator reads of a detector's output for one sample."""

    @property
    def flag(self) -> bool:
        """Whether an immobilization is flagged at this sample."""
        ...


class StreamingDetector(Protocol):
    """A streaming immobilization detector such as :class:`rover_tools.idea.Detector`."""

    def update(self, torques: np.ndarray, speeds: np.ndarray, v: float) -> DetectorSample:
        """Feed one sample: wheel torques (Nm) and speeds (rad/s), ground speed ``v`` (m/s)."""
        ...


def sinkage_axis(radius_m: float, n: int) -> np.ndarray:
    """Table sinkages: 0 then geometric from 1 mm to the wheel radius, m."""
    return np.concatenate(([0.0], np.geomspace(1e-3, radius_m, n - 1)))


def _span(low: float, high: float) -> np.ndarray:
    """A two-point table axis covering ``[low, high]`` (the forces are affine in ``k``, ``c``)."""
    if high - low < 1e-9 * max(abs(high), 1.0):
        return np.array([0.5 * low, 1.5 * high + 1e-3])
    return np.array([low, high])


def build_table(scenario: Scenario, field: TerrainField) -> WheelForceTable:
    """Wheel-force table (without bulldozing) covering every ``k`` and ``c`` the run can meet.

    The wheel forces are affine in ``k`` and in ``c``, so two points per terrain axis are exact;
    the resolution in sinkage and slip comes from ``scenario.table``.
    """
    terrain = scenario.terrain.with_values(slip_sinkage="none", bulldozing_model="none")
    res = scenario.table
    return WheelForceTable.build(
        scenario.wheel,
        terrain,
        sinkage_axis(scenario.wheel.radius_m, res.n_sinkage),
        np.linspace(-1.0, 1.0, res.n_slip),
        _span(*field.k_range()),
        _span(*field.c_range()),
    )


def direct_model(scenario: Scenario) -> WheelTerrainModel:
    """The scenario's wheel-terrain model evaluated by the direct solver (reference path)."""
    return DirectWheelTerrain(scenario.wheel, scenario.terrain, scenario.bulldozing)


def terrain_field(scenario: Scenario, rng: np.random.Generator) -> TerrainField:
    """The terrain of the run (random walks drawn from ``rng``, long enough for the run)."""
    k0, c0 = scenario.k_nominal_kPa_per_m, scenario.c_nominal_kPa
    wheelbase = scenario.rover.wheelbase_m
    if scenario.random_walk is None:
        return TerrainField(k0, c0, wheelbase, steps=list(scenario.steps))
    top_speed = scenario.rover.wheel_radius_m * scenario.motor.no_load_speed_rad_s
    return TerrainField.with_random_walk(
        k0,
        c0,
        wheelbase,
        scenario.random_walk,
        scenario.duration_s * top_speed,
        rng,
        steps=list(scenario.steps),
    )


@dataclass
class _Recorder:
    """Preallocated output arrays."""

    n: int

    def __post_init__(self) -> None:
        self.scalars = {
            name: np.zeros(self.n)
            for name in (
                "t",
                "x",
                "y",
                "heading",
                "v_x",
                "yaw_rate",
                "pitch",
                "accel",
                "distance",
                "detector_flag",
            )
        }
        self.wheels = {
            name: np.zeros((self.n, 4))
            for name in (
                "wheel_speed",
                "torque",
                "resistive_torque_Nm",
                "drawbar_N",
                "normal_load_N",
                "sinkage_m",
                "slip",
                "voltage_V",
                "k_kPa_per_m",
                "c_kPa",
            )
        }

    def store(self, step: int, **values: float | np.ndarray) -> None:
        """Record the values of one step by :class:`SimulationResult` field name."""
        for name, value in values.items():
            (self.scalars if name in self.scalars else self.wheels)[name][step] = value

    def result(self, n: int, events: dict[str, int], source: str) -> SimulationResult:
        arrays = {k: v[:n] for k, v in (self.scalars | self.wheels).items()}
        return SimulationResult(**arrays, events=events, source=source)


def simulate(
    scenario: Scenario,
    seed: int | None = None,
    model: WheelTerrainModel | None = None,
    detector: StreamingDetector | None = None,
    task: Task | None = None,
) -> SimulationResult:
    """Run one scenario.

    Parameters
    ----------
    scenario
        The run to simulate.
    seed
        Seed of the :class:`numpy.random.Generator` of the torque noise and random walks
        (``scenario.seed`` when ``None``); equal seeds give identical results.
    model
        Wheel-terrain forces including bulldozing; by default a
        :class:`~rover_tools.simulation.wheel_model.GridWheelTerrain` on a
        :class:`WheelForceTable` built for the scenario; :func:`direct_model` gives the direct
        solver.
    detector
        A streaming immobilization detector with ``update(torques, speeds, v)`` returning an
        object with a boolean ``flag``; by default :class:`rover_tools.idea.Detector` when
        ``scenario.detector`` is set. It runs at ``scenario.output_rate_Hz``.
    task
        Progress (about a hundred reports of the simulated fraction) and cancellation
        (:class:`alps_app.progress.Task`).

    Returns
    -------
    SimulationResult
        The time series at the integration step.

    Raises
    ------
    alps_app.progress.Cancelled
        When the task was cancelled.
    """
    rng = np.random.default_rng(scenario.seed if seed is None else seed)
    field = terrain_field(scenario, rng)
    if model is None:
        model = GridWheelTerrain(
            build_table(scenario, field), scenario.wheel, scenario.terrain, scenario.bulldozing
        )
    if detector is None and scenario.detector:
        from rover_tools.idea import Detector

        detector = Detector()
    return _Integrator(scenario, field, model, rng, detector).run(ensure_task(task))


class _Integrator:
    def __init__(
        self,
        scenario: Scenario,
        field: TerrainField,
        model: WheelTerrainModel,
        rng: np.random.Generator,
        detector: StreamingDetector | None,
    ) -> None:
        self.sc = scenario
        self.field = field
        self.model = model
        self.rng = rng
        self.detector = detector
        self.controller = SpeedController(scenario.motor)

    def initial_depth(self) -> np.ndarray:
        """Static sinkages of the rover at rest on the nominal terrain, m."""
        rover = self.sc.rover
        front, rear = axle_loads(
            rover.mass_kg, rover.d_front_m, rover.d_rear_m, rover.com_height_m, 0.0, 0.0
        )
        k = np.full(4, self.field.k_nominal_kPa_per_m)
        c = np.full(4, self.field.c_nominal_kPa)
        half = 0.5 * np.array([front, front, rear, rear])
        return self.model.equilibrium_sinkage(half, np.zeros(4), k, c)

    def motor_torque(
        self, t: float, omega: np.ndarray, react: bool
    ) -> tuple[np.ndarray, np.ndarray]:
        motor, command = self.sc.motor, self.sc.command
        if react:
            setpoint = np.full(4, command.detector_reaction_rad_s)
            volts = (
                self.controller.voltage(setpoint, omega)
                if command.mode == "closed-loop"
                else motor.voltage_for_speed(setpoint)
            )
        elif command.mode == "closed-loop":
            volts = self.controller.voltage(command.values(t), omega)
        else:
            volts = command.values(t) * motor.rated_voltage_V
        torque = motor.line_torque(volts, omega)
        if motor.torque_noise_Nm > 0:
            torque = torque + self.rng.normal(0.0, motor.torque_noise_Nm, 4)
        return np.clip(torque, -motor.torque_limit_Nm, motor.torque_limit_Nm), volts

    def stop_commanded(self, t: float, react: bool) -> bool:
        """Whether the command in force at ``t`` asks for a ground speed below the stop speed.

        The command in force is the end value of a ramp (a stop being ramped down counts from
        its start) or the detector reaction; an open-loop voltage fraction asks for the no-load
        speed of that voltage.
        """
        sc = self.sc
        if react:
            wheel_speed = np.full(4, sc.command.detector_reaction_rad_s)
        elif sc.command.mode == "closed-loop":
            wheel_speed = sc.command.target_values(t)
        else:
            wheel_speed = sc.command.target_values(t) * sc.motor.no_load_speed_rad_s
        ground_speed = np.max(np.abs(wheel_speed)) * sc.rover.wheel_radius_m
        return bool(ground_speed < sc.stop_speed_m_s)

    def run(self, task: Task) -> SimulationResult:
        sc, rover = self.sc, self.sc.rover
        dt = sc.dt_s
        n = int(round(sc.duration_s / dt)) + 1
        detector_stride = max(1, int(round(1.0 / (sc.output_rate_Hz * dt))))
        progress_stride = max(1, n // 100)
        rec = _Recorder(n)
        r_w, track = rover.wheel_radius_m, rover.track_m
        x = y = heading = yaw_rate = accel = distance = 0.0
        v = sc.initial_speed_m_s
        omega = np.full(4, v / r_w)
        depth = self.initial_depth()
        sink_speed = np.zeros(4)
        load: np.ndarray | None = None
        walk_start: float | None = None
        forward = sc.command.drives_forward()
        react = False
        events: dict[str, int] = {}
        for step in range(n):
            t = step * dt
            walk_time = self.field.walk_start_time_s
            if walk_start is None and walk_time is not None and t >= walk_time:
                walk_start = distance
            k, c = self.field.at(t, distance, walk_start)
            slip = slip_ratio(r_w * omega, side_speeds(v, yaw_rate, track), SLIP_SPEED_FLOOR_M_S)
            front_z = np.min(depth[:2]) if sc.sinkage.chassis == "rigid" else np.mean(depth[:2])
            rear_z = np.min(depth[2:]) if sc.sinkage.chassis == "rigid" else np.mean(depth[2:])
            pitch = pitch_angle(front_z, rear_z, rover.wheelbase_m)
            front, rear = axle_loads(
                rover.mass_kg, rover.d_front_m, rover.d_rear_m, rover.com_height_m, pitch, accel
            )
            axle = np.array([front, front, rear, rear])
            at_rest = v < sc.stop_speed_m_s
            contact = distribute(
                self.model, sc.sinkage, axle, slip, k, c, depth, sink_speed, dt, load, at_rest
            )
            load = contact.load_N
            depth, sink_speed = contact.depth_m, contact.sinking_speed_m_s
            _, pull, resist = self.model(contact.force_sinkage_m, slip, k, c)
            torque, volts = self.motor_torque(t, omega, react)
            if self.detector is not None and step % detector_stride == 0:
                flagged = bool(self.detector.update(torque, omega, v).flag)
                if flagged and "detect_imm" not in events:
                    events["detect_imm"] = step
                    react = sc.command.detector_reaction_rad_s is not None
            rec.store(
                step,
                t=t,
                x=x,
                y=y,
                heading=heading,
                v_x=v,
                yaw_rate=yaw_rate,
                pitch=pitch,
                accel=accel,
                distance=distance,
                detector_flag=float("detect_imm" in events),
                wheel_speed=omega,
                torque=torque,
                resistive_torque_Nm=resist,
                drawbar_N=pull,
                normal_load_N=contact.load_N,
                sinkage_m=contact.force_sinkage_m,
                slip=slip,
                voltage_V=volts,
                k_kPa_per_m=k,
                c_kPa=c,
            )
            if t > STOP_AFTER_S and v < sc.stop_speed_m_s:
                events.setdefault(COMMANDED_STOP if self.stop_commanded(t, react) else STOP, step)
            if step % progress_stride == 0:
                task.check(f"simulation of {sc.name} at t = {t:.2f} s")
                task.progress(step / n, f"simulating {sc.name}")
            force_accel = float(np.sum(pull)) / rover.mass_kg
            yaw_accel = (
                0.5 * track * (np.sum(pull[~LEFT]) - np.sum(pull[LEFT]))
                - rover.restoring_moment_Nm_per_rad_s * yaw_rate
            ) / rover.yaw_inertia_kg_m2
            omega_dot = (
                torque - resist - rover.wheel_damping_Nm_per_rad_s * omega
            ) / rover.wheel_inertia_kg_m2
            v_new, yaw_rate_new = v + force_accel * dt, yaw_rate + yaw_accel * dt
            omega = omega + omega_dot * dt
            if forward:
                v_new, yaw_rate_new = _forward_sides(v_new, yaw_rate_new, track)
                omega = np.maximum(omega, 0.0)
            accel = (v_new - v) / dt
            v, yaw_rate = v_new, yaw_rate_new
            heading += yaw_rate * dt
            x += v * np.cos(heading) * dt
            y += v * np.sin(heading) * dt
            distance += v * dt
        task.progress(1.0, f"simulated {sc.name}")
        return rec.result(n, events, f"simulated: {sc.name}")


def _forward_sides(v: float, yaw_rate: float, track_m: float) -> tuple[float, float]:
    """Speed and yaw rate with the ground speed of each side clipped to >= 0."""
    half = 0.5 * track_m
    left, right = max(v - yaw_rate * half, 0.0), max(v + yaw_rate * half, 0.0)
    return 0.5 * (left + right), (right - left) / track_m
