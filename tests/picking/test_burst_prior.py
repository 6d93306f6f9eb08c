"""Layers crossing a noise burst over a steep section leave it on their own crests: the
position prior of the joint tracing (:func:`alps_app.picking.joint_tracing.bridge_prior`),
checked against the truth of a hard synthetic radargram held out from the tuning (seeds 0-3)."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.picking import joint_tracing
from alps_app.picking.joint_tracing import PRIOR_TRACES, PRIOR_WEIGHT, bridge_prior
from alps_app.picking.tracer import (
    PreparedRadargram,
    trace_layer,
    trace_layer_in_stack,
    trace_layers,
)
from alps_app.synthetic import synthetic_close_firn

TRACES = slice(450, 1050)
ROWS = slice(280, 520)
LAYERS = range(11, 17)
BURST = (655, 719)
"""``synthetic_close_firn(seed=6)`` cut to six close layers (L12-L17, 10-11 rows apart in
L13-L16) over traces 450-1049: a noise burst of 7 times the background (traces 655-679,
715-718) and 55 times (680-714) covers a ramp of 40 rows (``seed=6`` at full size had 4 of
its 37 layers leaving that burst on a neighbour's crest)."""


def traced() -> list[tuple[np.ndarray, np.ndarray]]:
    """Picks of the layers of the cut seeded at their true peak near trace 1000, and the
    rows of all their true peaks."""
    rg, truth = synthetic_close_firn(seed=6)
    data = rg.data[ROWS, TRACES]
    seeds = [truth.visible_seed(k, 1000) for k in LAYERS]
    seeds = [(t - TRACES.start, r - ROWS.start) for t, r in seeds]
    results = trace_layers(data, seeds)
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
def test_layers_leave_a_burst_over_a_ramp_on_their_own_crests(monkeypatch):
    """With the prior every layer is within 2 samples of its truth on at least 95 % of the
    traces outside the burst and none follows a neighbour; without it, L14 and L15 come out
    of the burst a crest low (62 % within 2 samples) and one of them follows its neighbour
    to the start of the cut."""
    worst, following = outside_burst_scores(traced())
    assert worst >= 0.95 and following == 0
    monkeypatch.setattr(joint_tracing, "PRIOR_WEIGHT", 0.0)
    worst, following = outside_burst_scores(traced())
    assert worst < 0.7 and following >= 1, "the cut no longer makes a layer leave the burst"


@pytest.mark.slow
def test_a_layer_clicked_beside_a_picked_one_leaves_the_burst_on_its_own_crest(monkeypatch):
    """One click (``trace_layer_in_stack``) on L12 of the cut beside L14, picked before by a
    click of its own: the stack's guide bridges the burst and the prior holds L12 within 2
    samples of its truth on at least 95 % of the traces outside it; without the prior it comes
    out of the burst a crest off (62 %)."""
    rg, truth = synthetic_close_firn(seed=6)
    prep = PreparedRadargram(rg.data[ROWS, TRACES])
    (t0, r0), (t1, r1) = (truth.visible_seed(k, 1000) for k in (LAYERS[0], LAYERS[2]))
    picked = trace_layer(prep, t1 - TRACES.start, r1 - ROWS.start)
    rows = truth.peak_rows[LAYERS[0], TRACES] - ROWS.start
    t = np.arange(TRACES.start, TRACES.stop)
    outside = (t < BURST[0]) | (t >= BURST[1])

    def clicked() -> float:
        new = trace_layer_in_stack(
            prep, t0 - TRACES.start, r0 - ROWS.start, picked.picks[None],
            picked.confidence[None], [t1 - TRACES.start],
        )  # fmt: skip
        return float(np.mean(np.abs(new.picks - rows)[outside] <= 2))

    assert clicked() >= 0.95
    monkeypatch.setattr(joint_tracing, "PRIOR_WEIGHT", 0.0)
    assert clicked() < 0.8, "the cut no longer makes a clicked layer leave the burst"


def stack_data(centres: np.ndarray, n_samples: int = 200) -> np.ndarray:
    """float ``[trace, sample]``: Gaussian pulses (width 2 rows) at ``centres``
    (``[layer, trace]`` rows)."""
    rows = np.arange(n_samples)[None, :]
    return sum(np.exp(-(((rows - c[:, None]) / 2.0) ** 2)) for c in centres)


def test_bridge_prior_holds_the_offset_carried_across():
    """Layers 11-17 rows apart that move 8 rows down across a bridged stretch (100, 140), a
    path seeded after it that left the stretch on the crest below (11 rows too deep): beyond
    the far end the target is the path 11 rows up, its weight falling from ``PRIOR_WEIGHT``
    over ``PRIOR_TRACES`` traces; nothing elsewhere, nor for a stretch around the seed or
    between the seed and a pin, nor where the guide's shift is not the layer's own (off by 5
    rows)."""
    n = 300
    shift = np.clip((np.arange(n) - 100) / 40, 0, 1) * 8  # rows down, traces 100..140
    guide = np.round(shift).astype(np.int64)
    centres = np.array([60 + gap + shift for gap in (0, 12, 27, 38, 55, 68)])
    traces = stack_data(centres)
    picks = np.rint(centres[3]).astype(np.int64)
    picks[140:] = np.rint(centres[2][140:]).astype(np.int64)  # on its crest from the entry on
    rows, weight = bridge_prior(picks, guide, [(100, 140)], [200], traces, 40.0)
    held = np.flatnonzero(weight > 0)
    assert held.max() == 100 and held.min() == 100 - PRIOR_TRACES + 1
    np.testing.assert_array_equal(rows[held], picks[held] - 11)
    assert weight[100] == PRIOR_WEIGHT and np.all(np.diff(weight[held]) > 0)
    _, around = bridge_prior(picks, guide, [(100, 140)], [120], traces, 40.0)
    assert not around.any()
    _, pinned = bridge_prior(picks, guide, [(100, 140)], [200, 30], traces, 40.0)
    assert not pinned.any()
    wrong = guide + np.round(np.clip((np.arange(n) - 100) / 40, 0, 1) * 5).astype(np.int64)
    _, unconfirmed = bridge_prior(picks, wrong, [(100, 140)], [200], traces, 40.0)
    assert not unconfirmed.any()
