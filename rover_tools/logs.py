"""The rover log: one time series of a four-wheel rover, recorded or simulated.

This is the single schema shared by the truth-model simulator (which writes it) and the IDeA
replay (which reads it). Wheel order is always ``fl, fr, rl, rr`` (front-left, front-right,
rear-left, rear-right) along the last axis of the ``[sample, wheel]`` arrays.

Column names in CSV and HDF5 files follow the FrostyBoy rover logs where they overlap
(thesis chapter 5): ``t`` [s], ``v_X`` [m/s], ``dist`` [m], wheel speeds ``wfl wfr wrl wrr``
[rad/s], wheel torques ``T_fl T_fr T_rl T_rr`` [Nm] and slips ``slip_fl ... slip_rr`` [%].
Any other channel (``pitch`` [deg], ``x``/``y`` [m], ``sinkage_fl`` [m], ``normal_load_fl``
[N], terrain ``k_fl`` [kPa/m] and ``c_fl`` [kPa], ...) is kept in :attr:`RoverLog.channels`
under its column name. Event annotations are 0-based sample indices.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rover_tools.errors import ParameterError

WHEELS = ("fl", "fr", "rl", "rr")
"""Wheel order of every ``[sample, wheel]`` array."""

SPEED_COLUMNS = tuple(f"w{w}" for w in WHEELS)
TORQUE_COLUMNS = tuple(f"T_{w}" for w in WHEELS)
SLIP_COLUMNS = tuple(f"slip_{w}" for w in WHEELS)


@dataclass
class RoverLog:
    """A rover time series at a fixed or variable sample rate.

    Attributes
    ----------
    t
        Time of each sample, s, shape ``(n,)``.
    v_x
        Longitudinal ground speed, m/s.
    wheel_speed
        Wheel angular speeds, rad/s, shape ``(n, 4)`` in :data:`WHEELS` order.
    torque
        Wheel torques, Nm, shape ``(n, 4)``.
    slip
        Wheel slips as a fraction (0.25 = 25 %; files store percent), shape ``(n, 4)``; NaN
        when not recorded (not given, or given empty).
    distance
        Distance travelled, m, shape ``(n,)``; NaN when not recorded (not given, or empty).
    channels
        Every other recorded channel by column name, each of shape ``(n,)``.
    events
        Annotations by name (``start``, ``stop``, ``detect_imm``...), 0-based sample indices.
    source
        Where the log came from (a path, or a description of a simulation).
    """

    t: np.ndarray
    v_x: np.ndarray
    wheel_speed: np.ndarray
    torque: np.ndarray
    slip: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))
    distance: np.ndarray = field(default_factory=lambda: np.zeros(0))
    channels: dict[str, np.ndarray] = field(default_factory=dict)
    events: dict[str, int] = field(default_factory=dict)
    source: str = ""

    def __post_init__(self) -> None:
        self.t = np.asarray(self.t, dtype=float)
        n = self.t.shape[0]
        self.v_x = np.asarray(self.v_x, dtype=float)
        self.wheel_speed = np.asarray(self.wheel_speed, dtype=float)
        self.torque = np.asarray(self.torque, dtype=float)
        self.slip = np.asarray(self.slip, dtype=float)
        if self.slip.size == 0:
            self.slip = np.full((n, 4), np.nan)
        self.distance = np.asarray(self.distance, dtype=float)
        if self.distance.size == 0:
            self.distance = np.full(n, np.nan)
        for name, arr, shape in (
            ("v_x", self.v_x, (n,)),
            ("wheel_speed", self.wheel_speed, (n, 4)),
            ("torque", self.torque, (n, 4)),
            ("slip", self.slip, (n, 4)),
            ("distance", self.distance, (n,)),
        ):
            if arr.shape != shape:
                raise ParameterError(f"RoverLog.{name} must have shape {shape}, got {arr.shape}")
        self.channels = {k: np.asarray(v, dtype=float) for k, v in self.channels.items()}
        for k, v in self.channels.items():
            if v.shape != (n,):
                raise ParameterError(
                    f"RoverLog channel {k!r} must have shape ({n},), got {v.shape}"
                )
        self.events = {k: int(v) for k, v in self.events.items()}

    @property
    def n_samples(self) -> int:
        return int(self.t.shape[0])

    @property
    def sample_interval_s(self) -> float:
        """Median time between samples, s (NaN for fewer than two samples)."""
        return float(np.median(np.diff(self.t))) if self.n_samples > 1 else float("nan")

    def column(self, name: str) -> np.ndarray:
        """One column by its file name (``t``, ``v_X``, ``wfl``, ``T_rr``, ``slip_fl`` in %...)."""
        if name == "t":
            return self.t
        if name == "v_X":
            return self.v_x
        if name == "dist":
            return self.distance
        for cols, arr, scale in (
            (SPEED_COLUMNS, self.wheel_speed, 1.0),
            (TORQUE_COLUMNS, self.torque, 1.0),
            (SLIP_COLUMNS, self.slip, 100.0),
        ):
            if name in cols:
                return arr[:, cols.index(name)] * scale
        try:
            return self.channels[name]
        except KeyError:
            raise KeyError(f"no column {name!r} in rover log {self.source or '(memory)'}") from None

    def column_names(self) -> list[str]:
        """All column names in file order: the standard ones, then the extra channels."""
        return [
            "t",
            "v_X",
            "dist",
            *SPEED_COLUMNS,
            *TORQUE_COLUMNS,
            *SLIP_COLUMNS,
            *self.channels,
        ]
