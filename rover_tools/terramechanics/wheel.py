"""Forces on a rigid wheel at a given sinkage and slip (Wong-Reece, thesis eqs. 3.3-3.14).

Conventions
-----------
* Angles are measured at the axle from bottom dead centre, positive towards the direction of
  travel: the rim enters the snow at ``theta_1 > 0`` (``cos theta_1 = 1 - z / r``), the normal
  stress peaks at ``theta_m`` and the rim leaves the snow at ``theta_2 <= 0``.
* Slip ``i`` follows thesis eq. 5.3: ``(r w - v) / (r w)`` when driving (``0 < i <= 1``) and
  ``(r w - v) / v`` when braking (``-1 <= i < 0``).
* Forces on the wheel, N: ``normal_force_N`` upwards (the vertical load the snow carries),
  ``thrust_N`` and ``drawbar_pull_N`` forwards, ``compaction_resistance_N`` and
  ``bulldozing_resistance_N`` backwards (positive values resist motion).
* ``resistive_torque_Nm`` is the torque of the shear stresses about the axle, positive when it
  resists the wheel's forward rotation; it is the torque a driving motor must supply.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from rover_tools.errors import ParameterError
from rover_tools.terramechanics.bulldozing import bulldozing_resistance_N
from rover_tools.terramechanics.terrain import Terrain

QUADRATURE_NODES = 32
"""Gauss-Legendre nodes in each of the front and rear regions of the contact patch."""

_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(QUADRATURE_NODES)


@dataclass(frozen=True)
class Wheel:
    """A rigid wheel, optionally with grousers.

    Attributes
    ----------
    radius_m
        Radius, m (> 0), to the grouser tips when there are grousers.
    width_m
        Width, m (> 0).
    n_grousers
        Number of grousers around the rim (only used by the grouser criterion, eq. 3.16).
    grouser_height_m
        Grouser height, m, in [0, radius).
    """

    radius_m: float
    width_m: float
    n_grousers: int = 0
    grouser_height_m: float = 0.0

    def __post_init__(self) -> None:
        r = np.asarray(self.radius_m, dtype=float)
        b = np.asarray(self.width_m, dtype=float)
        h = np.asarray(self.grouser_height_m, dtype=float)
        if not (np.all(np.isfinite(r)) and np.all(r > 0)):
            raise ParameterError(f"wheel radius must be > 0 m, got {self.radius_m}")
        if not (np.all(np.isfinite(b)) and np.all(b > 0)):
            raise ParameterError(f"wheel width must be > 0 m, got {self.width_m}")
        if int(self.n_grousers) != self.n_grousers or self.n_grousers < 0:
            raise ParameterError(f"number of grousers must be an integer >= 0: {self.n_grousers}")
        if not (np.all(np.isfinite(h)) and np.all(h >= 0) and np.all(h < r)):
            raise ParameterError(
                f"grouser height must be in [0, radius) m, got {self.grouser_height_m}"
            )


@dataclass(frozen=True)
class WheelForces:
    """Forces and contact angles of a wheel at one sinkage and slip (arrays broadcast together).

    :func:`wheel_forces` gives arrays (0-d for scalar inputs); the :class:`WheelState` of
    :func:`~rover_tools.terramechanics.solver.solve_wheel` for scalar inputs holds floats.

    Attributes
    ----------
    sinkage_m
        Sinkage of the lowest point of the rim below the undisturbed surface, m.
    slip
        Slip ratio (thesis eq. 5.3).
    normal_force_N
        Vertical load carried by the snow, N (thesis eq. 3.11).
    thrust_N
        Gross thrust, the forward resultant of the shear stresses, N (first term of eq. 3.12).
    compaction_resistance_N
        Backward resultant of the normal stresses, N (second term of eq. 3.12).
    bulldozing_resistance_N
        Resistance of the snow pushed ahead of the wheel, N (eq. 3.14; 0 when disabled).
    drawbar_pull_N
        ``thrust - compaction - bulldozing``, N.
    resistive_torque_Nm
        Torque of the shear stresses about the axle, Nm, positive resisting the rotation (eq. 3.13).
    theta1_rad, thetam_rad, theta2_rad
        Entry angle, angle of maximum stress (eq. 3.3) and exit angle, rad.
    """

    sinkage_m: np.ndarray | float
    slip: np.ndarray | float
    normal_force_N: np.ndarray | float
    thrust_N: np.ndarray | float
    compaction_resistance_N: np.ndarray | float
    bulldozing_resistance_N: np.ndarray | float
    drawbar_pull_N: np.ndarray | float
    resistive_torque_Nm: np.ndarray | float
    theta1_rad: np.ndarray | float
    thetam_rad: np.ndarray | float
    theta2_rad: np.ndarray | float

    def as_dict(self) -> dict[str, np.ndarray | float]:
        """The fields by name, 0-d arrays as Python floats."""
        return {f.name: _plain(getattr(self, f.name)) for f in fields(self)}


def _plain(value: np.ndarray | float) -> np.ndarray | float:
    array = np.asarray(value)
    return float(array) if array.ndim == 0 else array


def check_slip(slip: np.ndarray | float) -> np.ndarray:
    """Slip as a float array, or :class:`~rover_tools.errors.ParameterError` outside [-1, 1]."""
    i = np.asarray(slip, dtype=float)
    if not np.all(np.isfinite(i)) or np.any(np.abs(i) > 1.0):
        raise ParameterError(f"slip must be in [-1, 1] (thesis eq. 5.3), got {slip}")
    return i


def contact_angles(
    radius_m: np.ndarray | float, terrain: Terrain, sinkage_m: np.ndarray, slip: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Entry, maximum-stress and exit angles ``theta_1, theta_m, theta_2``, rad.

    ``theta_m = (c1 + c2 i) theta_1`` (thesis eq. 3.3), kept within ``[theta_2, theta_1]`` so that
    strong braking slips cannot move the stress peak out of the contact patch; ``theta_2`` is
    fixed or follows thesis eq. 6.14.
    """
    r = np.asarray(radius_m, dtype=float)
    wt = terrain.wheel_terrain
    theta1 = np.arccos(np.clip(1.0 - sinkage_m / r, -1.0, 1.0))
    theta2 = wt.theta2_rad(sinkage_m, r)
    thetam = np.clip((wt.c1 + wt.c2 * slip) * theta1, theta2, theta1)
    return theta1, thetam, theta2


