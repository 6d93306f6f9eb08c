"""Rover presets (TOML in ``resources/rovers``): mass, wheels, drivetrain and chassis.

A rover file holds ``name``, ``source``, ``mass_kg``, ``n_wheels``, a ``[wheel]`` table (the
fields of :class:`~rover_tools.terramechanics.Wheel`) and optional ``[drivetrain]`` and
``[chassis]`` tables whose keys carry their units: ``[drivetrain]`` the fields of
:class:`Drivetrain` (``gear_ratio``, ``torque_constant_Nm_per_A``, ``current_limit_A``,
``rated_voltage_V``...), ``[chassis]`` those of :class:`rover_tools.simulation.RoverBody` other
than the mass and wheel radius (``track_m``, ``d_front_m``, ``yaw_inertia_kg_m2``...). A preset
is the one description of a rover: the calculator and the truth model both read it.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path
from typing import Any

from alps_app.resources import resource_path
from rover_tools.errors import LogFormatError, ParameterError
from rover_tools.terramechanics import Wheel


@dataclass(frozen=True)
class Drivetrain:
    """Motor and gearbox of one wheel.

    Attributes
    ----------
    gear_ratio
        Motor turns per wheel turn (40 for FrostyBoy).
    gearbox_efficiency
        Fraction of the motor torque reaching the wheel, in (0, 1] (0.8 for FrostyBoy).
    torque_constant_Nm_per_A
        Motor torque constant, Nm/A, or None when unknown.
    current_limit_A
        Motor-controller current limit, A, or None.
    rated_voltage_V
        Design voltage of the motors, V, or None.
    no_load_wheel_speed_rad_s_per_V
        Slope of the no-load line, wheel rad/s per volt applied, or None.
    winding_resistance_ohm
        Motor winding resistance, ohm, or None; with the torque constant and the no-load line it
        sets the slope of the torque-speed line (:attr:`torque_speed_slope_Nm_per_rad_s`).
    """

    gear_ratio: float = 1.0
    gearbox_efficiency: float = 1.0
    torque_constant_Nm_per_A: float | None = None
    current_limit_A: float | None = None
    rated_voltage_V: float | None = None
    no_load_wheel_speed_rad_s_per_V: float | None = None
    winding_resistance_ohm: float | None = None

    def __post_init__(self) -> None:
        if not self.gear_ratio > 0:
            raise ParameterError(f"gear ratio must be > 0, got {self.gear_ratio}")
        if not 0 < self.gearbox_efficiency <= 1:
            raise ParameterError(
                f"gearbox efficiency must be in (0, 1], got {self.gearbox_efficiency}"
            )
        if self.torque_constant_Nm_per_A is not None and not self.torque_constant_Nm_per_A > 0:
            raise ParameterError(
                f"torque constant must be > 0 Nm/A, got {self.torque_constant_Nm_per_A}"
            )

        for name in (
            "current_limit_A",
            "rated_voltage_V",
            "no_load_wheel_speed_rad_s_per_V",
            "winding_resistance_ohm",
        ):
            value = getattr(self, name)
            if value is not None and not value > 0:
                raise ParameterError(f"drivetrain {name} must be > 0, got {value}")

    @property
    def wheel_torque_per_amp_Nm_per_A(self) -> float | None:
        """Wheel torque per ampere of motor current, Nm/A (thesis section 5.4), or None."""
        if self.torque_constant_Nm_per_A is None:
            return None
        return self.torque_constant_Nm_per_A * self.gear_ratio * self.gearbox_efficiency

    @property
    def torque_limit_Nm(self) -> float | None:
        """Wheel torque at the current limit, Nm, or None."""
        per_amp = self.wheel_torque_per_amp_Nm_per_A
        if per_amp is None or self.current_limit_A is None:
            return None
        return per_amp * self.current_limit_A

    @property
    def no_load_speed_rad_s(self) -> float | None:
        """No-load wheel speed at the rated voltage, rad/s, or None."""
        if self.rated_voltage_V is None or self.no_load_wheel_speed_rad_s_per_V is None:
            return None
        return self.no_load_wheel_speed_rad_s_per_V * self.rated_voltage_V

    @property
    def torque_speed_slope_Nm_per_rad_s(self) -> float | None:
        """Slope of the torque-speed line at the wheel, Nm/(rad/s): the wheel torque per ampere
        times the back-EMF (V per wheel rad/s of the no-load line) over the winding resistance;
        None when one of them is unknown."""
        per_amp = self.wheel_torque_per_amp_Nm_per_A
        per_volt, ohm = self.no_load_wheel_speed_rad_s_per_V, self.winding_resistance_ohm
        if per_amp is None or per_volt is None or ohm is None:
            return None
        return per_amp / per_volt / ohm

    def motor_torque_Nm(self, wheel_torque_Nm: Any) -> Any:
        """Motor torque, Nm, that delivers ``wheel_torque_Nm`` through the gearbox."""
        return wheel_torque_Nm / (self.gear_ratio * self.gearbox_efficiency)

    def motor_current_A(self, wheel_torque_Nm: Any) -> Any:
        """Motor current, A, for a wheel torque (None without a torque constant)."""
        if self.torque_constant_Nm_per_A is None:
            return None
        return self.motor_torque_Nm(wheel_torque_Nm) / self.torque_constant_Nm_per_A


@dataclass(frozen=True)
class Rover:
    """A rover preset.

    Attributes
    ----------
    name, source
        Preset name and where its values come from.
    mass_kg
        Total mass, kg.
    n_wheels
        Number of driven wheels sharing the weight equally.
    wheel
        Wheel geometry.
    drivetrain
        Motor and gearbox.
    chassis
        The ``[chassis]`` table as read: the rigid-body values of the truth model (thesis table
        6.1 for FrostyBoy), keyed by the field names of
        :class:`rover_tools.simulation.RoverBody` (``track_m``, ``d_front_m``...).
    """

    name: str
    mass_kg: float
    n_wheels: int
    wheel: Wheel
    drivetrain: Drivetrain = field(default_factory=Drivetrain)
    source: str = ""
    chassis: dict[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mass_kg) and self.mass_kg > 0):
            raise ParameterError(f"rover mass_kg must be finite and > 0, got {self.mass_kg}")
        if not self.n_wheels >= 1:
            raise ParameterError(f"rover n_wheels must be at least 1, got {self.n_wheels}")


def list_rovers() -> list[str]:
    """Names of the rover presets, sorted."""
    return sorted(path.stem for path in resource_path("rovers").glob("*.toml"))


def load_rover(name_or_path: str | PathLike[str]) -> Rover:
    """A rover from a preset name (see :func:`list_rovers`) or a TOML file."""
    path = Path(name_or_path)
    if not path.is_file():
        path = resource_path("rovers", f"{name_or_path}.toml")
        if not path.is_file():
            raise ParameterError(
                f"{name_or_path!s} is neither a rover file nor a rover preset "
                f"(presets: {', '.join(list_rovers())})"
            )
    try:
        with path.open("rb") as handle:
            document = tomllib.load(handle)
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise LogFormatError(path, f"cannot read rover file: {exc}") from exc
    drive_table = dict(document.get("drivetrain", {}))
    try:
        return Rover(
            name=str(document.get("name", path.stem)),
            mass_kg=float(document["mass_kg"]),
            n_wheels=int(document["n_wheels"]),
            wheel=Wheel(**document["wheel"]),
            drivetrain=Drivetrain(**drive_table),
            source=str(document.get("source", "")),
            chassis=dict(document.get("chassis", {})),
        )
    except (KeyError, TypeError, ValueError, OverflowError) as exc:
        if isinstance(exc, ParameterError):
            raise ParameterError(f"{path}: {exc}") from exc
        raise LogFormatError(path, f"malformed rover file: {exc!r}") from exc
