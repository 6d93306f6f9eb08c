"""Equilibrium sinkage of a wheel under a vertical load (thesis eq. 3.11 solved for theta_1)."""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np
from scipy.optimize import brentq, elementwise

from rover_tools.errors import ParameterError
from rover_tools.terramechanics.slip_sinkage import slip_sinkage
from rover_tools.terramechanics.terrain import Terrain
from rover_tools.terramechanics.wheel import Wheel, WheelForces, check_slip, forces_at

STATUS_OK = "ok"
"""The terrain carries the load at a sinkage shallower than the wheel radius."""
STATUS_IMMOBILIZED = "immobilized"
"""No equilibrium above the axle: the wheel would sink deeper than its radius. The forces are
then those of a wheel sunk to its axle (sinkage = radius)."""

BRACKET_POINTS = 8
"""Sinkages (geometric from 1e-4 r to r) scanned for the first sign change of the balance."""

SINKAGE_TOLERANCE = 1e-4
"""Relative tolerance on the sinkage, ``|dz| <= 1e-4 z``: the vertical balance holds far inside
0.1 % of the load."""


@dataclass(frozen=True)
class WheelState(WheelForces):
    """A wheel in equilibrium under its load: :class:`WheelForces` plus the solution status.

    Attributes
    ----------
    load_N
        Vertical load on the wheel, N.
    static_sinkage_m
        Sinkage ``z0`` at which the snow carries the load (eq. 3.11); ``sinkage_m`` adds the
        slip-sinkage of the terrain's model to it, and the forces are those at ``sinkage_m``
        (so ``normal_force_N`` exceeds ``load_N`` when slip-sinkage is on).
    status
        :data:`STATUS_OK` or :data:`STATUS_IMMOBILIZED` (array of str for array inputs).
    """

    load_N: np.ndarray | float
    static_sinkage_m: np.ndarray | float
    status: np.ndarray | str

    @property
    def ok(self) -> bool:
        """True when every point reached an equilibrium above the axle."""
        return bool(np.all(np.asarray(self.status) == STATUS_OK))


def solve_wheel(
    wheel: Wheel, terrain: Terrain, load_N: np.ndarray | float, slip: np.ndarray | float
) -> WheelState:
    """Sinkage and forces of a wheel carrying ``load_N`` at slip ``slip``.

    The static sinkage ``z0`` solves ``normal_force(z0) = load`` (thesis eq. 3.11) between the
    first pair of scanned sinkages that brackets the load, with Brent's method for a single point
    and the elementwise bracketed solver of SciPy for arrays. The slip-sinkage of the terrain
    (eq. 3.15 or 6.13) is then added.

    Parameters
    ----------
    wheel
        The wheel; its radius and width may be arrays (sweeps).
    terrain
        The terrain (scalar parameters).
    load_N
        Vertical load per wheel, N (> 0).
    slip
        Slip ratio, in [-1, 1] (thesis eq. 5.3).

    Returns
    -------
    WheelState
        Arrays of the broadcast shape of ``load_N``, ``slip`` and the wheel's size (floats and a
        str status for scalar inputs). A load the snow cannot carry gives
        :data:`STATUS_IMMOBILIZED`, never NaN.
    """
    i = check_slip(slip)
    load = np.asarray(load_N, dtype=float)
    if not np.all(np.isfinite(load)) or np.any(load <= 0):
        raise ParameterError(f"wheel load must be > 0 N, got {load_N}")
    r = np.asarray(wheel.radius_m, dtype=float)
    b = np.asarray(wheel.width_m, dtype=float)
    load, i, r, b = np.broadcast_arrays(load, i, r, b)
    z0, carried = _static_sinkage(terrain, load, i, r, b)
    wt = terrain.wheel_terrain
    z = z0 + slip_sinkage(z0, i, wt.S, wt.slip_sinkage)
    status = np.where(carried & (z <= r), STATUS_OK, STATUS_IMMOBILIZED)
    z = np.minimum(z, r)
    forces = forces_at(terrain, z, i, r, b)
    values = {f.name: getattr(forces, f.name) for f in fields(WheelForces)}
    if load.ndim == 0:
        values = {k: float(v) for k, v in values.items()}
        return WheelState(
            **values, load_N=float(load), static_sinkage_m=float(z0), status=str(status)
        )
    return WheelState(**values, load_N=load, static_sinkage_m=z0, status=status)


def _static_sinkage(
    terrain: Terrain, load: np.ndarray, i: np.ndarray, r: np.ndarray, b: np.ndarray
) -> tuple[np.ndarray, np.ndarray | np.bool_]:
    """Static sinkage (m, the radius where not carried) and whether the load is carried."""
    scan = r[..., None] * np.geomspace(1e-4, 1.0, BRACKET_POINTS)
    grid = [np.broadcast_to(a[..., None], scan.shape) for a in (i, r, b)]
    above = forces_at(terrain, scan, *grid).normal_force_N >= load[..., None]
    carried = above.any(axis=-1)
    first = np.argmax(above, axis=-1)[..., None]
    upper = np.take_along_axis(scan, first, axis=-1)[..., 0]
    lower = np.where(first[..., 0] > 0, np.take_along_axis(scan, first - 1, axis=-1)[..., 0], 0.0)
    z0 = r.copy()
    if load.ndim == 0:
        if carried:
            z0 = np.asarray(
                brentq(
                    lambda z: float(forces_at(terrain, z, i, r, b).normal_force_N - load),
                    float(lower),
                    float(upper),
                    rtol=SINKAGE_TOLERANCE,
                )
            )
        return z0, carried

    def balance(
        z: np.ndarray, load_: np.ndarray, i_: np.ndarray, r_: np.ndarray, b_: np.ndarray
    ) -> np.ndarray:
        return forces_at(terrain, z, i_, r_, b_).normal_force_N - load_

    if carried.any():
        solution = elementwise.find_root(
            balance,
            (lower[carried], upper[carried]),
            args=(load[carried], i[carried], r[carried], b[carried]),
            tolerances={"xrtol": SINKAGE_TOLERANCE, "xatol": 1e-9},
        )
        z0[carried] = solution.x
    return z0, carried
