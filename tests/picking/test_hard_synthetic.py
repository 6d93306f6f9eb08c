"""The global tracer and its review flags on a hard synthetic firn radargram, held out from the
calibration of :mod:`alps_app.picking.confidence` (which used seeds 10-21 at full size).

Issue 11 asks for 95 % of traces within 2 samples, at most 1 layer in 20 following a
neighbour, and flags catching 80 % of the wrong traces while flagging at most 5 % of the
correct ones. Traced together (:mod:`alps_app.picking.joint_tracing`) the layers of this
radargram keep 97 % of their traces within 2 samples and 1 of its 10 layers follows a
neighbour; each traced alone, 87 % and 3 layers (so the bounds below fail without the joint
tracing). The flags then catch all of the 241 wrong traces and flag 3.4 % of the correct
ones; alone, 81 % of 1050 and 7.6 %.
"""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.picking.commands import AddLayer
from alps_app.picking.flag_score import FlagScore
from alps_app.picking.layers import LayerSet
from alps_app.picking.tracer import PreparedRadargram, trace_layers
from alps_app.synthetic import synthetic_close_firn


@pytest.fixture(scope="module")
def traced():
    rg, truth = synthetic_close_firn(512, 800, seed=2)
    layers = np.flatnonzero(truth.resolvable)
    seeds = [truth.visible_seed(k, 400) for k in layers]
    results = trace_layers(PreparedRadargram(rg.data), seeds)
    return [(r, truth.peak_rows[k]) for r, k in zip(results, layers)]


@pytest.mark.slow
def test_close_layers_are_held(traced):
    within = [np.mean((r.picks >= 0) & (np.abs(r.picks - truth) <= 2)) for r, truth in traced]
    assert np.mean(within) >= 0.96


@pytest.mark.slow
def test_at_most_one_layer_follows_a_neighbour(traced):
    rows = np.array([truth for _, truth in traced])
    following = 0
    for k, (r, truth) in enumerate(traced):
        on_own = np.abs(r.picks - truth)
        on_other = np.abs(np.delete(rows, k, axis=0) - r.picks).min(axis=0)
        following += int(np.sum((on_other <= 2) & (on_own > 4)) >= 20)
    assert following <= 1


@pytest.mark.slow
def test_flags_point_at_the_wrong_traces(traced):
    score = FlagScore()
    for r, truth in traced:
        score.add(r.picks, truth, r.low_confidence)
    assert score.wrong > 0, "the radargram no longer makes the tracer go wrong anywhere"
    assert score.catch >= 0.8
    assert score.false_rate <= 0.05


FULL_SIZE = {
    # seed: (mean fraction within 2 samples, layers following a neighbour) reached
    0: (0.995, 0),
    2: (0.99, 1),
}
"""Seeds at full size (1024 x 2000), every layer seeded. Seed 0: a layer fading beside its
stronger neighbour after a noise burst; alone 91 % within 2 samples and 8 of 30 layers
following a neighbour; together, retracing the stronger one first left the fading one on the
other's crest (98.3 %, 1 layer): the stack with fewer jumps off the stack's slope there
(99.97 %, 0) is kept. Seed 2: a noise burst over all depths on a steep section (traces
1827-1910) that each layer alone crosses flat, coming out on another reflector (82 % within 2
samples, 20 of 32 layers following a neighbour); together 99.5 % and 1 (99.1 % and 2 when
one retrace order was kept for the whole file)."""


@pytest.fixture(scope="module", params=sorted(FULL_SIZE))
def full_size(request):
    rg, truth = synthetic_close_firn(seed=request.param)
    seeds = [truth.visible_seed(k, 1000) for k in range(truth.n_layers)]
    results = trace_layers(PreparedRadargram(rg.data), seeds)
    layers = [(results[k], truth.peak_rows, k) for k in np.flatnonzero(truth.resolvable)]
    return FULL_SIZE[request.param], layers


@pytest.mark.slow
def test_full_size_radargrams_are_held(full_size):
    (least_within, most_following), layers = full_size
    within, following = [], 0
    for r, rows, k in layers:
        err = np.abs(r.picks - rows[k])
        within.append(np.mean((r.picks >= 0) & (err <= 2)))
        on_other = np.abs(np.delete(rows, k, axis=0) - r.picks).min(axis=0)
        following += int(np.sum((on_other <= 2) & (err > 4)) >= 20)
    assert np.mean(within) >= least_within
    assert following <= most_following


HELD_OUT = [(8, 12)]
"""Full-size seeds held out from the tuning of the joint tracing (seeds 0-3): every layer
seeded, the acceptance of issue 11 over the resolvable layers of the set together."""

HELD_OUT_CLICKS = [(4, 8)]
"""Full-size seeds whose layers are clicked one at a time from the top, as the window adds
them (:class:`~alps_app.picking.commands.AddLayer`, each traced with the layers clicked before
it): 27 of their 114 resolvable layers followed a neighbour with each click traced in its
stack alone, 7 with the layers beside it retraced too, 2 once the other layers the stack shows
off their place are retraced as well (:mod:`alps_app.picking.neighbour_retrace`)."""


def traced_together(rg, starts: list[tuple[int, int]]) -> list:
    return trace_layers(PreparedRadargram(rg.data), starts)


def clicked_one_at_a_time(rg, starts: list[tuple[int, int]]) -> list:
    layerset = LayerSet(radargram=rg)
    for start in starts:
        AddLayer(layerset, start).do()
    return list(layerset)


@pytest.mark.slow
@pytest.mark.parametrize(
    "seeds, trace",
    [(s, traced_together) for s in HELD_OUT]
    + [(s, clicked_one_at_a_time) for s in HELD_OUT_CLICKS],
    ids=lambda v: f"seeds{v[0]}-{v[1] - 1}" if isinstance(v, tuple) else v.__name__,
)
def test_held_out_radargrams_meet_the_acceptance(seeds, trace):
    within, following, score = [], 0, FlagScore()
    for seed in range(*seeds):
        rg, truth = synthetic_close_firn(seed=seed)
        results = trace(rg, [truth.visible_seed(k, 1000) for k in range(truth.n_layers)])
        for k in np.flatnonzero(truth.resolvable):
            picks, rows = results[k].picks, truth.peak_rows
            err = np.abs(picks - rows[k])
            within.append(np.mean((picks >= 0) & (err <= 2)))
            on_other = np.abs(np.delete(rows, k, axis=0) - picks).min(axis=0)
            following += int(np.sum((on_other <= 2) & (err > 4)) >= 20)
            score.add(picks, rows[k], results[k].low_confidence)
    assert np.mean(within) >= 0.95
    assert following <= len(within) / 20
    assert score.wrong > 0 and score.catch >= 0.8
    assert score.false_rate <= 0.05
