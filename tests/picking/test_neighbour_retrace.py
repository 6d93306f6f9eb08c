"""The neighbours of a clicked layer retraced with it in their stack
(:mod:`alps_app.picking.neighbour_retrace`), and the mark of layers edited by hand that keeps
them out of it (:attr:`~alps_app.picking.layers.Layer.edited`).

The case: ``synthetic_close_firn(seed=6)`` (one of the held-out radargrams of
``benchmarks/accuracy_tracer.py``) clicked from the top at their visible seeds near trace 1000.
Layer 4 (from 0), clicked before layer 5 is picked, is on its own reflector on only half of the
file; the click on layer 5 retraces it back onto it, and, since that moved it, layer 3 above.
"""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.picking.commands import (
    AddLayer,
    CommandStack,
    MovePoint,
    RetraceAllLayers,
    RetraceRegion,
    SmoothLayer,
)
from alps_app.picking.layers import Layer, LayerSet
from alps_app.picking.neighbour_retrace import (
    MOVE_ROWS,
    MOVE_TRACES,
    SAT_ON_ROWS,
    _sat_on,
    moved,
    moved_traces,
    retraceable,
)
from alps_app.synthetic import synthetic_close_firn


def on_own(picks: np.ndarray, truth_rows: np.ndarray) -> float:
    """Fraction of traces within 2 samples of the layer's own reflector."""
    return float(np.mean((picks >= 0) & (np.abs(picks - truth_rows) <= 2)))


def copy_of(layerset: LayerSet) -> LayerSet:
    """A layer set of copies of ``layerset``'s layers, on the same radargram."""
    return LayerSet(
        layerset.ref,
        radargram=layerset.radargram,
        layers=[layer.copy() for layer in layerset],
    )


