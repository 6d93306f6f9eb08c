"""A radargram on which the seeds of a layer decide its path: one reflector that splits in two
equally strong branches (a pinch-out seen from the other side), so no tracer can know which
branch the layer follows without a seed on it."""

from __future__ import annotations

import numpy as np

from alps_app.io.radargram import Radargram

STEM_ROW = 130
"""Row of the reflector before it splits (samples)."""

SPLIT_TRACE = 150
"""First trace of the two branches."""


def forked_reflector(
    n_samples: int = 260, n_traces: int = 300, slope: float = 0.5
) -> tuple[Radargram, np.ndarray, np.ndarray]:
    """The radargram (Gaussian pulses 1.5 samples wide, noise 2 % of their height, seed 0) and
    the rows of its upper and lower branch at every trace (both :data:`STEM_ROW` before
    :data:`SPLIT_TRACE`, then ``slope`` rows per trace up and down)."""
    t = np.arange(n_traces)
    spread = slope * np.maximum(t - SPLIT_TRACE, 0)
    upper, lower = STEM_ROW - spread, STEM_ROW + spread
    rows = np.arange(n_samples)[:, None]

    def pulse(centre: np.ndarray) -> np.ndarray:
        return np.exp(-0.5 * ((rows - centre[None, :]) / 1.5) ** 2)

    data = np.maximum(pulse(upper), pulse(lower))
    data += 0.02 * np.random.default_rng(0).standard_normal(data.shape)
    return Radargram(data=data.astype(np.float32), sample_interval_ns=0.5), upper, lower
