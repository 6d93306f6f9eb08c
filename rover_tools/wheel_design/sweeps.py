"""Parameter sweeps of the calculator: wheel width x radius x rover mass, and force-slip curves
(thesis figs. 3.4 and 3.6-3.8), with CSV export."""

from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import dataclass
from os import PathLike
from pathlib import Path

import numpy as np

from alps_app.atomic import atomic_write
from rover_tools.errors import ParameterError
from rover_tools.terramechanics import Terrain, Wheel, solve_wheel
from rover_tools.wheel_design.calculator import STANDARD_GRAVITY, mobility_efficiency

SWEEP_COLUMNS = (
    "mass_kg",
    "width_m",
    "radius_m",
    "sinkage_m",
    "compaction_resistance_N",
    "bulldozing_resistance_N",
    "drawbar_pull_N",
    "resistive_torque_Nm",
    "mobility_efficiency",
    "status",
)
SLIP_COLUMNS = (
    "snow",
    "slip",
    "sinkage_m",
    "thrust_N",
    "drawbar_pull_N",
    "resistive_torque_Nm",
    "status",
)


def _axis(name: str, values: Sequence[float] | np.ndarray) -> np.ndarray:
    axis = np.atleast_1d(np.asarray(values, dtype=float))
    if axis.ndim != 1 or axis.size == 0 or not np.all(np.isfinite(axis)):
        raise ParameterError(f"{name} must be a non-empty list of numbers")
    return axis


@dataclass(frozen=True)
class SweepResult:
    """Per-wheel results on a ``(mass, width, radius)`` grid at one slip.

    Every array has shape ``(len(masses_kg), len(widths_m), len(radii_m))``; see
    :class:`~rover_tools.wheel_design.calculator.DesignPoint` for units.
    """

    terrain_name: str
    slip: float
    n_wheels: int
    masses_kg: np.ndarray
    widths_m: np.ndarray
    radii_m: np.ndarray
    sinkage_m: np.ndarray
    compaction_resistance_N: np.ndarray
    bulldozing_resistance_N: np.ndarray
    drawbar_pull_N: np.ndarray
    resistive_torque_Nm: np.ndarray
    mobility_efficiency: np.ndarray
    status: np.ndarray

    def to_csv(self, path: str | PathLike[str]) -> Path:
        """Write one row per grid point with the columns of :data:`SWEEP_COLUMNS`."""
        grids = np.meshgrid(self.masses_kg, self.widths_m, self.radii_m, indexing="ij")
        columns = [
            *grids,
            self.sinkage_m,
            self.compaction_resistance_N,
            self.bulldozing_resistance_N,
            self.drawbar_pull_N,
            self.resistive_torque_Nm,
            self.mobility_efficiency,
        ]

        def write(tmp: Path) -> None:
            with tmp.open("w", newline="", encoding="utf-8") as handle:
                writer = csv.writer(handle)
                writer.writerow(SWEEP_COLUMNS)
                for index in np.ndindex(self.sinkage_m.shape):
                    row = [f"{float(c[index]):.6g}" for c in columns]
                    writer.writerow([*row, str(self.status[index])])

        return atomic_write(path, write)


def sweep(
    terrain: Terrain,
    widths_m: Sequence[float] | np.ndarray,
    radii_m: Sequence[float] | np.ndarray,
    masses_kg: Sequence[float] | np.ndarray,
    slip: float,
    n_wheels: int = 4,
) -> SweepResult:
    """Solve a wheel for every width, radius and rover mass (weight shared by ``n_wheels``).

    Parameters
    ----------
    terrain
        Snow.
    widths_m, radii_m
        Wheel widths and radii, m.
    masses_kg
        Rover masses, kg.
    slip
        Slip ratio, in [-1, 1].
    n_wheels
        Number of wheels sharing the weight.
    """
    masses = _axis("masses", masses_kg)
    widths = _axis("widths", widths_m)
    radii = _axis("radii", radii_m)
    if np.any(masses <= 0):
        raise ParameterError(f"rover masses must be > 0 kg, got {masses}")
    width_grid, radius_grid = np.meshgrid(widths, radii, indexing="ij")
    loads = (masses * STANDARD_GRAVITY / n_wheels)[:, None, None]
    state = solve_wheel(Wheel(radius_grid, width_grid), terrain, loads, slip)
    return SweepResult(
        terrain_name=terrain.name,
        slip=float(slip),
        n_wheels=n_wheels,
        masses_kg=masses,
        widths_m=widths,
        radii_m=radii,
        sinkage_m=state.sinkage_m,
        compaction_resistance_N=state.compaction_resistance_N,
        bulldozing_resistance_N=state.bulldozing_resistance_N,
        drawbar_pull_N=state.drawbar_pull_N,
        resistive_torque_Nm=state.resistive_torque_Nm,
        mobility_efficiency=mobility_efficiency(state.drawbar_pull_N, state.resistive_torque_Nm),
        status=np.asarray(state.status),
    )


@dataclass(frozen=True)
class SlipCurve:
    """Forces of one wheel under a fixed load over a range of slips (thesis fig. 3.4)."""

    terrain_name: str
    load_N: float
    slip: np.ndarray
    sinkage_m: np.ndarray
    thrust_N: np.ndarray
    drawbar_pull_N: np.ndarray
    resistive_torque_Nm: np.ndarray
    status: np.ndarray


def slip_curve(
    wheel: Wheel, terrain: Terrain, load_N: float, slips: Sequence[float] | np.ndarray
) -> SlipCurve:
    """Thrust, drawbar pull, torque and sinkage of a wheel carrying ``load_N`` at each slip."""
    slip = _axis("slips", slips)
    state = solve_wheel(wheel, terrain, np.full(slip.shape, float(load_N)), slip)
    return SlipCurve(
        terrain_name=terrain.name,
        load_N=float(load_N),
        slip=slip,
        sinkage_m=state.sinkage_m,
        thrust_N=state.thrust_N,
        drawbar_pull_N=state.drawbar_pull_N,
        resistive_torque_Nm=state.resistive_torque_Nm,
        status=np.asarray(state.status),
    )


def slip_curves_to_csv(curves: Sequence[SlipCurve], path: str | PathLike[str]) -> Path:
    """Write the curves one row per slip, with the columns of :data:`SLIP_COLUMNS`."""

    def write(tmp: Path) -> None:
        with tmp.open("w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            writer.writerow(SLIP_COLUMNS)
            for curve in curves:
                for n in range(curve.slip.size):
                    values = (
                        curve.slip[n],
                        curve.sinkage_m[n],
                        curve.thrust_N[n],
                        curve.drawbar_pull_N[n],
                        curve.resistive_torque_Nm[n],
                    )
                    row = [f"{float(v):.6g}" for v in values]
                    writer.writerow([curve.terrain_name, *row, str(curve.status[n])])

    return atomic_write(path, write)