@pytest.fixture(scope="module")
def first_five():
    """Layers 0-4 of seed 6 clicked one at a time, and what layer 5's click needs."""
    rg, truth = synthetic_close_firn(seed=6)
    seeds = [truth.visible_seed(k, rg.n_traces // 2) for k in range(6)]
    layerset = LayerSet(radargram=rg)
    for seed in seeds[:5]:
        AddLayer(layerset, seed).do()
    return rg, truth, seeds, layerset


def test_the_click_on_a_reflector_moves_the_layer_that_followed_it_back(first_five):
    _, truth, seeds, layerset = first_five
    layerset = copy_of(layerset)
    fourth = list(layerset)[4]
    assert on_own(fourth.picks, truth.peak_rows[4]) < 0.6, "layer 4 should start half off"
    before = [layer.copy() for layer in layerset]
    stack = CommandStack()
    click = AddLayer(layerset, seeds[5])
    stack.push(click)
    walked = [layer.id for layer in click.retraced][:2]
    assert walked == [fourth.id, list(layerset)[3].id], "moved, so the walk went on above it"
    assert on_own(layerset[fourth.id].picks, truth.peak_rows[4]) > 0.95
    assert on_own(layerset[click.layer.id].picks, truth.peak_rows[5]) > 0.95
    assert not layerset[fourth.id].edited
    stack.undo()
    assert list(layerset) == before


@pytest.mark.parametrize(
    "edit",
    [
        lambda ls, layer: MovePoint(ls, layer.id, 10, int(layer.picks[10]) + 1),
        lambda ls, layer: SmoothLayer(ls, layer.id),
        lambda ls, layer: RetraceRegion(ls, layer.id, (900, 1100), layer.seeds[0]),
    ],
    ids=["moved point", "smoothed", "region retraced"],
)
def test_a_layer_edited_by_hand_is_never_retraced_by_a_click(first_five, edit):
    _, _, seeds, layerset = first_five
    layerset = copy_of(layerset)
    fourth = list(layerset)[4]
    stack = CommandStack()
    stack.push(edit(layerset, fourth))
    assert layerset[fourth.id].edited
    kept = layerset[fourth.id].copy()
    click = AddLayer(layerset, seeds[5])
    stack.push(click)
    assert click.retraced == []
    assert layerset[fourth.id] == kept
    stack.undo()
    stack.undo()
    assert not layerset[fourth.id].edited, "undo of the edit takes its mark back"


def test_a_layer_changed_while_the_click_is_traced_keeps_the_users_version(first_five):
    _, _, seeds, layerset = first_five
    layerset = copy_of(layerset)
    fourth = list(layerset)[4]
    click = AddLayer(layerset, seeds[5])
    click.trace()  # as the window's worker does, before the command lands
    MovePoint(layerset, fourth.id, 10, int(fourth.picks[10]) + 1).do()
    kept = layerset[fourth.id].copy()
    click.do()
    assert fourth.id not in [layer.id for layer in click.retraced]
    assert layerset[fourth.id] == kept


def test_retracing_all_layers_together_clears_the_mark_and_undo_restores_it(first_five):
    _, _, _, layerset = first_five
    layerset = copy_of(layerset)
    first = list(layerset)[0]
    stack = CommandStack()
    stack.push(SmoothLayer(layerset, first.id))
    stack.push(RetraceAllLayers(layerset))
    assert not any(layer.edited for layer in layerset)
    stack.undo()
    assert layerset[first.id].edited


def test_moved_counts_the_traces_left_by_more_than_the_move_rows():
    old = np.full(100, 50)
    near = old + MOVE_ROWS  # every pick within the move rows: not a move
    assert not moved(moved_traces(old, near))
    far = old.copy()
    far[: MOVE_TRACES - 1] += MOVE_ROWS + 1
    assert not moved(moved_traces(old, far))
    far[MOVE_TRACES - 1] += MOVE_ROWS + 1
    assert moved(moved_traces(old, far))
    untraced = old.copy()
    untraced[:MOVE_TRACES] = -1
    assert moved(moved_traces(old, untraced))


def test_only_unedited_global_layers_with_one_seed_are_retraceable():
    layer = Layer(id=1, picks=np.zeros(10), mode="global", seeds=[(5, 0)])
    assert retraceable(layer)
    assert not retraceable(layer.copy(edited=True))
    assert not retraceable(layer.copy(mode="alps"))
    assert not retraceable(layer.copy(seeds=[(5, 0), (7, 1)]))
    assert retraceable(layer.copy(seeds=[(5, 0), (5, 1)])), "a trace seeded twice keeps one"


def test_a_layer_sat_on_its_neighbour_where_half_the_moved_traces_were_on_its_crest():
    n = 100
    other = np.full(n, 80)
    old = np.full(n, 60)
    old[:20] = other[:20] + SAT_ON_ROWS  # on the other's crest over 20 traces
    new = old.copy()
    new[:60] = 60 - MOVE_ROWS - 5  # the retrace moves the first 60 traces
    left = moved_traces(old, new)
    assert not _sat_on(old, other, left), "20 of the 60 moved traces: less than half"
    old[20:30] = other[20:30] - SAT_ON_ROWS
    assert _sat_on(old, other, left), "30 of 60: half"
    assert not _sat_on(old, np.full(n, -1), left), "an untraced neighbour has no crest"


def test_a_layer_traced_alone_is_flagged_where_the_layers_picked_since_leave_it():
    """``synthetic_close_firn(seed=10)``: its top layer, clicked first and traced alone, stays
    flat across a steep section where the stack dives about 100 rows, at full confidence and
    almost unflagged; from the third layer on the stack shows it left its place."""
    rg, truth = synthetic_close_firn(seed=10)
    layerset, stack = LayerSet(radargram=rg), CommandStack()
    for k in range(2):
        stack.push(AddLayer(layerset, truth.visible_seed(k, rg.n_traces // 2)))
    top = list(layerset)[0]
    wrong = np.abs(top.picks - truth.peak_rows[0]) > 4
    assert wrong.sum() > 400 and np.mean(top.low_confidence[wrong]) < 0.2
    before = top.copy()
    click = AddLayer(layerset, truth.visible_seed(2, rg.n_traces // 2))
    stack.push(click)
    assert top.id in [layer.id for layer in click.reflagged]
    flagged = layerset[top.id]
    np.testing.assert_array_equal(flagged.picks, before.picks)
    assert np.mean(flagged.low_confidence[wrong]) > 0.95
    right = np.flatnonzero(
        flagged.low_confidence & (np.abs(flagged.picks - truth.peak_rows[0]) <= 2)
    )
    first, last = np.flatnonzero(wrong)[[0, -1]]
    assert np.all((first <= right) & (right <= last)), "only the stretch it left is flagged"
    stack.undo()
    assert layerset[top.id] == before


def test_the_layers_a_stack_shows_off_their_place_are_put_back_on_their_reflectors():
    """``synthetic_close_firn(seed=13)``: its two top layers, clicked first, follow the layer
    below them over a third to a half of the file; the walk beside the third click does not
    move the second back (its own flags do not prefer the move). The stack flags them off
    their place, and the third and fourth clicks put both back, name them, and undo exactly."""
    rg, truth = synthetic_close_firn(seed=13)
    layerset, stack = LayerSet(radargram=rg), CommandStack()
    for k in range(2):
        stack.push(AddLayer(layerset, truth.visible_seed(k, rg.n_traces // 2)))
    top = [layer.copy() for layer in layerset]
    for k, layer in enumerate(top):
        assert on_own(layer.picks, truth.peak_rows[k]) < 0.7, layer.name
    states, put_back = [], set()
    for k in (2, 3):
        states.append(list(copy_of(layerset)))
        click = AddLayer(layerset, truth.visible_seed(k, rg.n_traces // 2))
        stack.push(click)
        put_back |= {layer.id for layer in click.retraced}
    for k, layer in enumerate(top):
        assert on_own(layerset[layer.id].picks, truth.peak_rows[k]) > 0.99, layer.name
    assert {layer.id for layer in top} <= put_back, "named in the status line"
    for state in reversed(states):
        stack.undo()
        assert list(layerset) == state
