"""Rigid-body parameters of the simulated rover (thesis table 6.1), read from a rover preset."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from rover_tools.errors import ParameterError
from rover_tools.wheel_design.rovers import Rover, load_rover

DEFAULT_ROVER = "frostyboy"
"""Rover preset of the simulations when a scenario names none (``resources/rovers``)."""

CHASSIS_MODELS = ("rigid", "roll-compliant")
"""``rigid``: per axle the smaller sinkage holds both wheels (thesis eq. 6.12);
``roll-compliant``: each wheel sinks to its own equilibrium (thesis section 6.4)."""


@dataclass(frozen=True)
class RoverBody:
    """Mass, geometry and inertia of a skid-steer four-wheel rover.

    The values come from a rover preset (:meth:`from_rover`, :meth:`preset`): its ``mass_kg``,
    wheel radius and ``[chassis]`` table, whose keys are these field names (FrostyBoy's in
    ``resources/rovers/frostyboy.toml``: thesis table 6.1).

    Attributes
    ----------
    mass_kg
        Total mass m, kg.
    wheel_radius_m
        Wheel radius r_w, m.
    track_m
        Track width t_w between the wheel centre lines, m.
    d_front_m, d_rear_m
        Distances from the centre of mass to the front and rear axles, m (FrostyBoy 0.579,
        0.515; the thesis' MATLAB code uses 0.547 for both).
    com_height_m
        Height h of the centre of mass above the axles, m.
    yaw_inertia_kg_m2
        Yaw moment of inertia I_zz about the centre of mass, kg m^2.
    wheel_inertia_kg_m2
        Moment of inertia I_w of each wheel about its axle, kg m^2.
    restoring_moment_Nm_per_rad_s
        Yaw restoring-moment constant M_res of eq. 6.2, Nm/(rad/s) (FrostyBoy 0.3; the MATLAB
        code uses 100).
    wheel_damping_Nm_per_rad_s
        Drivetrain damping B_w of eqs 6.3-6.6, Nm/(rad/s).
    """

    mass_kg: float
    wheel_radius_m: float
    track_m: float
    d_front_m: float
    d_rear_m: float
    com_height_m: float
    yaw_inertia_kg_m2: float
    wheel_inertia_kg_m2: float
    restoring_moment_Nm_per_rad_s: float
    wheel_damping_Nm_per_rad_s: float

    @classmethod
    def from_rover(cls, rover: Rover, **changes: float) -> RoverBody:
        """The rigid body of a rover preset, with some fields replaced.

        Raises
        ------
        ParameterError
            When the preset's ``[chassis]`` table misses a field or has an unknown key.
        """
        names = {f.name for f in dataclasses.fields(cls)}
        values = {"mass_kg": rover.mass_kg, "wheel_radius_m": rover.wheel.radius_m}
        unknown = sorted(set(rover.chassis) - names)
        if unknown:
            raise ParameterError(f"rover {rover.name}: unknown [chassis] keys {unknown}")
        values.update(rover.chassis)
        values.update(changes)
        missing = sorted(names - set(values))
        if missing:
            raise ParameterError(
                f"rover {rover.name} cannot be simulated: its [chassis] table lacks {missing}"
            )
        return cls(**{k: float(v) for k, v in values.items()})

    @classmethod
    def preset(cls, name: str = DEFAULT_ROVER, **changes: float) -> RoverBody:
        """The rigid body of the rover preset ``name`` (see :meth:`from_rover`)."""
        return cls.from_rover(load_rover(name), **changes)

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            positive = f.name not in (
                "com_height_m",
                "restoring_moment_Nm_per_rad_s",
                "wheel_damping_Nm_per_rad_s",
            )
            if not (math.isfinite(value) and (value > 0 if positive else value >= 0)):
                bound = "> 0" if positive else ">= 0"
                raise ParameterError(f"rover {f.name} must be finite and {bound}, got {value}")

    @property
    def wheelbase_m(self) -> float:
        """Distance between the front and rear axles, m."""
        return self.d_front_m + self.d_rear_m
