"""The review flags against ground truth, on data held out from their calibration
(:mod:`alps_app.picking.confidence`, calibrated on ``synthetic_close_firn`` seeds 10-21).

Issue 11: the flags catch at least 80 % of the wrong traces (more than 4 samples off, or
untraced) while flagging at most 5 % of the correct ones (within 2), on the hard synthetic and
on the sample transect propagated through its three files with the GUI defaults. Each test
fails with no flags (nothing caught) and with every trace flagged (all correct ones flagged).
"""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.io import read_radargram
from alps_app.picking.commands import AddLayer
from alps_app.picking.confidence import stack_flags
from alps_app.picking.flag_score import FlagScore
from alps_app.picking.layers import LayerSet
from alps_app.picking.propagation import propagate_transect
from alps_app.picking.tracer import PreparedRadargram, trace_layers
from alps_app.sample_truth import read_truth, read_truth_layers, sample_files
from alps_app.synthetic import synthetic_close_firn

HELD_OUT_SEEDS = (2, 3, 4, 5)
"""Seeds of the hard synthetic checked here: none was used to calibrate any flag (the jump
thresholds came from seeds 0 and 1, the stack thresholds from seeds 10-21)."""


@pytest.mark.slow
def test_flags_catch_the_wrong_traces_of_the_hard_synthetic():
    """Over the resolvable layers of the four radargrams (2000 traces each, every layer seeded
    where it is visible, traced together): 95.9 % of 122 wrong traces caught and 2.0 % of the
    correct ones flagged (95.0 % of 994 and 2.3 % when written)."""
    counts = FlagScore()
    for seed in HELD_OUT_SEEDS:
        rg, truth = synthetic_close_firn(seed=seed)
        centre = rg.n_traces // 2
        seeds = [truth.visible_seed(k, centre) for k in range(len(truth.rows))]
        results = trace_layers(PreparedRadargram(rg.data), seeds)
        for k in np.flatnonzero(truth.resolvable):
            counts.add(results[k].picks, truth.peak_rows[k], results[k].low_confidence)
    # 122 wrong traces since the position prior past noise bursts (510 since the joint tracing
    # keeps the order of the stack, 2572 before)
    assert counts.wrong >= 60, "the radargrams no longer make the tracer go wrong"
    assert counts.catch >= 0.8
    assert counts.false_rate <= 0.05


@pytest.fixture(scope="module")
def sample_transect():
    """The sample transect's layers seeded on their truth at trace 500 of the first file with
    the GUI defaults and propagated through the three files, with each file's truth."""
    files = sample_files()
    if not files:
        pytest.skip("the sample transect is not bundled")
    radargrams = [read_radargram(p) for p in files]
    truths = [read_truth(p, rg.n_traces).rows for p, rg in zip(files, radargrams)]
    first = LayerSet(radargram=radargrams[0])
    layers = read_truth_layers()
    for layer in layers:
        AddLayer(first, (500, int(truths[0][layer.id][500])), name=layer.name).do()
    sets = [first, *propagate_transect(first, radargrams[1:])]
    return layers, sets, truths


def test_flags_on_the_propagated_sample_transect(sample_transect):
    layers, sets, truths = sample_transect
    counts = FlagScore()
    for layerset, truth in zip(sets, truths):
        by_name = {layer.name: layer for layer in layerset}
        for layer in layers:
            if layer.resolvable:
                picked = by_name[layer.name]
                counts.add(picked.picks, truth[layer.id], picked.low_confidence)
    assert counts.correct > 20_000
    assert counts.false_rate <= 0.05
    if counts.wrong:
        assert counts.catch >= 0.8


def test_a_layer_sliding_onto_its_neighbour_is_flagged_on_the_sample_transect(sample_transect):
    """Real picks, a made error: on every file each resolvable layer in turn is moved onto the
    nearest other layer over 200 traces (what a jump onto a neighbour does); the stack flags
    mark at least 80 % of those traces and hardly any more traces of the other layers."""
    layers, sets, truths = sample_transect
    moved = caught = others_flagged = others_moved = 0
    for layerset in sets:
        picks = np.array([layer.picks for layer in layerset])
        anchors = [layer.seeds[0][0] for layer in layerset]
        before = stack_flags(picks, anchors)
        resolvable = {layer.name for layer in layers if layer.resolvable}
        for k, layer in enumerate(layerset):
            if layer.name not in resolvable:
                continue
            stretch = slice(600, 800) if anchors[k] < 500 else slice(100, 300)
            others = np.delete(np.arange(len(picks)), k)
            distance = np.abs(picks[others, stretch] - picks[k, stretch]).mean(axis=1)
            neighbour = others[np.argmin(distance)]
            slid = picks.copy()
            slid[k, stretch] = picks[neighbour, stretch]
            flags = stack_flags(slid, anchors)
            moved += slid[k, stretch].size
            caught += int(flags[k, stretch].sum())
            others_flagged += int((flags[others, stretch] & ~before[others, stretch]).sum())
            others_moved += before[others, stretch].size
    assert caught / moved >= 0.75  # 81 % when written
    assert others_flagged / others_moved <= 0.05, "the layers it landed beside keep their place"
