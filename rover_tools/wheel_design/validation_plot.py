"""PNG of a validation of the calculator against rover logs (matplotlib, Agg; no GUI toolkit)."""

from __future__ import annotations

from os import PathLike
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from rover_tools.wheel_design.plots import save_figure
from rover_tools.wheel_design.validation import INVERSION_SLIPS, Validation

MODEL_COLOURS = {"thesis-code": "tab:blue", "si": "tab:red", "none": "tab:green"}


def plot_validation(validation: Validation, path: str | PathLike[str]) -> Path:
    """Save model vs logged torque, drawbar pull and speed against slip as a PNG.

    Left: every logged (slip, torque) sample, the bins' median torque with its interquartile
    range, and the model torque (the same for every bulldozing model). Middle: the model drawbar
    pull of each bulldozing model, against the logged cruise without a tow (zero). Right: the
    bins' median speed and the model speed on the drive's torque-speed line.
    """
    log = validation.logged
    figure = Figure(figsize=(15, 4.6))
    torque, pull, speed = figure.subplots(1, 3)
    slip_pct = 100.0 * INVERSION_SLIPS
    torque.plot(
        100.0 * log.all_slip, log.all_torque_Nm, ".", ms=2, color="0.75", label="logged samples"
    )
    errors = np.vstack([log.torque_Nm - log.torque_q25_Nm, log.torque_q75_Nm - log.torque_Nm])
    torque.errorbar(
        100.0 * log.slip,
        log.torque_Nm,
        yerr=errors,
        fmt="ko",
        capsize=3,
        label="logged median and IQR per slip bin",
    )
    first = validation.models[0]
    torque.plot(slip_pct, first.curve_torque_Nm, "-", color="tab:purple", label="model")
    torque.set(xlabel="slip [%]", ylabel="wheel torque [Nm]", title="Torque (eq. 3.13)")
    torque.set_xlim(-10, 60)
    torque.set_ylim(0, max(90.0, float(np.nanmax(log.torque_Nm)) * 1.5))
    pull.axhline(0.0, color="k", lw=1.5, label="logged: cruise without a tow")
    for model in validation.models:
        colour = MODEL_COLOURS.get(model.bulldozing_model)
        rms = validation.rms(model.bulldozing_model)["drawbar_pull_N"]
        label = f"bulldozing {model.bulldozing_model} (RMS residual {rms:.0f} N)"
        pull.plot(slip_pct, model.curve_drawbar_pull_N, "-", color=colour, label=label)
        pull.plot(100.0 * log.slip, model.drawbar_pull_N, "o", color=colour)
    pull.set(xlabel="slip [%]", ylabel="drawbar pull per wheel [N]", title="Drawbar pull")
    pull.set_xlim(-10, 60)
    speed.plot(100.0 * log.slip, log.speed_m_s, "ko", label="logged median per slip bin")
    speed.plot(100.0 * log.slip, first.speed_m_s, "s--", color="tab:purple", label="model")
    speed.set(xlabel="slip [%]", ylabel="ground speed [m/s]", title="Speed on the drive line")
    speed.set_ylim(bottom=0)
    for axes in (torque, pull, speed):
        axes.grid(True, alpha=0.3)
        axes.legend(fontsize=7)
    figure.suptitle(
        f"{validation.rover} on {validation.snow or 'custom snow'}: {log.all_slip.size} wheel "
        f"samples of {log.n_logs} logs; best-supported bulldozing model: "
        f"{validation.supported_model}"
    )
    return save_figure(figure, path)
