""" "Retrace all layers together" (:class:`~alps_app.picking.commands.RetraceAllLayers`): the
``global`` layers of a file added one click at a time, retraced jointly with their seeds and
pins, against the truth of a hard synthetic radargram; undo restores every pick exactly.

On ``synthetic_close_firn(512, 1000, seed=19)`` its 14 layers clicked one at a time from the top
leave 2 resolvable layers following a neighbour and 96.0 % of the traces within 2 samples (a
click retraces only the layers next to it and those the stack shows off their place, see
``test_click_joint``); retraced together, none and 99.7 %.
"""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.picking.commands import AddLayer, CommandStack, RetraceAllLayers, RetraceRegion
from alps_app.picking.layers import LayerSet
from alps_app.progress import Cancelled, Task
from alps_app.synthetic import synthetic_close_firn
from tests.picking.test_click_joint import figures


@pytest.fixture(scope="module")
def clicked():
    rg, truth = synthetic_close_firn(512, 1000, seed=19)
    layerset, stack = LayerSet(radargram=rg), CommandStack()
    for k in range(truth.n_layers):
        stack.push(AddLayer(layerset, truth.visible_seed(k, rg.n_traces // 2), mode="global"))
    return truth, layerset, stack


def _picks(layerset: LayerSet) -> np.ndarray:
    return np.array([layer.picks for layer in layerset])


@pytest.mark.slow
def test_retracing_together_fixes_the_layer_that_followed_a_neighbour(clicked):
    truth, layerset, stack = clicked
    before = layerset.snapshot()
    within_click, following_click = figures(_picks(layerset), truth)
    assert following_click >= 1, "one click at a time leaves a layer on a neighbour"
    steps, progress = stack.count, []
    command = RetraceAllLayers(layerset)
    command.trace(Task(lambda f, _m: progress.append(f)))
    stack.push(command)
    within, following = figures(_picks(layerset), truth)
    assert following == 0
    assert within >= 0.95 and within > within_click
    assert progress == sorted(progress) and progress[-1] >= 0.5
    assert stack.count == steps + 1 and stack.undo_text() == "Retrace 14 layers together"
    for old, layer in zip(before, layerset):
        assert layer.seeds == old.seeds and layer.N == old.N
    retraced = layerset.snapshot()
    stack.undo()
    assert layerset.snapshot() == before, "undo restores every pick, confidence and flag"
    stack.redo()
    assert layerset.snapshot() == retraced
    stack.undo()


def test_pins_are_kept_and_alps_layers_left_alone():
    rg, truth = synthetic_close_firn(512, 400, seed=0)
    layerset, stack = LayerSet(radargram=rg), CommandStack()
    seeds = [truth.visible_seed(k, 200) for k in range(3)]
    for seed in seeds[:2]:
        stack.push(AddLayer(layerset, seed, mode="global"))
    stack.push(AddLayer(layerset, seeds[2], mode="alps"))
    first, _, alps = layerset.ids
    pin = (350, int(round(truth.peak_rows[0, 350])))
    stack.push(RetraceRegion(layerset, first, (300, 399), pin))
    alps_before = layerset[alps].copy()
    command = RetraceAllLayers(layerset)
    assert command.layer_ids == [first, layerset.ids[1]]
    stack.push(command)
    layer = layerset[first]
    assert layer.seeds == [seeds[0], pin]
    assert abs(layer.picks[pin[0]] - pin[1]) <= 2, "the region retrace's seed is pinned"
    assert layerset[alps] == alps_before


def test_cancel_and_nothing_to_retrace():
    rg, truth = synthetic_close_firn(512, 200, seed=0)
    layerset = LayerSet(radargram=rg)
    with pytest.raises(ALPSParameterError, match="no global layer"):
        RetraceAllLayers(layerset)
    AddLayer(layerset, truth.visible_seed(0, 100)).do()
    AddLayer(layerset, truth.visible_seed(1, 100)).do()
    before = layerset.snapshot()
    task = Task()
    task.cancel()
    command = RetraceAllLayers(layerset)
    with pytest.raises(Cancelled):
        command.trace(task)
    assert layerset.snapshot() == before and command.results is None
