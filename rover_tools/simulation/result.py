"""The time series of one simulated run and its conversion to a :class:`RoverLog`.

Extra channels of the rover log (:attr:`RoverLog.channels`), per wheel ``W`` in
``fl, fr, rl, rr``:

===========================  =============================================================
``x``, ``y``                 position of the centre of mass, m
``heading``                  heading angle psi, rad (positive towards +y)
``yaw_rate``                 yaw rate, rad/s
``pitch``                    pitch angle beta, deg (as in the FrostyBoy logs)
``a_X``                      longitudinal acceleration, m/s^2
``sinkage_W``                sinkage at which the wheel's forces are evaluated, m
``normal_load_W``            normal load carried by the wheel, N
``drawbar_W``                drawbar pull, N
``resistive_torque_W``       resistive torque of the terrain, Nm
``voltage_W``                voltage applied to the motor, V
``k_W``                      terrain stiffness under the wheel, kPa/m
``c_W``                      terrain cohesion under the wheel, kPa
``detector_flag``            1 from the first detection of the immobilization detector on
===========================  =============================================================

Events of the log (0-based sample indices): those of the run (``stop``, ``commanded_stop``,
``detect_imm``) and, for an immobilization, ``start``: the last sample before ``stop`` at which
the speed still rose, from where it falls to rest (the first bound of thesis fig. 7.2, so that
the metrics of table 7.1 can be computed).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rover_tools.errors import ParameterError
from rover_tools.logs import WHEELS, RoverLog

WHEEL_CHANNELS = {
    "sinkage": "sinkage_m",
    "normal_load": "normal_load_N",
    "drawbar": "drawbar_N",
    "resistive_torque": "resistive_torque_Nm",
    "voltage": "voltage_V",
    "k": "k_kPa_per_m",
    "c": "c_kPa",
}
"""Per-wheel log channel prefix -> :class:`SimulationResult` attribute."""


@dataclass
class SimulationResult:
    """Time series of a run at the integration step (``n`` samples; ``(n, 4)`` per wheel).

    Attributes
    ----------
    t
        Time, s.
    x, y
        Position of the centre of mass, m.
    heading
        Heading psi, rad.
    v_x
        Longitudinal speed, m/s.
    yaw_rate
        Yaw rate, rad/s.
    pitch
        Pitch beta, rad.
    accel
        Longitudinal acceleration, m/s^2.
    distance
        Distance travelled, m.
    wheel_speed
        Wheel angular speeds, rad/s.
    torque
        Torques applied by the motors (with noise), Nm.
    resistive_torque_Nm, drawbar_N, normal_load_N, sinkage_m
        Terrain forces and the sinkage they are evaluated at, per wheel.
    slip
        Slip ratios (eq. 5.3), fraction.
    voltage_V
        Applied motor voltages, V.
    k_kPa_per_m, c_kPa
        Terrain parameters under each wheel.
    detector_flag
        1.0 from the first detection of the immobilization detector on (0 without detector).
    events
        Sample indices: ``detect_imm`` (first detection), ``stop`` (immobilization: the speed
        below the scenario's stop speed while the wheels are driven), ``commanded_stop`` (the
        speed below it while the command asks for a stop).
    source
        A description of the scenario and seed.
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    v_x: np.ndarray
    yaw_rate: np.ndarray
    pitch: np.ndarray
    accel: np.ndarray
    distance: np.ndarray
    wheel_speed: np.ndarray
    torque: np.ndarray
    resistive_torque_Nm: np.ndarray
    drawbar_N: np.ndarray
    normal_load_N: np.ndarray
    sinkage_m: np.ndarray
    slip: np.ndarray
    voltage_V: np.ndarray
    k_kPa_per_m: np.ndarray
    c_kPa: np.ndarray
    detector_flag: np.ndarray
    events: dict[str, int] = field(default_factory=dict)
    source: str = ""

    @property
    def n_samples(self) -> int:
        """Number of time samples."""
        return int(self.t.shape[0])

    @property
    def immobilized(self) -> bool:
        """Whether the rover stopped while its wheels were driven (the ``stop`` event)."""
        return "stop" in self.events

    def outcome(self) -> str:
        """One line on how the run ended: immobilized, stopped on command, or kept moving."""
        if self.immobilized:
            return f"immobilized at t = {self.t[self.events['stop']]:.1f} s"
        if "commanded_stop" in self.events:
            return f"stopped on command at t = {self.t[self.events['commanded_stop']]:.1f} s"
        return "kept moving"

    @property
    def dt_s(self) -> float:
        """Sample interval, s."""
        return float(self.t[1] - self.t[0]) if self.n_samples > 1 else 0.0

    def every(self, stride: int) -> SimulationResult:
        """Every ``stride``-th sample (events mapped to the nearest kept sample at or after)."""
        if stride < 1:
            raise ParameterError(f"stride must be >= 1, got {stride}")
        values: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            values[f.name] = value[::stride] if isinstance(value, np.ndarray) else value
        events = {k: -(-v // stride) for k, v in self.events.items()}
        n = values["t"].shape[0]
        values["events"] = {k: v for k, v in events.items() if v < n}
        return SimulationResult(**values)

    def at_rate(self, rate_Hz: float) -> SimulationResult:
        """The run at ``rate_Hz`` (an integer divisor of the integration rate), e.g. 10 Hz."""
        stride = round(1.0 / (rate_Hz * self.dt_s))
        if stride < 1 or not np.isclose(stride * rate_Hz * self.dt_s, 1.0):
            raise ParameterError(
                f"output rate {rate_Hz} Hz must divide the integration rate {1 / self.dt_s} Hz"
            )
        return self.every(stride)

    def to_rover_log(self) -> RoverLog:
        """The run as a :class:`~rover_tools.logs.RoverLog` (channels in the module docstring)."""
        channels: dict[str, np.ndarray] = {
            "x": self.x,
            "y": self.y,
            "heading": self.heading,
            "yaw_rate": self.yaw_rate,
            "pitch": np.degrees(self.pitch),
            "a_X": self.accel,
        }
        for prefix, attribute in WHEEL_CHANNELS.items():
            values = getattr(self, attribute)
            for j, wheel in enumerate(WHEELS):
                channels[f"{prefix}_{wheel}"] = values[:, j]
        channels["detector_flag"] = self.detector_flag
        return RoverLog(
            t=self.t,
            v_x=self.v_x,
            wheel_speed=self.wheel_speed,
            torque=self.torque,
            slip=self.slip,
            distance=self.distance,
            channels=channels,
            events=self._log_events(),
            source=self.source,
        )

    def _log_events(self) -> dict[str, int]:
        events = dict(self.events)
        if "stop" in events and "start" not in events:
            events["start"] = decline_start(self.v_x, events["stop"])
        return events


def decline_start(v_x: np.ndarray, stop: int) -> int:
    """Index of the last sample before ``stop`` at which the speed ``v_x`` rose (0 if none)."""
    rising = np.flatnonzero(np.diff(np.asarray(v_x)[: stop + 1]) > 0)
    return int(rising[-1]) + 1 if rising.size else 0
