"""Rigid-body parameters of the simulated rover (thesis table 6.1)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from rover_tools.errors import ParameterError

CHASSIS_MODELS = ("rigid", "roll-compliant")
"""``rigid``: per axle the smaller sinkage holds both wheels (thesis eq. 6.12);
``roll-compliant``: each wheel sinks to its own equilibrium (thesis section 6.4)."""


@dataclass(frozen=True)
class RoverBody:
    """Mass, geometry and inertia of a skid-steer four-wheel rover; defaults are FrostyBoy's.

    Attributes
    ----------
    mass_kg
        Total mass m, kg (90).
    wheel_radius_m
        Wheel radius r_w, m (0.265).
    track_m
        Track width t_w between the wheel centre lines, m (1.142).
    d_front_m, d_rear_m
        Distances from the centre of mass to the front and rear axles, m (0.579, 0.515; the
        thesis' MATLAB code uses 0.547 for both).
    com_height_m
        Height h of the centre of mass above the axles, m (0.140).
    yaw_inertia_kg_m2
        Yaw moment of inertia I_zz about the centre of mass, kg m^2 (36.05).
    wheel_inertia_kg_m2
        Moment of inertia I_w of each wheel about its axle, kg m^2 (0.415).
    restoring_moment_Nm_per_rad_s
        Yaw restoring-moment constant M_res of eq. 6.2, Nm/(rad/s) (0.3; the MATLAB code uses
        100).
    wheel_damping_Nm_per_rad_s
        Drivetrain damping B_w of eqs 6.3-6.6, Nm/(rad/s) (0.327).
    """

    mass_kg: float = 90.0
    wheel_radius_m: float = 0.265
    track_m: float = 1.142
    d_front_m: float = 0.579
    d_rear_m: float = 0.515
    com_height_m: float = 0.140
    yaw_inertia_kg_m2: float = 36.05
    wheel_inertia_kg_m2: float = 0.415
    restoring_moment_Nm_per_rad_s: float = 0.3
    wheel_damping_Nm_per_rad_s: float = 0.327

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            positive = f.name not in (
                "com_height_m",
                "restoring_moment_Nm_per_rad_s",
                "wheel_damping_Nm_per_rad_s",
            )
            if not (value > 0 if positive else value >= 0):
                bound = "> 0" if positive else ">= 0"
                raise ParameterError(f"rover {f.name} must be {bound}, got {value}")

    @property
    def wheelbase_m(self) -> float:
        """Distance between the front and rear axles, m."""
        return self.d_front_m + self.d_rear_m
