"""Parameter sweeps of the calculator: wheel width x radius x rover mass, and force-slip curves
(thesis figs. 3.4 and 3.6-3.8), with CSV export."""

from __future__ import annotations

import csv
import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from os import PathLike
from pathlib import Path

import numpy as np

from alps_app.atomic import atomic_write
from rover_tools.errors import ParameterError
from rover_tools.terramechanics import (
    STATUS_OK,
    Terrain,
    Wheel,
    WheelForces,
    WheelState,
    solve_wheel,
)
from rover_tools.wheel_design.calculator import STANDARD_GRAVITY, mobility_efficiency

SWEEP_COLUMNS = (
    "snow",
    "bulldozing_model",
    "slip_sinkage",
    "slip",
    "n_wheels",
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
    "rover",
    "load_N",
    "bulldozing_model",
    "slip_sinkage",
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
    :class:`~rover_tools.wheel_design.calculator.DesignPoint` for units. Immobilized points
    (``status`` ``"immobilized"``) have NaN sinkage, forces and torque.
    """

    terrain_name: str
    bulldozing_model: str
    slip_sinkage: str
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
        """Write one row per grid point with the columns of :data:`SWEEP_COLUMNS` (the snow and
        model settings repeated on every row, so that rows of several files can be pooled;
        immobilized points have empty sinkage, force and torque cells)."""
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
                settings = [
                    self.terrain_name,
                    self.bulldozing_model,
                    self.slip_sinkage,
                    f"{self.slip:g}",
                    self.n_wheels,
                ]
                for index in np.ndindex(self.sinkage_m.shape):
                    row = [_cell(c[index]) for c in columns]
                    writer.writerow([*settings, *row, str(self.status[index])])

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
    state = _blank_immobilized(solve_wheel(Wheel(radius_grid, width_grid), terrain, loads, slip))
    return SweepResult(
        terrain_name=terrain.name,
        bulldozing_model=terrain.wheel_terrain.bulldozing_model,
        slip_sinkage=terrain.wheel_terrain.slip_sinkage,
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
        mobility_efficiency=np.asarray(
            mobility_efficiency(state.drawbar_pull_N, state.resistive_torque_Nm)
        ),
        status=np.asarray(state.status),
    )


@dataclass(frozen=True)
class SlipCurve:
    """Forces of one wheel under a fixed load over a range of slips (thesis fig. 3.4); NaN
    where the wheel is immobilized."""

    terrain_name: str
    load_N: float
    slip: np.ndarray
    sinkage_m: np.ndarray
    thrust_N: np.ndarray
    drawbar_pull_N: np.ndarray
    resistive_torque_Nm: np.ndarray
    status: np.ndarray
    bulldozing_model: str = ""
    slip_sinkage: str = ""
    rover: str = ""

    @property
    def immobilized(self) -> bool:
        """True when the wheel is immobilized at every slip of the curve."""
        return not np.any(self.status == STATUS_OK)


def slip_curve(
    wheel: Wheel,
    terrain: Terrain,
    load_N: float,
    slips: Sequence[float] | np.ndarray,
    rover: str = "",
) -> SlipCurve:
    """Thrust, drawbar pull, torque and sinkage of a wheel carrying ``load_N`` at each slip
    (``rover`` names the rover in the CSV)."""
    slip = _axis("slips", slips)
    state = _blank_immobilized(
        solve_wheel(wheel, terrain, np.full(slip.shape, float(load_N)), slip)
    )
    return SlipCurve(
        terrain_name=terrain.name,
        bulldozing_model=terrain.wheel_terrain.bulldozing_model,
        slip_sinkage=terrain.wheel_terrain.slip_sinkage,
        rover=rover,
        load_N=float(load_N),
        slip=slip,
        sinkage_m=state.sinkage_m,
        thrust_N=state.thrust_N,
        drawbar_pull_N=state.drawbar_pull_N,
        resistive_torque_Nm=state.resistive_torque_Nm,
        status=np.asarray(state.status),
    )


def slip_curves_to_csv(curves: Sequence[SlipCurve], path: str | PathLike[str]) -> Path:
    """Write the curves one row per slip, with the columns of :data:`SLIP_COLUMNS` (snow,
    rover, load and model settings on every row; empty forces where immobilized)."""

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
                    settings = [
                        curve.terrain_name,
                        curve.rover,
                        f"{curve.load_N:.6g}",
                        curve.bulldozing_model,
                        curve.slip_sinkage,
                    ]
                    row = [_cell(v) for v in values]
                    writer.writerow([*settings, *row, str(curve.status[n])])

    return atomic_write(path, write)


def _cell(value: float | np.ndarray) -> str:
    """A CSV cell: the number, or empty where there is none (an immobilized point)."""
    value = float(value)
    return f"{value:.6g}" if np.isfinite(value) else ""


def _blank_immobilized(state: WheelState) -> WheelState:
    """``state`` with NaN sinkage, angles, forces and torque where it is not :data:`STATUS_OK`:
    an immobilized wheel has no equilibrium, so its forces at the axle are not reported."""
    stuck = np.asarray(state.status) != STATUS_OK
    if not stuck.any():
        return state
    blank = {
        f.name: np.where(stuck, np.nan, getattr(state, f.name))
        for f in dataclasses.fields(WheelForces)
        if f.name != "slip"
    }
    return dataclasses.replace(state, **blank)
