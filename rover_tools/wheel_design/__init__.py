"""Wheel-design calculator (thesis section 3.7): one operating point, sweeps, plots, rovers.

Built on :mod:`rover_tools.terramechanics`; no GUI imports.
"""

from alps_app.lazy_exports import lazy_exports

_EXPORTS = {
    "DesignPoint": "calculator",
    "STANDARD_GRAVITY": "calculator",
    "design_point": "calculator",
    "mobility_efficiency": "calculator",
    "wheel_load_N": "calculator",
    "design_lines": "plots",
    "plot_slip_curves": "plots",
    "plot_sweep": "plots",
    "Drivetrain": "rovers",
    "Rover": "rovers",
    "list_rovers": "rovers",
    "load_rover": "rovers",
    "SlipCurve": "sweeps",
    "SweepResult": "sweeps",
    "slip_curve": "sweeps",
    "slip_curves_to_csv": "sweeps",
    "sweep": "sweeps",
}
"""Module of the package holding each public name (imported when the name is read)."""

__getattr__, __all__ = lazy_exports(__name__, _EXPORTS)
