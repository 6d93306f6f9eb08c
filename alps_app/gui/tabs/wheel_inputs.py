"""The form of the "Wheel design" tab as data: its fields, the core objects they make, and the
curves computed from them on a worker thread (no widgets here).

The snow's models and their parameters come from :mod:`rover_tools.terramechanics.presets`, the
one lookup of terrain models, so the form builds its terrain as a terrain file would.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from alps_app.progress import Task
from rover_tools.errors import RoverToolsError
from rover_tools.terramechanics import Terrain, Wheel
from rover_tools.terramechanics.presets import PRESSURE_MODELS, SHEAR_MODELS, model_parameters
from rover_tools.wheel_design import Drivetrain, slip_curve, sweep, wheel_load_N

CURVE_SLIPS = np.linspace(0.0, 1.0, 26)
SWEEP_POINTS = 12

# (key, label with unit, minimum, maximum)
ROVER_FIELDS = (
    ("mass_kg", "Mass [kg]", 1.0, 1e4),
    ("n_wheels", "Wheels", 1.0, 16.0),
    ("radius_m", "Wheel radius [m]", 0.02, 3.0),
    ("width_m", "Wheel width [m]", 0.01, 3.0),
    ("n_grousers", "Grousers", 0.0, 500.0),
    ("grouser_height_m", "Grouser height [m]", 0.0, 0.5),
    ("gear_ratio", "Gear ratio", 1e-3, 1e4),
    ("gearbox_efficiency", "Gearbox efficiency", 1e-3, 1.0),
)
SNOW_FIELDS = (
    ("k_kPa_per_m", "k [kPa/m]", 1e-3, 1e5),
    ("zm_m", "z_m [m]", 1e-3, 10.0),
    ("kc", "k_c [kN/m^(n+1)]", 0.0, 1e5),
    ("kphi", "k_phi [kN/m^(n+2)]", 0.0, 1e6),
    ("n", "n", 0.01, 10.0),
    ("c_kPa", "Cohesion c [kPa]", 0.0, 1e3),
    ("phi_deg", "Friction angle phi [deg]", 0.0, 89.0),
    ("Ks_m", "K_s [m]", 1e-5, 10.0),
    ("Kw_m", "K_w [m]", 1e-5, 10.0),
    ("Kr", "K_r", 1e-3, 1.0),
    ("c1", "c_1", -5.0, 5.0),
    ("c2", "c_2", -5.0, 5.0),
    ("theta2_deg", "theta_2 [deg]", -89.0, 0.0),
    ("S", "Slip-sinkage S", 0.0, 10.0),
    ("gamma_kN_per_m3", "gamma [kN/m^3]", 0.0, 100.0),
)
PRESSURE_KEYS = model_parameters(PRESSURE_MODELS)
SHEAR_KEYS = model_parameters(SHEAR_MODELS)
WHEEL_TERRAIN_KEYS = ("c1", "c2", "theta2_deg", "S", "gamma_kN_per_m3")
INTEGER_FIELDS = ("n_wheels", "n_grousers")
BULLDOZING_LABELS = {
    "thesis-code": "thesis code (default, supported by the FrostyBoy logs)",
    "si": "SI, eq. 3.14 as printed",
    "none": "none",
}


class FormError(RoverToolsError):
    """A field of the form holds an invalid value."""


@dataclass(frozen=True)
class Inputs:
    """The form's values as core objects."""

    mass_kg: float
    n_wheels: int
    wheel: Wheel
    drivetrain: Drivetrain
    terrain: Terrain
    slip: float


def compute_curves(inputs: Inputs, task: Task) -> dict[str, Any]:
    """Force-slip curve and width/radius design paths for the current inputs (worker thread)."""
    load = wheel_load_N(inputs.mass_kg, inputs.n_wheels)
    task.progress(0.1, "Force-slip curve")
    curve = slip_curve(inputs.wheel, inputs.terrain, load, CURVE_SLIPS)
    if task.cancelled:
        return {}
    task.progress(0.5, "Design paths")
    b, r = inputs.wheel.width_m, inputs.wheel.radius_m
    widths = np.linspace(b, b + 0.4, SWEEP_POINTS)
    radii = np.linspace(r, r + 0.3, SWEEP_POINTS)
    paths = sweep(inputs.terrain, widths, radii, [inputs.mass_kg], inputs.slip, inputs.n_wheels)
    return {"curve": curve, "paths": paths}
