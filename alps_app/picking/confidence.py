"""Per-trace review flags of a ``global`` layer: where its pick may not be on its reflector.

A pick is flagged for review where the evidence for it is weak, or where the layer may have
left its reflector:

* the step into the trace is incoherent: the best correlation coefficient of the ``N``-sample
  windows of adjacent traces is below :data:`FLAG_COHERENCE` (a noise burst, a gap);
* the layer is faint there: its amplitude at the pick (polarity applied) is below
  :data:`FLAG_AMPLITUDE_FRACTION` of the layer's median amplitude;
* the path jumped: beyond a sudden move off the dip guide of at least :data:`JUMP_ROWS` rows
  within :data:`JUMP_TRACES` traces, the layer is flagged while such moves add up to
  :data:`FLAG_DRIFT` rows or more (a jump onto a neighbour; it clears when the path jumps back).
  Firn layers are nearly conformal, so a pick that keeps its neighbours' slope stays unflagged;
* the layer left its place in the stack (layers traced together, :func:`stack_flags`): its
  distance to its :data:`STACK_NEIGHBOURS` nearest layers changed, since its seed, by more than
  :data:`STACK_TOLERANCE_ROWS` rows plus :data:`STACK_TOLERANCE_GAP` of that distance for most of
  them. The gaps between firn layers breathe slowly (about 10 % along a file), a layer that
  slid onto a neighbour's crest, or onto the other lobe of its own wavelet, moves against all
  of its neighbours at once; a neighbour that went wrong moves against only one of them.

Flagged traces closer than :data:`FLAG_JOIN_TRACES` are joined into one stretch, so that a user
reviewing a file visits stretches, not single traces.

Calibration, against ground truth, on :func:`alps_app.synthetic.synthetic_close_firn` seeds
10-21 (2000 traces, every layer seeded where it is visible and traced together with
:func:`~alps_app.picking.tracer.trace_layers`, as ``benchmarks/accuracy_tracer.py`` does): a
grid over STACK_NEIGHBOURS 3/4/6, STACK_TOLERANCE_ROWS 2-4, STACK_TOLERANCE_GAP 0.1-0.3, the
stack threshold 0.7-1.2 and FLAG_AMPLITUDE_FRACTION 0.15/0.25, choosing the most wrong traces
(more than 4 samples off) flagged with at most 3.5 % of the correct ones (within 2) flagged:
99.5 % and 2.3 % there. The jump and coherence thresholds are those calibrated before on seeds
0 and 1. Held out from both, seeds 2-5: 95.0 % and 2.3 % (with the joint tracer of the time of
writing); the sample transect propagated through its three files: 2.2 % of its correct
traces (none is wrong);
``tests/picking/test_flag_calibration.py`` asserts these against the issue's 80 % and 5 %.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

FLAG_COHERENCE = 0.1
"""Step coherence below which a pick is flagged."""

FLAG_AMPLITUDE_FRACTION = 0.15
"""Fraction of the layer's median amplitude below which a pick is flagged."""

JUMP_TRACES = 15
"""Traces over which a move off the guide counts as sudden (see :func:`jump_drift`)."""

JUMP_ROWS = 8
"""Rows off the guide within :data:`JUMP_TRACES` traces that make a sudden move."""

FLAG_DRIFT = 8.0
"""Rows of sudden moves off the guide beyond which the layer is flagged: a path that jumped
onto a neighbour (10 rows or more away in firn at 400 MHz) stays flagged until it jumps back."""

FLAG_JOIN_TRACES = 5
"""Flagged traces at most this many traces apart are joined into one stretch."""

STACK_NEIGHBOURS = 4
"""Layers (the nearest at the seed) a layer's place in the stack is measured against."""

STACK_TOLERANCE_ROWS = 2.0
"""Change of the distance to a neighbour (rows) that is always tolerated (the 2 rows within
which a pick counts as on its reflector)."""

STACK_TOLERANCE_GAP = 0.2
"""Further tolerated change, as a fraction of the distance to the neighbour at the seed (gaps
between firn layers breathe by about 10 % along track)."""


