"""Pre-computed wheel-force tables for fast simulation (interpolated direct solutions)."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from rover_tools.errors import ParameterError
from rover_tools.terramechanics.terrain import Terrain
from rover_tools.terramechanics.wheel import Wheel, check_slip, wheel_forces

_QUANTITIES = ("normal_force_N", "drawbar_pull_N", "resistive_torque_Nm")


def _axis(name: str, values: np.ndarray, lowest: float | None = None) -> np.ndarray:
    axis = np.asarray(values, dtype=float)
    if axis.ndim != 1 or axis.size < 2 or np.any(np.diff(axis) <= 0):
        raise ParameterError(f"table axis {name} must be a strictly increasing 1-D array")
    if lowest is not None and axis[0] < lowest:
        raise ParameterError(f"table axis {name} must be >= {lowest}, got {axis[0]}")
    return axis


class WheelForceTable:
    """Wheel forces tabulated on a grid of sinkage, slip, stiffness ``k`` and cohesion ``c``.

    Built from :func:`~rover_tools.terramechanics.wheel.wheel_forces` on the grid and
    interpolated linearly. The forces are exactly affine in ``k`` and ``c`` (normal stresses
    scale with ``k`` and shear strength is affine in ``c``), so the interpolation error comes only
    from the sinkage and slip axes. For FrostyBoy's wheel, a geometric sinkage axis of 60 points
    and a slip step of 0.025 keep the error of the normal force and of the driving torque below
    1 %, and that of the drawbar pull and braking torque below 1 % of the load (and of its moment
    ``r W``), as measured in the tests. Queries outside the grid are clipped to it.

    Use :meth:`build`; the terrain must use the Preston-Thomas law (it owns ``k_kPa_per_m``).
    """

    def __init__(self, axes: tuple[np.ndarray, ...], values: dict[str, np.ndarray]) -> None:
        self.axes = axes
        self._interpolators = {
            name: RegularGridInterpolator(axes, values[name], bounds_error=False, fill_value=None)
            for name in _QUANTITIES
        }

    @property
    def sinkage_m(self) -> np.ndarray:
        """Sinkage axis, m."""
        return self.axes[0]

    @classmethod
    def build(
        cls,
        wheel: Wheel,
        terrain: Terrain,
        sinkage_m: np.ndarray,
        slip: np.ndarray,
        k_kPa_per_m: np.ndarray,
        c_kPa: np.ndarray,
    ) -> WheelForceTable:
        """Tabulate a wheel on a terrain whose ``k`` and ``c`` vary over the given axes.

        Parameters
        ----------
        wheel
            The wheel (scalar size).
        terrain
            The terrain; its ``k_kPa_per_m`` and ``c_kPa`` are replaced by the axis values.
        sinkage_m
            Increasing sinkages, m, in [0, radius].
        slip
            Increasing slips, in [-1, 1].
        k_kPa_per_m
            Increasing Preston-Thomas stiffnesses, kPa/m (> 0).
        c_kPa
            Increasing cohesions, kPa (>= 0).
        """
        z = _axis("sinkage_m", sinkage_m, 0.0)
        if z[-1] > wheel.radius_m:
            raise ParameterError("table sinkages must not exceed the wheel radius")
        i = _axis("slip", check_slip(slip))
        k = _axis("k_kPa_per_m", k_kPa_per_m)
        c = _axis("c_kPa", c_kPa, 0.0)
        zz, ii = np.meshgrid(z, i, indexing="ij")
        values = {name: np.empty((z.size, i.size, k.size, c.size)) for name in _QUANTITIES}
        for a, k_value in enumerate(k):
            for d, c_value in enumerate(c):
                local = terrain.with_values(k_kPa_per_m=float(k_value), c_kPa=float(c_value))
                forces = wheel_forces(wheel, local, zz, ii)
                for name in _QUANTITIES:
                    values[name][:, :, a, d] = getattr(forces, name)
        return cls((z, i, k, c), values)

    def _points(self, *coordinates: np.ndarray | float) -> np.ndarray:
        arrays = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in coordinates))
        lows = [axis[0] for axis in self.axes]
        highs = [axis[-1] for axis in self.axes]
        return np.clip(np.stack(arrays, axis=-1), lows, highs)

    def __call__(
        self,
        sinkage_m: np.ndarray | float,
        slip: np.ndarray | float,
        k_kPa_per_m: np.ndarray | float,
        c_kPa: np.ndarray | float,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Interpolated ``(normal_force_N, drawbar_pull_N, resistive_torque_Nm)`` arrays."""
        points = self._points(sinkage_m, slip, k_kPa_per_m, c_kPa)
        normal, pull, torque = (self._interpolators[name](points) for name in _QUANTITIES)
        return normal, pull, torque

    def _normal_along_sinkage(
        self, slip: np.ndarray | float, k: np.ndarray | float, c: np.ndarray | float
    ) -> tuple[np.ndarray, tuple[int, ...]]:
        """Normal force (N) along the sinkage axis, on a new last axis, and the broadcast shape
        of ``slip``, ``k`` and ``c``."""
        base = self._points(self.sinkage_m[0], slip, k, c)
        points = np.repeat(base[..., None, :], self.sinkage_m.size, axis=-2)
        points[..., 0] = self.sinkage_m
        return self._interpolators["normal_force_N"](points), base.shape[:-1]

    def supports(
        self,
        load_N: np.ndarray | float,
        slip: np.ndarray | float,
        k_kPa_per_m: np.ndarray | float,
        c_kPa: np.ndarray | float,
    ) -> np.ndarray:
        """Whether the load (N) is carried within the tabulated sinkages."""
        normal, shape = self._normal_along_sinkage(slip, k_kPa_per_m, c_kPa)
        return np.broadcast_to(normal.max(axis=-1), shape) >= np.asarray(load_N)

    def equilibrium_sinkage(
        self,
        load_N: np.ndarray | float,
        slip: np.ndarray | float,
        k_kPa_per_m: np.ndarray | float,
        c_kPa: np.ndarray | float,
    ) -> np.ndarray:
        """Static sinkage, m, at which the tabulated normal force equals the load (eq. 3.11).

        The first crossing along the sinkage axis, inverted exactly on the piecewise-linear
        table. A load larger than the table carries (see :meth:`supports`) returns the deepest
        tabulated sinkage. No slip-sinkage is added
        (see :func:`~rover_tools.terramechanics.slip_sinkage.slip_sinkage`).
        """
        normal, shape = self._normal_along_sinkage(slip, k_kPa_per_m, c_kPa)
        load = np.asarray(load_N, dtype=float)
        load = np.broadcast_to(load, np.broadcast_shapes(shape, load.shape))
        normal = np.broadcast_to(normal, (*load.shape, self.sinkage_m.size))
        return first_crossing_sinkage(self.sinkage_m, normal, load)


