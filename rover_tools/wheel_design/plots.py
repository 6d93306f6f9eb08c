"""PNG plots of sweeps and force-slip curves (matplotlib, Agg canvas; no GUI toolkit)."""

from __future__ import annotations

from collections.abc import Sequence
from os import PathLike
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from alps_app.atomic import atomic_write
from rover_tools.wheel_design.sweeps import SlipCurve, SweepResult


def _save(figure: Figure, path: str | PathLike[str]) -> Path:
    FigureCanvasAgg(figure)
    figure.tight_layout()
    return atomic_write(path, lambda tmp: figure.savefig(tmp, dpi=120))


def design_lines(result: SweepResult) -> dict[str, tuple[int | slice, int | slice]]:
    """The two design paths of thesis figs. 3.6-3.8 as ``(width index, radius index)``.

    ``"width"`` widens the wheel at the smallest radius of the sweep; ``"radius"`` grows the
    radius at the smallest width (the starting wheel is the smallest of both).
    """
    return {"width": (slice(None), 0), "radius": (0, slice(None))}


def plot_sweep(result: SweepResult, path: str | PathLike[str]) -> Path:
    """Save the three views of a sweep as a PNG.

    Left: relative decrease of compaction resistance along each design path from its first
    mobile wheel (thesis fig. 3.6, first mass). Middle: resistive torque against sinkage
    (fig. 3.7). Right: mobility efficiency against sinkage (fig. 3.8). Sinkage axes are
    reversed as in the thesis; points where the rover is immobilized are left out.
    """
    figure = Figure(figsize=(15, 4.5))
    resistance, torque, efficiency = figure.subplots(1, 3)
    lines = design_lines(result)
    for label, (w, r) in lines.items():
        sizes = result.widths_m if label == "width" else result.radii_m
        ok = result.status[0][w, r] == "ok"
        if ok.any():
            compaction = result.compaction_resistance_N[0][w, r][ok]
            decrease = 100.0 * (1.0 - compaction / compaction[0])
            resistance.plot(sizes[ok] - sizes[ok][0], decrease, label=f"increase {label}")
        for m, mass in enumerate(result.masses_kg):
            ok = result.status[m][w, r] == "ok"
            sinkage = result.sinkage_m[m][w, r][ok]
            style = "-" if label == "width" else "--"
            name = f"{label}, {mass:g} kg"
            torque.plot(sinkage, result.resistive_torque_Nm[m][w, r][ok], style, label=name)
            efficiency.plot(sinkage, result.mobility_efficiency[m][w, r][ok], style, label=name)
    resistance.set(
        xlabel="increase in dimension [m]",
        ylabel="decrease in compaction resistance [%]",
        title=f"{result.masses_kg[0]:g} kg rover",
    )
    torque.set(xlabel="sinkage [m]", ylabel="resistive torque [Nm]")
    efficiency.set(xlabel="sinkage [m]", ylabel="mobility efficiency [N/Nm]")
    for axes in (torque, efficiency):
        axes.invert_xaxis()
    for axes in (resistance, torque, efficiency):
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=7)
    figure.suptitle(f"{result.terrain_name or 'custom snow'}, slip {result.slip:g}")
    return _save(figure, path)


def plot_slip_curves(curves: Sequence[SlipCurve], path: str | PathLike[str]) -> Path:
    """Save drawbar pull, thrust and resistive torque against slip (thesis fig. 3.4) as a PNG."""
    figure = Figure(figsize=(11, 4.5))
    forces, torques = figure.subplots(1, 2)
    for curve in curves:
        ok = np.asarray(curve.status) == "ok"
        name = curve.terrain_name or "custom snow"
        forces.plot(curve.slip[ok], curve.drawbar_pull_N[ok], label=f"{name}: drawbar pull")
        forces.plot(curve.slip[ok], curve.thrust_N[ok], "--", label=f"{name}: thrust")
        torques.plot(curve.slip[ok], curve.resistive_torque_Nm[ok], label=name)
    forces.set(xlabel="slip", ylabel="force [N]")
    torques.set(xlabel="slip", ylabel="resistive torque [Nm]")
    for axes in (forces, torques):
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=7)
    return _save(figure, path)
