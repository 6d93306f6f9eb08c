"""The wheel-terrain force model seen by the simulator, direct or tabulated.

The integrator needs two things per step for the four wheels: the forces at an imposed
sinkage, and the static sinkage at which the snow carries a load. Both are vectorised over the
wheels, with the terrain stiffness ``k`` (kPa/m) and cohesion ``c`` (kPa) under each wheel as
arguments (:class:`WheelTerrainModel`). :class:`GridWheelTerrain` evaluates them from a
:class:`~rover_tools.terramechanics.WheelForceTable` (the fast path); :class:`DirectWheelTerrain`
by the accurate solver of :mod:`rover_tools.terramechanics` (the reference path). Both add the
bulldozing resistance of thesis eq. 3.14 themselves (:class:`Bulldozing`), so that the options
on which the thesis' code departs from its text can be chosen.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from rover_tools.errors import ParameterError
from rover_tools.terramechanics.bulldozing import bulldozing_coefficients
from rover_tools.terramechanics.solver import solve_wheel
from rover_tools.terramechanics.tables import WheelForceTable, first_crossing_sinkage
from rover_tools.terramechanics.terrain import Terrain
from rover_tools.terramechanics.wheel import Wheel, contact_angles, wheel_forces

BULLDOZING_COHESION = ("wheel", "global")


class WheelTerrainModel(Protocol):
    """Forces and static sinkage of the wheels on terrain of varying ``k`` and ``c``."""

    def __call__(
        self, sinkage_m: np.ndarray, slip: np.ndarray, k: np.ndarray, c: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Normal force (N), drawbar pull (N) and resistive torque (Nm) at an imposed sinkage."""

    def equilibrium_sinkage(
        self, load_N: np.ndarray, slip: np.ndarray, k: np.ndarray, c: np.ndarray
    ) -> np.ndarray:
        """Static sinkage ``z0`` (m) at which the normal force equals ``load_N``."""


@dataclass(frozen=True)
class BulldozingOptions:
    """Which cohesion the bulldozing resistance of each wheel uses (thesis eq. 3.14).

    How eq. 3.14 is evaluated (thesis code, SI or none) is the terrain's
    ``wheel_terrain.bulldozing_model``, shared with the calculator; this is the one option of
    the simulator on top of it.

    Attributes
    ----------
    cohesion
        ``"wheel"``: each wheel's own cohesion (the text); ``"global"``: the nominal cohesion for
        every wheel, as the thesis' MATLAB truth model does.
    """

    cohesion: str = "wheel"

    def __post_init__(self) -> None:
        if self.cohesion not in BULLDOZING_COHESION:
            raise ParameterError(f"bulldozing cohesion must be one of {BULLDOZING_COHESION}")


class Bulldozing:
    """Eq. 3.14, ``R_b = b (0.667 z_t c K_c + 0.5 z_t^2 gamma K_gamma)``, with fixed coefficients.

    ``K_c`` and ``K_gamma`` come from
    :func:`~rover_tools.terramechanics.bulldozing_coefficients` at the terrain's friction angle
    once; the bulldozed depth ``z_t = r (cos theta_m - cos theta_1)`` is that of
    :func:`~rover_tools.terramechanics.wheel_forces`, and the terrain's ``bulldozing_model``
    scales the cohesion term (or switches bulldozing off).
    """

    def __init__(self, wheel: Wheel, terrain: Terrain, options: BulldozingOptions) -> None:
        self.wheel = wheel
        self.terrain = terrain
        self.options = options
        k_c, k_gamma = bulldozing_coefficients(terrain.shear.phi_deg)
        width = wheel.width_m
        wt = terrain.wheel_terrain
        self._cohesion_factor = float(width * 0.667 * 1e3 * k_c * wt.bulldozing_cohesion_scale)
        weight = 1e3 * wt.gamma_kN_per_m3 if wt.bulldozing else 0.0
        self._weight_factor = float(width * 0.5 * weight * k_gamma)
        self._global_c = float(terrain.shear.c_kPa) if options.cohesion == "global" else None

    def depth_m(self, sinkage_m: np.ndarray, slip: np.ndarray) -> np.ndarray:
        """Bulldozed depth ``z_t``, m."""
        theta1, thetam, _ = contact_angles(self.wheel.radius_m, self.terrain, sinkage_m, slip)
        return self.wheel.radius_m * (np.cos(thetam) - np.cos(theta1))

    def resistance_N(self, depth_m: np.ndarray, c_kPa: np.ndarray) -> np.ndarray:
        """Bulldozing resistance, N, at bulldozed depth ``depth_m`` under cohesion ``c_kPa``."""
        c = c_kPa if self._global_c is None else self._global_c
        z = np.maximum(depth_m, 0.0)
        return z * (self._cohesion_factor * c + self._weight_factor * z)


