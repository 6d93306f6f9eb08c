"""PNG of the main time series of a run (matplotlib, Agg backend, no display needed)."""

from __future__ import annotations

from os import PathLike
from pathlib import Path

import numpy as np

from alps_app.atomic import atomic_write
from rover_tools.logs import WHEELS
from rover_tools.simulation.result import SimulationResult

PANELS = (
    ("v_x", "v_x [m/s]", 1.0),
    ("wheel_speed", "wheel speed [rad/s]", 1.0),
    ("torque", "torque [Nm]", 1.0),
    ("slip", "slip [%]", 100.0),
    ("sinkage_m", "sinkage [m]", 1.0),
    ("normal_load_N", "normal load [N]", 1.0),
    ("k_kPa_per_m", "k [kPa/m]", 1.0),
    ("c_kPa", "c [kPa]", 1.0),
)
"""(attribute, axis label, scale) of each time-series panel."""


def plot_result(result: SimulationResult, path: str | PathLike[str], title: str = "") -> Path:
    """Save the time series of ``result`` (one panel per quantity, plus the x-y track) as PNG."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 14), constrained_layout=True)
    axes = fig.subplots(len(PANELS) + 1, 1)
    for ax, (attribute, label, scale) in zip(axes, PANELS):
        values = np.asarray(getattr(result, attribute)) * scale
        if values.ndim == 1:
            ax.plot(result.t, values, color="k")
        else:
            for j, wheel in enumerate(WHEELS):
                ax.plot(result.t, values[:, j], label=wheel)
        ax.set_ylabel(label)
        ax.set_xlabel("t [s]")
        if "detect_imm" in result.events:
            ax.axvline(result.t[result.events["detect_imm"]], color="r", ls="--", lw=0.8)
    axes[1].legend(loc="upper right", ncol=4, fontsize="small")
    axes[-1].plot(result.x, result.y, color="k")
    axes[-1].set_xlabel("x [m]")
    axes[-1].set_ylabel("y [m]")
    axes[-1].set_aspect("equal", adjustable="datalim")
    if title:
        fig.suptitle(title)
    FigureCanvasAgg(fig)
    return atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=80))
