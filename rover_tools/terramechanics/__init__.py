"""Terramechanics of a rigid wheel in snow (thesis chapter 3), shared by the wheel-design
calculator and the rover truth-model simulator. No GUI imports.

Model
-----
* Pressure-sinkage: Bekker (thesis eq. 3.2) or Preston-Thomas / Wong for snow over a dense
  layer (eq. 3.6) written ``p = k zm (-ln(1 - z/zm))`` with ``k`` in kPa/m, extended by its
  tangent line near ``zm`` (:class:`PrestonThomas`).
* Shear: Mohr-Coulomb (eq. 3.7) with the poorly bonded law (eq. 3.9, ``Ks``) or the well bonded
  law with its hump (eq. 3.8, ``Kw``, ``Kr``); shear displacement eq. 3.10.
* Wong-Reece normal stress under the rim (eqs. 3.3-3.5), ``theta_2`` fixed or from the wheel
  sinkage ratio (eq. 6.14); forces and torque by eqs. 3.11-3.13 with Gauss-Legendre quadrature
  (:func:`wheel_forces`); the sinkage under a load by a bracketed root finder
  (:func:`solve_wheel`); bulldozing eq. 3.14 with Terzaghi's factors; slip-sinkage eqs. 3.15 and
  6.13 (:func:`slip_sinkage`); the grouser criterion eq. 3.16 (:func:`minimum_grousers`).
* Interpolated tables for simulation (:class:`WheelForceTable`).

Units are SI (m, N, Nm, rad) except where the parameter name says otherwise (``k_kPa_per_m``,
``c_kPa``, ``phi_deg``, ``theta2_deg``, ``gamma_kN_per_m3``; Bekker ``kc`` in kN/m^(n+1) and
``kphi`` in kN/m^(n+2)). Signs are documented in :mod:`rover_tools.terramechanics.wheel`: slip
follows thesis eq. 5.3 (positive driving, negative braking), forces are on the wheel with
resistances positive when opposing forward motion, and the resistive torque is positive when it
opposes the wheel's forward rotation.

Departures from the thesis' code
--------------------------------
The thesis' MATLAB implementation departs from its own equations in a few places; this package
follows the equations, in SI units:

* The Bekker rear region uses ``theta_2`` as eq. 3.5 states (the code's Bekker branch ignores it).
* Bulldozing (eq. 3.14): the code adds cohesion in kPa to a weight term in N/m^3, so its
  cohesion part is 1000 times smaller than in SI. Both are available as the terrain's
  ``bulldozing_model`` (``"thesis-code"``, ``"si"``, or ``"none"``); the default is
  ``"thesis-code"``, the one the FrostyBoy logs support (``rover-tools validate``).
* The grouser criterion (eq. 3.16) has the two square roots of its denominator swapped as printed;
  with them the right way round, FrostyBoy needs ``n_g > 92.4 (1 - i)`` grousers, so its 68
  suffice only above about 26 % slip.
* ``theta_2`` is a parameter (chapter 3 used -15 deg, table 6.2 uses -12 deg).
* Eq. 3.6 as printed has no ``zm`` factor; it is included so that ``k`` is the initial slope in
  kPa/m, the unit of the thesis tables.

Other choices: the shear stress takes the sign of the shear displacement (braking);
``theta_m`` is kept within ``[theta_2, theta_1]``; slip-sinkage applies to driving slip only; an
unsupportable load gives the status ``"immobilized"`` rather than NaN. Eq. 3.10 makes the shear
displacement at zero slip small but not zero (third order in ``theta_1``), so a rolling wheel at
zero slip has a small positive thrust.
"""

from alps_app.lazy_exports import lazy_exports

_EXPORTS = {
    "bulldozing_coefficients": "bulldozing",
    "bulldozing_resistance_N": "bulldozing",
    "terzaghi_factors": "bulldozing",
    "minimum_grousers": "grousers",
    "list_presets": "presets",
    "load_terrain": "presets",
    "save_terrain": "presets",
    "terrain_from_mapping": "presets",
    "terrain_to_mapping": "presets",
    "slip_sinkage": "slip_sinkage",
    "STATUS_IMMOBILIZED": "solver",
    "STATUS_OK": "solver",
    "WheelState": "solver",
    "solve_wheel": "solver",
    "WheelForceTable": "tables",
    "first_crossing_sinkage": "tables",
    "Bekker": "terrain",
    "PoorlyBonded": "terrain",
    "PressureModel": "terrain",
    "PrestonThomas": "terrain",
    "ShearModel": "terrain",
    "Terrain": "terrain",
    "WellBonded": "terrain",
    "WheelTerrain": "terrain",
    "Wheel": "wheel",
    "WheelForces": "wheel",
    "contact_angles": "wheel",
    "wheel_forces": "wheel",
}
"""Module of the package holding each public name (imported when the name is read)."""

__getattr__, __all__ = lazy_exports(__name__, _EXPORTS)

# The function shares its module's name: once any import loads the submodule, Python binds the
# package attribute ``slip_sinkage`` to the module and the lazy lookup above is never asked.
# Binding the function here (a numpy-only module) keeps ``terramechanics.slip_sinkage`` the
# function whatever was imported first.
from rover_tools.terramechanics.slip_sinkage import slip_sinkage as slip_sinkage  # noqa: E402
