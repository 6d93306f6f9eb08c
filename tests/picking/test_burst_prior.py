"""Layers crossing a noise burst over a steep section leave it on their own crests: the
position prior of the joint tracing (:func:`alps_app.picking.joint_tracing.bridge_prior`),
checked against the truth of a hard synthetic radargram held out from the tuning (seeds 0-3)."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.picking import joint_tracing
from alps_app.picking.joint_tracing import PRIOR_TRACES, PRIOR_WEIGHT, bridge_prior
from alps_app.picking.tracer import trace_layers
from alps_app.synthetic import synthetic_close_firn

TRACES = slice(450, 1050)
ROWS = slice(280, 520)
LAYERS = range(11, 17)
BURST = (655, 719)
"""``synthetic_close_firn(seed=6)`` cut to six close layers (L12-L17, 10-11 rows apart in
L13-L16) over traces 450-1049: a noise burst of 7 times the background (traces 655-679,
715-718) and 55 times (680-714) covers a ramp of 40 rows (``seed=6`` at full size had 4 of
its 37 layers leaving that burst on a neighbour's crest)."""


def traced(prior_weight: float) -> list[tuple[np.ndarray, np.ndarray]]:
    rg, truth = synthetic_close_firn(seed=6)
    data = rg.data[ROWS, TRACES]
    seeds = [truth.visible_seed(k, 1000) for k in LAYERS]
    seeds = [(t - TRACES.start, r - ROWS.start) for t, r in seeds]
    old = joint_tracing.PRIOR_WEIGHT
    joint_tracing.PRIOR_WEIGHT = prior_weight
    try:
        results = trace_layers(data, seeds)
    finally:
        joint_tracing.PRIOR_WEIGHT = old
    rows = truth.peak_rows[list(LAYERS), TRACES] - ROWS.start
    return [(r.picks, rows) for r in results]


def outside_burst_scores(layers: list[tuple[np.ndarray, np.ndarray]]) -> tuple[float, int]:
    """The worst layer's fraction of traces within 2 samples, outside the burst, and the
    layers following a neighbour there (20 traces or more within 2 samples of another
    layer's truth while more than 4 from their own)."""
    t = np.arange(TRACES.start, TRACES.stop)
    outside = (t < BURST[0]) | (t >= BURST[1])
    worst, following = 1.0, 0
    for k, (picks, rows) in enumerate(layers):
        err = np.abs(picks - rows[k])[outside]
        on_other = np.abs(np.delete(rows, k, axis=0) - picks).min(axis=0)[outside]
        worst = min(worst, float(np.mean((picks[outside] >= 0) & (err <= 2))))
        following += int(np.sum((on_other <= 2) & (err > 4)) >= 20)
    return worst, following


@pytest.mark.slow
def test_layers_leave_a_burst_over_a_ramp_on_their_own_crests():
    """With the prior every layer is within 2 samples of its truth on at least 95 % of the
    traces outside the burst and none follows a neighbour; without it, L14 and L15 come out
    of the burst a crest low (62 % within 2 samples) and one of them follows its neighbour
    to the start of the cut."""
    worst, following = outside_burst_scores(traced(PRIOR_WEIGHT))
    assert worst >= 0.95 and following == 0
    worst, following = outside_burst_scores(traced(0.0))
    assert worst < 0.7 and following >= 1, "the cut no longer makes a layer leave the burst"


def test_bridge_prior_holds_the_offset_carried_across():
    """A path that entered a bridged stretch (100, 140) from a seed after it on row 50 and
    left it 10 rows below where the guide's shift (+8 over the stretch) carries it: the
    target is the path 10 rows up beyond the far end, its weight falling from
    ``PRIOR_WEIGHT`` over ``PRIOR_TRACES`` traces; nothing elsewhere, nor for a stretch
    around the seed."""
    n = 300
    guide = np.zeros(n, dtype=np.int64)
    guide[:100] = -8  # the stack moves 8 rows down across the stretch, towards the seed
    guide[100:141] = np.round(np.linspace(-8, 0, 41)).astype(np.int64)
    picks = np.full(n, 50, dtype=np.int64)
    picks[:100] = 50 - 8 + 10 + np.arange(100) % 2  # on the crest below, with jitter
    rows, weight = bridge_prior(picks, guide, [(100, 140)], seed_trace=200)
    held = np.flatnonzero(weight > 0)
    assert held.max() == 100 and held.min() == 100 - PRIOR_TRACES + 1
    np.testing.assert_array_equal(rows[held], picks[held] - 10)
    assert weight[100] == PRIOR_WEIGHT and np.all(np.diff(weight[held]) > 0)
    _, around = bridge_prior(picks, guide, [(100, 140)], seed_trace=120)
    assert not around.any()
