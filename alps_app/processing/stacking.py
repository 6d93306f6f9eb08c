"""Trace stacking: average groups of consecutive traces (thesis section 2.3.2)."""

from __future__ import annotations

import numpy as np

from alps_app.io.radargram import Radargram
from alps_app.processing._validate import positive_int
from alps_app.processing.windows import per_trace_window_means, window_mean


def stack(rg: Radargram, factor: int = 7) -> Radargram:
    """Average every ``factor`` consecutive traces into one (thesis: 7).

    Incoherent noise drops by about ``sqrt(factor)`` while layers that are flat over the group
    keep their amplitude. A last group shorter than ``factor`` is averaged as it is, so no
    trace is lost. Per-trace time, position, elevation and distance are averaged too and
    ``scans_per_m`` / ``scans_per_s`` are divided by ``factor``.

    Parameters
    ----------
    rg
        Radargram.
    factor
        Number of traces per stacked trace.
    """
    factor = positive_int("factor", factor)
    lo = np.arange(0, rg.n_traces, factor)
    hi = np.minimum(lo + factor, rg.n_traces)
    out = window_mean(rg.data, lo, hi)
    per_trace = per_trace_window_means(rg.select_traces(slice(None)), lo, hi)
    return rg.with_step(
        "stack",
        out,
        params={"factor": factor},
        scans_per_m=None if rg.scans_per_m is None else rg.scans_per_m / factor,
        scans_per_s=None if rg.scans_per_s is None else rg.scans_per_s / factor,
        **per_trace,
    )