def _gauss_nodes(lower: np.ndarray, upper: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on ``[lower, upper]`` along a new last axis."""
    half = 0.5 * (upper - lower)[..., None]
    mid = 0.5 * (upper + lower)[..., None]
    return mid + half * _NODES, half * _WEIGHTS


def wheel_forces(
    wheel: Wheel, terrain: Terrain, sinkage_m: np.ndarray | float, slip: np.ndarray | float
) -> WheelForces:
    """Forces on a wheel held at a given sinkage and slip (vectorised over arrays).

    Normal stress: the pressure-sinkage law of the terrain at the local depth
    ``r (cos theta - cos theta_1)`` in the front region (thesis eq. 3.4), and at the mirrored
    front angle ``theta_1 - (theta - theta_2)/(theta_m - theta_2) (theta_1 - theta_m)`` in the
    rear region (eq. 3.5). The rear region always uses ``theta_2``; the thesis' code drops it from
    its Bekker rear region. Shear stress: the terrain's shear law (eq. 3.8 or 3.9) at the shear
    displacement ``j = r [(theta_1 - theta) - (1 - i)(sin theta_1 - sin theta)]`` (eq. 3.10).
    The integrals of eqs. 3.11-3.13 use Gauss-Legendre quadrature on each region.

    Parameters
    ----------
    wheel
        The wheel (its fields may be arrays that broadcast with ``sinkage_m`` and ``slip``).
    terrain
        The terrain.
    sinkage_m
        Sinkage, m, in [0, radius].
    slip
        Slip ratio, in [-1, 1].

    Returns
    -------
    WheelForces
        Forces at the broadcast shape of the inputs; see the module docstring for the signs.
    """
    i = check_slip(slip)
    r = np.asarray(wheel.radius_m, dtype=float)
    b = np.asarray(wheel.width_m, dtype=float)
    z = np.asarray(sinkage_m, dtype=float)
    if not np.all(np.isfinite(z)) or np.any(z < 0) or np.any(z > r):
        raise ParameterError(f"sinkage must be in [0, wheel radius] m, got {sinkage_m}")
    z, i, r, b = np.broadcast_arrays(z, i, r, b)
    return forces_at(terrain, z, i, r, b)


def forces_at(
    terrain: Terrain, z: np.ndarray, i: np.ndarray, r: np.ndarray, b: np.ndarray
) -> WheelForces:
    """:func:`wheel_forces` on already checked arrays of one shape (sinkage m, slip, radius m,
    width m); the kernel shared by the solver, the sweeps and the tables."""
    theta1, thetam, theta2 = contact_angles(r, terrain, z, i)
    cos1, sin1 = np.cos(theta1)[..., None], np.sin(theta1)[..., None]
    r_, b_, i_ = r[..., None], b[..., None], i[..., None]
    front, w_front = _gauss_nodes(thetam, theta1)
    rear, w_rear = _gauss_nodes(theta2, thetam)
    span = np.where(thetam > theta2, thetam - theta2, 1.0)[..., None]
    mirrored = theta1[..., None] - (rear - theta2[..., None]) / span * (theta1 - thetam)[..., None]
    theta = np.concatenate([front, rear], axis=-1)
    weight = np.concatenate([w_front, w_rear], axis=-1)
    stress_angle = np.concatenate([front, mirrored], axis=-1)
    sigma = terrain.pressure.pressure_Pa(r_ * (np.cos(stress_angle) - cos1), b_)
    j = r_ * ((theta1[..., None] - theta) - (1.0 - i_) * (sin1 - np.sin(theta)))
    tau = terrain.shear.shear_stress_Pa(sigma, j)
    cos_t, sin_t = np.cos(theta), np.sin(theta)
    normal = r * b * np.sum(weight * (sigma * cos_t + tau * sin_t), axis=-1)
    thrust = r * b * np.sum(weight * tau * cos_t, axis=-1)
    compaction = r * b * np.sum(weight * sigma * sin_t, axis=-1)
    torque = r**2 * b * np.sum(weight * tau, axis=-1)
    wt = terrain.wheel_terrain
    if wt.bulldozing:
        depth = r * (np.cos(thetam) - np.cos(theta1))
        soil = terrain.shear
        bulldozing = bulldozing_resistance_N(
            b, depth, soil.c_kPa, soil.phi_deg, wt.gamma_kN_per_m3, wt.bulldozing_cohesion_scale
        )
        bulldozing = np.broadcast_to(bulldozing, normal.shape)
    else:
        bulldozing = np.zeros_like(normal)
    return WheelForces(
        sinkage_m=z,
        slip=i,
        normal_force_N=normal,
        thrust_N=thrust,
        compaction_resistance_N=compaction,
        bulldozing_resistance_N=bulldozing,
        drawbar_pull_N=thrust - compaction - bulldozing,
        resistive_torque_Nm=torque,
        theta1_rad=theta1,
        thetam_rad=thetam,
        theta2_rad=theta2,
    )
