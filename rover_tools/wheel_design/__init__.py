"""Wheel-design calculator (thesis section 3.7): one operating point, sweeps, plots, rovers.

Built on :mod:`rover_tools.terramechanics`; no GUI imports.
"""

from rover_tools.wheel_design.calculator import (
    STANDARD_GRAVITY,
    DesignPoint,
    design_point,
    mobility_efficiency,
    wheel_load_N,
)
from rover_tools.wheel_design.plots import design_lines, plot_slip_curves, plot_sweep
from rover_tools.wheel_design.rovers import Drivetrain, Rover, list_rovers, load_rover
from rover_tools.wheel_design.sweeps import (
    SlipCurve,
    SweepResult,
    slip_curve,
    slip_curves_to_csv,
    sweep,
)

__all__ = [
    "STANDARD_GRAVITY",
    "DesignPoint",
    "Drivetrain",
    "Rover",
    "SlipCurve",
    "SweepResult",
    "design_lines",
    "design_point",
    "list_rovers",
    "load_rover",
    "mobility_efficiency",
    "plot_slip_curves",
    "plot_sweep",
    "slip_curve",
    "slip_curves_to_csv",
    "sweep",
    "wheel_load_N",
]