def review_flags(
    traces: np.ndarray,
    picks: np.ndarray,
    coherence: np.ndarray,
    polarity: int,
    deviation: np.ndarray | None = None,
    anchors: tuple[int, ...] = (),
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
    deviation, anchors
        The path's move beyond the guide's drift per step and the anchor traces
        (:class:`alps_app.picking.viterbi.Path`); with them, the stretches beyond a sudden move
        off the guide are flagged too (:func:`jump_drift`).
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
    if deviation is not None and anchors:
        flags |= np.abs(jump_drift(np.nan_to_num(deviation), anchors)) >= FLAG_DRIFT
    return join_stretches(flags, FLAG_JOIN_TRACES) & traced


def stack_residual(
    picks: np.ndarray, anchors: Sequence[int], layers: Sequence[int] | None = None
) -> np.ndarray:
    """float ``[layer, trace]``: how far each layer left its place in the stack, in tolerances.

    For layer ``k`` seeded at trace ``anchors[k]`` and each of its :data:`STACK_NEIGHBOURS`
    nearest layers ``j`` there (distance ``g = picks[k, s] - picks[j, s]``), the change of the
    distance, ``|picks[k] - picks[j] - g|``, is divided by its tolerance
    ``STACK_TOLERANCE_ROWS + STACK_TOLERANCE_GAP * |g|``; the value is the median over the
    neighbours traced at the trace (0 where fewer than two are, or the layer is untraced).

    ``picks`` are int rows ``[layer, trace]`` (-1 untraced) of the layers of one radargram;
    only the rows of ``layers`` (default: all) are computed, the others are 0.
    """
    picks = np.asarray(picks, dtype=np.int64)
    n_layers, n_traces = picks.shape
    out = np.zeros((n_layers, n_traces))
    for k in range(n_layers) if layers is None else layers:
        s = int(anchors[k])
        others = np.array([j for j in range(n_layers) if j != k and picks[j, s] >= 0], int)
        if picks[k, s] < 0 or others.size < 2:
            continue
        gaps = picks[k, s] - picks[others, s]
        near = np.argsort(np.abs(gaps), kind="stable")[:STACK_NEIGHBOURS]
        j, g = others[near], gaps[near][:, None]
        tolerance = STACK_TOLERANCE_ROWS + STACK_TOLERANCE_GAP * np.abs(g)
        both = (picks[j] >= 0) & (picks[k] >= 0)
        ratio = np.where(both, np.abs(picks[k] - picks[j] - g) / tolerance, np.nan)
        count = both.sum(axis=0)
        ordered = np.sort(ratio, axis=0)  # NaN last: the middle of the first ``count``
        columns = np.arange(n_traces)
        lower = ordered[np.maximum(count - 1, 0) // 2, columns]
        upper = ordered[np.minimum(count // 2, len(j) - 1), columns]
        out[k] = np.where(count >= 2, (lower + upper) / 2, 0.0)
    return out


def stack_flags(
    picks: np.ndarray, anchors: Sequence[int], layers: Sequence[int] | None = None
) -> np.ndarray:
    """bool ``[layer, trace]``: traces where a layer left its place in the stack of the layers
    traced with it (:func:`stack_residual` of at least 1), joined into stretches; only for
    ``layers`` (default: all; the others are False)."""
    flagged = stack_residual(picks, anchors, layers) >= 1.0
    return np.array([join_stretches(f, FLAG_JOIN_TRACES) for f in flagged]).reshape(flagged.shape)


def identity_drift(moves: np.ndarray, anchors: tuple[int, ...]) -> np.ndarray:
    """Cumulative ``moves`` (rows per step) outward from the anchors: backward from the first
    anchor, forward from each anchor up to the next one (0 at the anchors)."""
    out = np.zeros(moves.size)
    first = min(anchors)
    out[:first] = np.cumsum(moves[:first][::-1])[::-1]
    ends = [*sorted(anchors), moves.size]
    for a, b in zip(ends[:-1], ends[1:]):
        out[a + 1 : b] = np.cumsum(moves[a + 1 : b])
    return out


def jump_drift(deviation: np.ndarray, anchors: tuple[int, ...]) -> np.ndarray:
    """Rows a layer moved off the guide in sudden moves, summed outward from the anchors.

    ``deviation`` is the path's move beyond the guide's drift per step (rows, away from the
    segment's anchor). A trace ends a *sudden move* when the path moved at least
    :data:`JUMP_ROWS` rows off the guide over the last :data:`JUMP_TRACES` traces; the
    deviations of the steps of every sudden move are summed from the anchor outward, so the
    whole stretch beyond a jump onto a neighbour carries it (until a jump back), while the slow
    divergence of a layer from its neighbours' slope does not count.
    """
    from scipy.ndimage import maximum_filter1d  # on use: the package import stays light

    offset = identity_drift(deviation, anchors)
    t = np.arange(offset.size)
    first = min(anchors)
    earlier = np.where(
        t > first, np.maximum(t - JUMP_TRACES, first), np.minimum(t + JUMP_TRACES, first)
    )
    jump = np.abs(offset - offset[earlier]) >= JUMP_ROWS
    # steps of the move: within JUMP_TRACES / 2 of each such trace
    in_move = maximum_filter1d(jump, JUMP_TRACES + 1)
    return identity_drift(np.where(in_move, deviation, 0.0), anchors)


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