class DirectWheelTerrain:
    """:class:`WheelTerrainModel` evaluated by the direct terramechanics solver (slow, exact).

    Parameters
    ----------
    wheel
        The wheel.
    terrain
        The nominal terrain; ``k`` and ``c`` are replaced by the per-wheel values at each call.
        The simulator applies its slip-sinkage dynamically and its bulldozing (the terrain's
        ``bulldozing_model``) through :class:`Bulldozing`, so both are switched off in the
        solver's terrain.
    bulldozing
        Bulldozing options.
    """

    def __init__(self, wheel: Wheel, terrain: Terrain, bulldozing: BulldozingOptions) -> None:
        self.wheel = wheel
        self.terrain = terrain.with_values(slip_sinkage="none", bulldozing_model="none")
        self.bulldozing = Bulldozing(wheel, terrain, bulldozing)

    def _terrain(self, k: np.ndarray | float, c: np.ndarray | float) -> Terrain:
        return self.terrain.with_values(k_kPa_per_m=float(k), c_kPa=float(c))

    def __call__(
        self, sinkage_m: np.ndarray, slip: np.ndarray, k: np.ndarray, c: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        z, i, k, c = np.broadcast_arrays(np.clip(sinkage_m, 0.0, self.wheel.radius_m), slip, k, c)
        out = np.zeros((3, *z.shape))
        for n in np.ndindex(z.shape):
            f = wheel_forces(self.wheel, self._terrain(k[n], c[n]), z[n], i[n])
            out[(slice(None), *n)] = f.normal_force_N, f.drawbar_pull_N, f.resistive_torque_Nm
        pull = out[1] - self.bulldozing.resistance_N(self.bulldozing.depth_m(z, i), c)
        return out[0], pull, out[2]

    def equilibrium_sinkage(
        self, load_N: np.ndarray, slip: np.ndarray, k: np.ndarray, c: np.ndarray
    ) -> np.ndarray:
        """Static sinkage (m) of :func:`~rover_tools.terramechanics.solve_wheel`; 0 unloaded."""
        load, i, k, c = np.broadcast_arrays(np.maximum(load_N, 0.0), slip, k, c)
        out = np.zeros(load.shape)
        for n in np.ndindex(load.shape):
            if load[n] > 0:
                state = solve_wheel(self.wheel, self._terrain(k[n], c[n]), load[n], i[n])
                out[n] = state.static_sinkage_m
        return out


class GridWheelTerrain:
    """:class:`WheelTerrainModel` from a :class:`WheelForceTable`, fast for a few points.

    The table (built without bulldozing, with exactly two points on its ``k`` and ``c`` axes)
    is sampled once at its nodes. The wheel forces are affine in ``k`` and in ``c`` (normal
    stresses scale with ``k``, the shear strength is affine in ``c``), so they are stored as
    four coefficient grids over sinkage and slip and evaluated exactly in ``k`` and ``c``, even
    outside the tabulated range; sinkage and slip are interpolated linearly and clipped to the
    grid as by the table. The bulldozed depth is tabulated on the same grid.

    Parameters
    ----------
    table
        Wheel-force table without bulldozing; uniform slip axis, two ``k`` and two ``c`` values.
    wheel, terrain
        The wheel and nominal terrain of the table (for the bulldozing term).
    bulldozing
        Bulldozing options.
    """

    def __init__(
        self, table: WheelForceTable, wheel: Wheel, terrain: Terrain, bulldozing: BulldozingOptions
    ) -> None:
        z, i, k, c = (np.asarray(a, dtype=float) for a in table.axes)
        if k.size != 2 or c.size != 2:
            raise ParameterError("GridWheelTerrain needs a table with two k and two c values")
        if not np.allclose(np.diff(i), i[1] - i[0]):
            raise ParameterError("GridWheelTerrain needs a uniform slip axis")
        self.z, self.i = z, i
        self._k0, self._dk = k[0], k[1] - k[0]
        self._c0, self._dc = c[0], c[1] - c[0]
        values = np.stack(table(*np.meshgrid(z, i, k, c, indexing="ij")), axis=0)
        f00, f10 = values[..., 0, 0], values[..., 1, 0]
        f01, f11 = values[..., 0, 1], values[..., 1, 1]
        self._coef = np.stack([f00, f10 - f00, f01 - f00, f11 - f10 - f01 + f00], axis=1)
        self.bulldozing = Bulldozing(wheel, terrain, bulldozing)
        zz, ii = np.meshgrid(z, i, indexing="ij")
        self._depth = self.bulldozing.depth_m(zz, ii)
        self._i0, self._di = i[0], i[1] - i[0]

    def _basis(self, k: np.ndarray, c: np.ndarray) -> np.ndarray:
        kw = (np.asarray(k, dtype=float) - self._k0) / self._dk
        cw = (np.asarray(c, dtype=float) - self._c0) / self._dc
        return np.stack([np.ones_like(kw), kw, cw, kw * cw])

    def _slip_index(self, slip: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        x = (np.minimum(np.maximum(slip, self.i[0]), self.i[-1]) - self._i0) / self._di
        lo = np.minimum(x.astype(int), self.i.size - 2)
        return lo, x - lo

    def __call__(
        self, sinkage_m: np.ndarray, slip: np.ndarray, k: np.ndarray, c: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        z = np.minimum(np.maximum(np.asarray(sinkage_m, dtype=float), self.z[0]), self.z[-1])
        za = np.minimum(np.searchsorted(self.z, z, side="right") - 1, self.z.size - 2)
        zw = (z - self.z[za]) / (self.z[za + 1] - self.z[za])
        ia, iw = self._slip_index(np.asarray(slip, dtype=float))
        w00, w10, w01, w11 = (1 - zw) * (1 - iw), zw * (1 - iw), (1 - zw) * iw, zw * iw
        g = self._coef
        grid = g[:, :, za, ia] * w00 + g[:, :, za + 1, ia] * w10
        grid = grid + g[:, :, za, ia + 1] * w01 + g[:, :, za + 1, ia + 1] * w11
        normal, pull, torque = np.sum(grid * self._basis(k, c), axis=1)
        d = self._depth
        depth = (
            d[za, ia] * w00 + d[za + 1, ia] * w10 + d[za, ia + 1] * w01 + d[za + 1, ia + 1] * w11
        )
        return normal, pull - self.bulldozing.resistance_N(depth, c), torque

    def equilibrium_sinkage(
        self, load_N: np.ndarray, slip: np.ndarray, k: np.ndarray, c: np.ndarray
    ) -> np.ndarray:
        """First crossing of the load along the sinkage axis (the deepest sinkage if none)."""
        ia, iw = self._slip_index(np.asarray(slip, dtype=float))
        g = self._coef[0]
        column = g[:, :, ia] * (1 - iw) + g[:, :, ia + 1] * iw
        column = np.sum(column * self._basis(k, c)[:, None, :], axis=0)
        return first_crossing_sinkage(self.z, column.T, np.asarray(load_N, dtype=float))
