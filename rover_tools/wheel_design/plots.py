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


def save_figure(figure: Figure, path: str | PathLike[str], bottom: float = 0.0) -> Path:
    """Lay out and write a figure as a PNG (atomically), keeping ``bottom`` free for notes."""
    FigureCanvasAgg(figure)
    figure.tight_layout(rect=(0.0, bottom, 1.0, 1.0))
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
    reversed as in the thesis. Immobilized points have no sinkage or forces: they are not drawn,
    a path with no mobile point has no line and no legend entry, and the figure lists them.
    """
    figure = Figure(figsize=(15, 4.8))
    resistance, torque, efficiency = figure.subplots(1, 3)
    lines = design_lines(result)
    dropped = []
    for label, (w, r) in lines.items():
        sizes = result.widths_m if label == "width" else result.radii_m
        ok = result.status[0][w, r] == "ok"
        if ok.any():
            compaction = result.compaction_resistance_N[0][w, r][ok]
            decrease = 100.0 * (1.0 - compaction / compaction[0])
            resistance.plot(sizes[ok] - sizes[ok][0], decrease, label=f"increase {label}")
        for m, mass in enumerate(result.masses_kg):
            ok = result.status[m][w, r] == "ok"
            name = f"{label}, {mass:g} kg"
            if not ok.all():
                dropped.append(f"{name}: {np.count_nonzero(~ok)} of {ok.size}")
            if not ok.any():
                continue
            sinkage = result.sinkage_m[m][w, r][ok]
            style = "-" if label == "width" else "--"
            torque.plot(sinkage, result.resistive_torque_Nm[m][w, r][ok], style, label=name)
            efficiency.plot(sinkage, result.mobility_efficiency[m][w, r][ok], style, label=name)
    resistance.set(
        xlabel="increase in dimension [m]",
        ylabel="decrease in compaction resistance [%]",
        title=f"{result.masses_kg[0]:g} kg rover",
    )
    torque.set(xlabel="sinkage [m]", ylabel="resistive torque [Nm]")
    efficiency.set(xlabel="sinkage [m]", ylabel="mobility efficiency [N/Nm]")
    efficiency.axhline(0.0, color="k", lw=0.8)
    for axes in (torque, efficiency):
        axes.invert_xaxis()
    for axes in (resistance, torque, efficiency):
        axes.grid(True, alpha=0.3)
        if axes.get_legend_handles_labels()[0]:
            axes.legend(fontsize=7)
    figure.suptitle(
        f"{result.terrain_name or 'custom snow'}, slip {result.slip:g}, "
        f"bulldozing {result.bulldozing_model}"
    )
    if dropped:
        figure.text(
            0.01, 0.01, "immobilized, not drawn: " + "; ".join(dropped), fontsize=8, color="darkred"
        )
    return save_figure(figure, path, bottom=0.06 if dropped else 0.0)


def plot_slip_curves(curves: Sequence[SlipCurve], path: str | PathLike[str]) -> Path:
    """Save :func:`slip_curves_figure` as a PNG."""
    return save_figure(slip_curves_figure(curves), path)


def slip_curves_figure(curves: Sequence[SlipCurve]) -> Figure:
    """Drawbar pull, thrust and resistive torque against slip (thesis fig. 3.4).

    Slips where the wheel is immobilized are marked by crosses on the slip axis (labelled
    "immobilized"); a curve immobilized at every slip has only those crosses in the legend.
    """
    figure = Figure(figsize=(11, 4.8))
    forces, torques = figure.subplots(1, 2)
    for curve in curves:
        ok = np.asarray(curve.status) == "ok"
        name = curve.terrain_name or "custom snow"
        if ok.any():
            pull = forces.plot(curve.slip, curve.drawbar_pull_N, label=f"{name}: drawbar pull")[0]
            colour = pull.get_color()
            forces.plot(curve.slip, curve.thrust_N, "--", color=colour, label=f"{name}: thrust")
            torques.plot(curve.slip, curve.resistive_torque_Nm, color=colour, label=name)
        else:
            colour = None
        if not ok.all():
            stuck = curve.slip[~ok]
            for axes in (forces, torques):
                axes.plot(
                    stuck,
                    np.zeros(stuck.size),
                    "x",
                    color=colour or "darkred",
                    ms=7,
                    label=f"{name}: immobilized",
                )
    forces.axhline(0.0, color="k", lw=0.8)
    forces.set(xlabel="slip", ylabel="force [N]")
    torques.set(xlabel="slip", ylabel="resistive torque [Nm]")
    for axes in (forces, torques):
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=7)
    models = sorted({c.bulldozing_model for c in curves if c.bulldozing_model})
    rover = next((c.rover for c in curves if c.rover), "")
    figure.suptitle(
        f"{rover + ', ' if rover else ''}{curves[0].load_N:.0f} N per wheel, "
        f"bulldozing {', '.join(models) or '-'}"
    )
    return figure
