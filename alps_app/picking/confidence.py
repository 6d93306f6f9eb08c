"""Per-trace review flags of a ``global`` layer: where its pick may not be on its reflector.

A pick is flagged for review where the evidence for it is weak in one of two ways that a
wrong pick shows (calibrated on the sample transect and on
:func:`alps_app.synthetic.synthetic_close_firn` against their ground truth, see
``benchmarks/bench_confidence.py``):

* the step into the trace is incoherent: the best correlation coefficient of the ``N``-sample
  windows of adjacent traces is below :data:`FLAG_COHERENCE` (a noise burst, a gap);
* the layer is faint there: its amplitude at the pick (polarity applied) is below
  :data:`FLAG_AMPLITUDE_FRACTION` of the layer's median amplitude (a fading reflector, where
  the path may coast onto a neighbour or noise).

Flagged traces closer than :data:`FLAG_JOIN_TRACES` are joined into one stretch, so that a user
reviewing a file visits stretches, not single traces.
"""

from __future__ import annotations

import numpy as np

FLAG_COHERENCE = 0.3
"""Step coherence below which a pick is flagged."""

FLAG_AMPLITUDE_FRACTION = 0.35
"""Fraction of the layer's median amplitude below which a pick is flagged."""

FLAG_JOIN_TRACES = 5
"""Flagged traces at most this many traces apart are joined into one stretch."""


def review_flags(
    traces: np.ndarray, picks: np.ndarray, coherence: np.ndarray, polarity: int
) -> np.ndarray:
    """bool ``[n_traces]``: traced traces of a layer that need review (see module docstring).

    Parameters
    ----------
    traces
        float ``[trace, sample]`` amplitudes.
    picks
        int rows per trace (-1 = untraced).
    coherence
        Step coherence per trace in [0, 1] (NaN at anchors and untraced traces).
    polarity
        1 (maxima) or -1 (minima).
    """
    traced = picks >= 0
    idx = np.flatnonzero(traced)
    flags = np.zeros(picks.size, dtype=bool)
    if idx.size == 0:
        return flags
    amplitude = polarity * traces[idx, picks[idx]]
    median = float(np.median(amplitude))
    faint = amplitude < FLAG_AMPLITUDE_FRACTION * median if median > 0 else amplitude <= 0
    flags[idx] = faint | (np.nan_to_num(coherence[idx], nan=1.0) < FLAG_COHERENCE)
    return join_stretches(flags, FLAG_JOIN_TRACES) & traced


def join_stretches(flags: np.ndarray, gap: int) -> np.ndarray:
    """``flags`` with every run of False at most ``gap`` long between two True set to True."""
    out = flags.copy()
    hits = np.flatnonzero(flags)
    if hits.size < 2:
        return out
    for a, b in zip(hits[:-1], hits[1:]):
        if 1 < b - a <= gap + 1:
            out[a:b] = True
    return out


def flagged_stretches(flags: np.ndarray) -> list[tuple[int, int]]:
    """First and last trace (inclusive) of every run of True in ``flags``."""
    edges = np.diff(np.concatenate([[0], np.asarray(flags, dtype=np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1))


def next_flagged(flags: np.ndarray, after: int) -> tuple[int, int] | None:
    """The first flagged stretch starting after trace ``after`` (wrapping round to the first
    one), or None when nothing is flagged."""
    stretches = flagged_stretches(flags)
    if not stretches:
        return None
    for a, b in stretches:
        if a > after:
            return int(a), int(b)
    a, b = stretches[0]
    return int(a), int(b)
