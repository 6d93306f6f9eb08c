"""A layer added by one click (:class:`~alps_app.picking.commands.AddLayer`) on a file that
already holds ``global`` layers is traced with them as its stack
(:func:`~alps_app.picking.tracer.trace_layer_in_stack`) and its neighbours are retraced with it
(:func:`~alps_app.picking.neighbour_retrace.retrace_neighbours`), checked against the truth of a
hard synthetic radargram.

On ``synthetic_close_firn(512, 1000, seed=2)``, its 12 layers added one click at a time from the
top at their visible seeds: 99.8 % of the traces of the 10 resolvable layers within 2 samples
and none following a neighbour, as when all are traced together by
:func:`~alps_app.picking.tracer.trace_layers` (99.8 %, none); each traced alone (the click of
two versions ago), 87.5 % and 4 layers; with its stack but no neighbour retraced (the last
version), 95.6 % and 1 layer, which had jumped at its click onto the crest of a layer not yet
picked below it.
"""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.picking.commands import AddLayer, CommandStack
from alps_app.picking.layers import LayerSet
from alps_app.picking.tracer import PreparedRadargram, trace_layers
from alps_app.synthetic import synthetic_close_firn


def figures(picks, truth):
    """Fraction of traces within 2 samples over the resolvable layers and the number of them
    following a neighbour (at least 20 traces within 2 samples of another layer while more than
    4 from their own)."""
    within, following = [], 0
    for k in np.flatnonzero(truth.resolvable):
        err = np.abs(picks[k] - truth.peak_rows[k])
        others = np.delete(truth.peak_rows, k, axis=0)
        on_neighbour = (np.abs(others - picks[k]).min(axis=0) <= 2) & (err > 4)
        within.append(float(np.mean((picks[k] >= 0) & (err <= 2))))
        following += int(on_neighbour.sum() >= 20)
    return float(np.mean(within)), following


@pytest.fixture(scope="module")
def clicked():
    rg, truth = synthetic_close_firn(512, 1000, seed=2)
    seeds = [truth.visible_seed(k, rg.n_traces // 2) for k in range(truth.n_layers)]
    layerset = LayerSet(radargram=rg)
    stack = CommandStack()
    states = []
    for seed in seeds:
        states.append([layer.copy() for layer in layerset])
        stack.push(AddLayer(layerset, seed, mode="global"))
    return rg, truth, seeds, layerset, stack, states


@pytest.mark.slow
def test_one_click_at_a_time_is_near_the_joint_trace(clicked):
    rg, truth, seeds, layerset, _, _ = clicked
    click = figures(np.array([layer.picks for layer in layerset]), truth)
    prep = PreparedRadargram(rg.data)
    alone = figures(np.array([r.picks for r in trace_layers(prep, seeds, joint=False)]), truth)
    joint = figures(np.array([r.picks for r in trace_layers(prep, seeds)]), truth)
    assert alone[0] < 0.9 and alone[1] >= 3, "the synthetic should be hard for lone traces"
    assert click[0] >= alone[0] + 0.1
    assert click[0] >= joint[0] - 0.02
    assert click[1] == joint[1] == 0 < alone[1]


@pytest.mark.slow
def test_every_click_undoes_to_the_layers_before_it_and_redoes(clicked):
    _, _, _, layerset, stack, states = clicked
    after = [layer.copy() for layer in layerset]
    moved = [stack.command(i).retraced for i in range(stack.count)]
    assert any(moved), "some click should have retraced a neighbour"
    for state in reversed(states):
        stack.undo()
        assert list(layerset) == state
    for _ in states:
        stack.redo()
    assert list(layerset) == after


def test_alps_clicks_are_traced_alone():
    rg, truth = synthetic_close_firn(512, 300, seed=0)
    layerset = LayerSet(radargram=rg)
    seeds = [truth.visible_seed(k, 150) for k in range(3)]
    for seed in seeds:
        AddLayer(layerset, seed, mode="alps").do()
    alone = trace_layers(rg.data, seeds, mode="alps")
    for layer, result in zip(layerset, alone):
        np.testing.assert_array_equal(layer.picks, result.picks)