def first_crossing_sinkage(
    sinkage_m: np.ndarray, normal_N: np.ndarray, load_N: np.ndarray
) -> np.ndarray:
    """Sinkage, m, where a tabulated normal force first reaches the load (eq. 3.11 inverted).

    Parameters
    ----------
    sinkage_m
        Increasing sinkage axis, m, shape ``(nz,)``.
    normal_N
        Normal force along that axis, N, shape ``(..., nz)``.
    load_N
        Loads, N, shape ``(...)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(...)``: the exact inverse of the piecewise-linear force between the two axis
        points around the first crossing; the deepest sinkage where the load is never reached.
    """
    above = normal_N >= load_N[..., None]
    upper = np.where(above.any(axis=-1), np.argmax(above, axis=-1), sinkage_m.size - 1)
    upper = np.maximum(upper, 1)
    n_hi = np.take_along_axis(normal_N, upper[..., None], axis=-1)[..., 0]
    n_lo = np.take_along_axis(normal_N, (upper - 1)[..., None], axis=-1)[..., 0]
    z_hi, z_lo = sinkage_m[upper], sinkage_m[upper - 1]
    step = np.where(n_hi > n_lo, n_hi - n_lo, 1.0)
    fraction = np.clip((load_N - n_lo) / step, 0.0, 1.0)
    return z_lo + fraction * (z_hi - z_lo)
