"""Figures of IDeA as PNG files, drawn with matplotlib's Agg canvas (no GUI toolkit).

- :func:`bank_figure`: Phi against each Gamma coefficient, nominal and immobilization
  hypotheses apart (thesis figure 7.1);
- :func:`replay_figure`: the timeline of one replay: ground speed, each wheel's speed, torque
  and slip, ``xi`` per wheel and the four pair values, with the event bounds and the detections
  (thesis figure 7.2).
"""

from __future__ import annotations

from os import PathLike
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from alps_app.atomic import atomic_write
from rover_tools.idea.bank import HypothesisBank
from rover_tools.idea.detector import PAIRS
from rover_tools.idea.replay import Replay
from rover_tools.logs import WHEELS


def bank_figure(bank: HypothesisBank) -> Figure:
    """Phi vs Gamma(1,1) and Phi vs Gamma(1,2) of every hypothesis (thesis fig 7.1)."""
    fig = Figure(figsize=(9, 4), layout="constrained")
    FigureCanvasAgg(fig)
    nominal = np.arange(bank.size) < bank.n_nominal
    labels = ("Gamma(1,1), torque [m/s/Nm]", "Gamma(1,2), wheel speed [m/s/(rad/s)]")
    for col, label in enumerate(labels):
        ax = fig.add_subplot(1, 2, col + 1)
        ax.scatter(bank.gamma[nominal, col], bank.phi[nominal], marker="o", label="nominal")
        ax.scatter(
            bank.gamma[~nominal, col], bank.phi[~nominal], marker="x", label="immobilization"
        )
        ax.set_xlabel(label)
        ax.set_ylabel("Phi")
        ax.grid(True, alpha=0.3)
    fig.axes[0].legend(loc="best")
    fig.suptitle(bank.name or "hypothesis bank")
    return fig


def replay_figure(result: Replay) -> Figure:
    """Timeline of a replay (thesis fig 7.2): signals, xi, pair values, bounds, detections."""
    log = result.log
    fig = Figure(figsize=(10, 12), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(6, 1, sharex=True)
    axes[0].plot(log.t, log.v_x, color="k")
    axes[0].set_ylabel("v_x [m/s]")
    for ax, data, label in (
        (axes[1], log.wheel_speed, "wheel speed [rad/s]"),
        (axes[2], log.torque, "torque [Nm]"),
        (axes[3], 100.0 * log.slip, "slip [%]"),
        (axes[4], result.xi, "xi"),
    ):
        for w, wheel in enumerate(WHEELS):
            ax.plot(log.t, data[:, w], label=wheel)
        ax.set_ylabel(label)
    for p, pair in enumerate(PAIRS):
        axes[5].plot(log.t, result.pairs[:, p], label=pair)
    axes[5].axhline(result.settings.threshold, color="0.5", lw=0.8)
    axes[5].set_ylabel("Xi (pairs)")
    axes[5].set_xlabel("t [s]")
    axes[1].legend(loc="upper right", ncols=4, fontsize="small")
    axes[5].legend(loc="upper right", ncols=2, fontsize="small")
    for ax in axes:
        for name in ("start", "stop"):
            if name in log.events:
                ax.axvline(log.t[log.events[name]], color="k", lw=2, alpha=0.6)
        for det in result.detections:
            ax.axvline(det.t_s, color="r", ls="--", lw=1)
        ax.grid(True, alpha=0.3)
    fig.suptitle(Path(log.source).name if log.source else "replay")
    return fig


def save_figure(fig: Figure, path: str | PathLike[str], dpi: int = 110) -> Path:
    """Write a figure as PNG (atomically, creating the folder) and return the path."""
    return atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=dpi))
