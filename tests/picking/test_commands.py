"""Undoable edits: each command against its definition, and exact undo/redo of random edits."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from alps_app.errors import ALPSParameterError
from alps_app.picking.commands import (
    AddLayer,
    AddLayers,
    CommandStack,
    DeleteLayer,
    ImportLayers,
    MovePoint,
    RetraceRegion,
    RetraceWithSettings,
    SetLayerParams,
    SmoothLayer,
)
from alps_app.picking.editing import smooth_picks
from alps_app.picking.layers import Layer, LayerSet
from alps_app.picking.tracer import trace_layer, trace_layers
from tests.picking.forked_layer import SPLIT_TRACE, STEM_ROW, forked_reflector

WINDOWS = {"N": 40, "H": 10, "P": 4}


@pytest.fixture
def layerset(small_firn):
    return LayerSet(radargram=small_firn[0])


def seed_on(truth: np.ndarray, layer: int, trace: int) -> tuple[int, int]:
    return trace, int(round(truth[layer, trace]))


def test_add_layer_traces_as_the_tracer_and_undo_removes(layerset, small_firn):
    rg, truth = small_firn
    stack = CommandStack()
    seed = seed_on(truth, 1, 80)
    events = []
    layerset.layer_added.connect(lambda i, k: events.append(("added", i, k)))
    layerset.layer_removed.connect(lambda i: events.append(("removed", i)))
    stack.push(AddLayer(layerset, seed, **WINDOWS))
    direct = trace_layer(rg.data, *seed, **WINDOWS)
    (layer,) = layerset
    np.testing.assert_array_equal(layer.picks, direct.picks)
    np.testing.assert_array_equal(layer.low_confidence, direct.low_confidence)
    assert layer.seeds == [seed] and layer.N == 40
    stack.undo()
    assert len(layerset) == 0
    stack.redo()
    assert layerset.snapshot() == (layer,)
    assert events == [("added", 1, 0), ("removed", 1), ("added", 1, 0)]


def test_add_layers_traces_them_together_in_one_undo_step(layerset, small_firn):
    rg, truth = small_firn
    stack = CommandStack()
    stack.push(AddLayer(layerset, seed_on(truth, 0, 80), **WINDOWS))
    seeds = [seed_on(truth, 1, 80), seed_on(truth, 2, 40)]
    stack.push(AddLayers(layerset, seeds, **WINDOWS, names=["b", "c"]))
    direct = trace_layers(rg.data, seeds, **WINDOWS)
    assert layerset.ids == (1, 2, 3)
    for layer, seed, result in zip(list(layerset)[1:], seeds, direct):
        np.testing.assert_array_equal(layer.picks, result.picks)
        assert layer.seeds == [seed]
    assert [layer.name for layer in layerset][1:] == ["b", "c"]
    assert len({layer.colour for layer in layerset}) == 3
    before = layerset.snapshot()
    stack.undo()
    assert layerset.ids == (1,)
    stack.redo()
    assert layerset.snapshot() == before
    with pytest.raises(ALPSParameterError):
        AddLayers(layerset, seeds, names=["one"])


def test_layer_follows_true_reflector(layerset, small_firn):
    _, truth = small_firn
    AddLayer(layerset, seed_on(truth, 2, 0), mode="global", **WINDOWS).do()
    (layer,) = layerset
    err = np.abs(layer.picks - np.round(truth[2]))
    assert np.mean(err <= 2) >= 0.95


def test_delete_restores_position(layerset, small_firn):
    _, truth = small_firn
    stack = CommandStack()
    for k in range(3):
        stack.push(AddLayer(layerset, seed_on(truth, k, 10), **WINDOWS))
    before = layerset.snapshot()
    middle = layerset.ids[1]
    stack.push(DeleteLayer(layerset, middle))
    assert middle not in layerset and len(layerset) == 2
    stack.undo()
    assert layerset.snapshot() == before


def test_move_point_and_drag_merge(layerset, small_firn):
    _, truth = small_firn
    stack = CommandStack()
    stack.push(AddLayer(layerset, seed_on(truth, 0, 5), **WINDOWS))
    lid = layerset.ids[0]
    original = layerset[lid].picks.copy()
    changes = []
    layerset.layer_changed.connect(lambda ids, a, b: changes.append((ids, a, b)))
    for row in (200, 210, 220):  # one drag: three moves of the same points
        stack.push(MovePoint(layerset, lid, [30, 31], [row, row + 1]))
    assert stack.count == 2
    assert list(layerset[lid].picks[[30, 31]]) == [220, 221]
    assert np.isnan(layerset[lid].confidence[30]) and not layerset[lid].low_confidence[30]
    assert changes[-1] == ((lid,), 30, 31)
    stack.undo()
    np.testing.assert_array_equal(layerset[lid].picks, original)
    stack.push(MovePoint(layerset, lid, 3, 10_000))  # clipped into the data
    assert layerset[lid].picks[3] == layerset.ref.n_samples - 1


def test_move_point_rejects_outside_traces(layerset, small_firn):
    _, truth = small_firn
    AddLayer(layerset, seed_on(truth, 0, 5), **WINDOWS).do()
    with pytest.raises(ALPSParameterError):
        MovePoint(layerset, layerset.ids[0], [layerset.n_traces], [3])


def test_retrace_region_changes_only_region(layerset, small_firn):
    rg, truth = small_firn
    stack = CommandStack()
    stack.push(AddLayer(layerset, seed_on(truth, 1, 0), **WINDOWS))
    lid = layerset.ids[0]
    stack.push(MovePoint(layerset, lid, np.arange(40, 60), 5))  # a bad section
    before = layerset[lid].copy()
    seed = seed_on(truth, 1, 50)
    stack.push(RetraceRegion(layerset, lid, (40, 59), seed))
    after = layerset[lid]
    np.testing.assert_array_equal(after.picks[:40], before.picks[:40])
    np.testing.assert_array_equal(after.picks[60:], before.picks[60:])
    assert np.abs(after.picks[40:60] - truth[1, 40:60]).max() <= 3  # back on the reflector
    assert after.seeds[-1] == seed
    stack.undo()
    assert layerset[lid] == before


def test_retrace_region_must_contain_seed(layerset, small_firn):
    _, truth = small_firn
    AddLayer(layerset, seed_on(truth, 1, 0), **WINDOWS).do()
    with pytest.raises(ALPSParameterError):
        RetraceRegion(layerset, layerset.ids[0], (10, 20), (30, 100))


def test_smooth_layer_matches_smooth_picks(layerset, small_firn):
    _, truth = small_firn
    stack = CommandStack()
    stack.push(AddLayer(layerset, seed_on(truth, 3, 0), **WINDOWS))
    lid = layerset.ids[0]
    stack.push(MovePoint(layerset, lid, 70, 5))
    before = layerset[lid].copy()
    stack.push(SmoothLayer(layerset, lid))
    np.testing.assert_array_equal(layerset[lid].picks, smooth_picks(before.picks, 10))
    stack.undo()
    assert layerset[lid] == before


def test_set_params_validates_and_undoes(layerset, small_firn):
    _, truth = small_firn
    stack = CommandStack()
    stack.push(AddLayer(layerset, seed_on(truth, 0, 0), **WINDOWS))
    lid = layerset.ids[0]
    before = layerset[lid].copy()
    stack.push(SetLayerParams(layerset, lid, name="IRH A", colour=(1, 0, 0), N=60, notes="x"))
    layer = layerset[lid]
    assert (layer.name, layer.colour, layer.N, layer.notes) == ("IRH A", (1.0, 0.0, 0.0), 60, "x")
    stack.undo()
    assert layerset[lid] == before
    for bad in ({"N": 7}, {"colour": (2, 0, 0)}, {"mode": "greedy"}, {"picks": []}):
        with pytest.raises(ALPSParameterError):
            SetLayerParams(layerset, lid, **bad)


def test_import_layers_renumbers_clashing_ids(layerset, small_firn):
    _, truth = small_firn
    stack = CommandStack()
    stack.push(AddLayer(layerset, seed_on(truth, 0, 0), **WINDOWS))
    incoming = [Layer(id=1, picks=np.full(layerset.n_traces, 50), name="imported")]
    stack.push(ImportLayers(layerset, incoming))
    assert layerset.ids == (1, 2) and layerset[2].name == "imported"
    stack.undo()
    assert layerset.ids == (1,)
    wrong = [incoming[0], Layer(id=7, picks=np.zeros(layerset.n_traces + 1))]
    with pytest.raises(ALPSParameterError):
        stack.push(ImportLayers(layerset, wrong))
    assert layerset.ids == (1,) and stack.count == 2


def test_stack_clean_state_index_and_limit(layerset, small_firn):
    _, truth = small_firn
    stack = CommandStack(limit=2)
    cleans = []
    stack.clean_changed.connect(cleans.append)
    assert stack.is_clean() and not stack.modified
    stack.push(AddLayer(layerset, seed_on(truth, 0, 0), **WINDOWS))
    assert stack.modified and stack.undo_text().startswith("Add")
    stack.set_clean()
    lid = layerset.ids[0]
    stack.push(MovePoint(layerset, lid, 5, 100))
    stack.push(MovePoint(layerset, lid, 5, 101))  # merges: the top is not the clean state
    stack.undo()
    assert stack.is_clean()
    stack.redo()
    stack.push(SetLayerParams(layerset, lid, name="a"))
    stack.push(SetLayerParams(layerset, lid, name="b"))
    assert stack.count == 2 and stack.index == 2  # limit drops the oldest commands
    while stack.can_undo():
        stack.undo()
    assert stack.modified  # the saved state was dropped: it can never be clean again
    assert cleans[:3] == [False, True, False]


def test_push_of_failing_command_records_nothing(layerset):
    stack = CommandStack()
    with pytest.raises(ALPSParameterError):
        stack.push(AddLayer(layerset, (0, 10**6), **WINDOWS))
    assert stack.count == 0 and len(layerset) == 0


edits = st.lists(
    st.tuples(
        st.sampled_from(["add", "delete", "move", "drag", "retrace", "smooth", "params", "import"]),
        st.integers(0, 10**6),
        st.integers(0, 10**6),
        st.integers(0, 10**6),
    ),
    min_size=1,
    max_size=12,
)


def make_command(layerset: LayerSet, truth: np.ndarray, edit) -> object | None:
    kind, a, b, c = edit
    n = layerset.n_traces
    if kind == "add":
        return AddLayer(layerset, seed_on(truth, a % truth.shape[0], b % n), **WINDOWS)
    if kind == "import":
        return ImportLayers(layerset, [Layer(id=1, picks=np.full(n, a % 500), name="imp")])
    if not len(layerset):
        return None
    lid = layerset.ids[a % len(layerset)]
    if kind == "delete":
        return DeleteLayer(layerset, lid)
    if kind == "move":
        return MovePoint(layerset, lid, b % n, c % 512)
    if kind == "drag":
        t0 = b % (n - 5)
        return MovePoint(layerset, lid, np.arange(t0, t0 + 5), c % 512)
    if kind == "retrace":
        t0, t1 = sorted((b % n, c % n))
        seed = ((t0 + t1) // 2, int(round(truth[a % truth.shape[0], (t0 + t1) // 2])))
        return RetraceRegion(layerset, lid, (t0, t1), seed)
    if kind == "smooth":
        return SmoothLayer(layerset, lid)
    return SetLayerParams(layerset, lid, name=f"n{b}", visible=bool(c % 2), H=2 * (1 + c % 8))


@settings(max_examples=25, deadline=None)
@given(edits)
def test_random_edits_undo_and_redo_exactly(small_firn, sequence):
    rg, truth = small_firn
    layerset = LayerSet(radargram=rg)
    stack = CommandStack()
    states = [layerset.snapshot()]
    for edit in sequence:
        command = make_command(layerset, truth, edit)
        if command is None:
            continue
        stack.push(command)
        if isinstance(command, MovePoint):  # continue the drag: merges into one undo step
            count = stack.count
            stack.push(MovePoint(layerset, command.layer_id, command.traces, edit[3] % 97))
            assert stack.count == count
        states[stack.index :] = [layerset.snapshot()]
    assert len(states) == stack.index + 1
    while stack.can_undo():
        stack.undo()
        assert layerset.snapshot() == states[stack.index]
    assert layerset.snapshot() == states[0] == ()
    while stack.can_redo():
        stack.redo()
        assert layerset.snapshot() == states[stack.index]
    assert layerset.snapshot() == states[-1]


def test_retrace_with_settings_is_one_undoable_step(small_firn):
    """A layer traced with a too small shift window loses a sloping layer; retraced with a
    larger H it follows it; undo restores both the settings and the picks."""
    rg, rows = small_firn
    layerset = LayerSet(radargram=rg)
    stack = CommandStack()
    seed_row = int(round(rows[0, 80]))
    stack.push(AddLayer(layerset, (80, seed_row), N=60, H=2, P=4, mode="alps"))
    layer_id = layerset.ids[-1]
    before = layerset[layer_id].picks.copy()
    stack.push(RetraceWithSettings(layerset, layer_id, H=12, mode="global"))
    layer = layerset[layer_id]
    assert (layer.H, layer.mode) == (12, "global")
    direct = trace_layer(rg.data, 80, seed_row, 60, 12, 4, mode="global")
    np.testing.assert_array_equal(layer.picks, direct.picks)
    assert not np.array_equal(layer.picks, before)
    stack.undo()
    layer = layerset[layer_id]
    assert (layer.H, layer.mode) == (2, "alps")
    np.testing.assert_array_equal(layer.picks, before)
    stack.redo()
    np.testing.assert_array_equal(layerset[layer_id].picks, direct.picks)
    with pytest.raises(ALPSParameterError):
        RetraceWithSettings(layerset, layer_id, name="x")


@pytest.mark.parametrize("mode", ["global", "alps"])
def test_retrace_with_settings_keeps_every_seed_of_the_layer(mode):
    """A layer seeded on the stem of a fork and fixed onto one branch by a region retrace keeps
    that branch when retraced with new settings: the retrace goes through both seeds, where
    a retrace from the first seed alone takes the other branch; undo restores exactly."""
    rg, upper, lower = forked_reflector()
    new = {"H": 12}
    alone = trace_layer(rg.data, 30, STEM_ROW, N=40, P=4, mode=mode, **new).picks
    took_lower = abs(alone[200] - lower[200]) < abs(alone[200] - upper[200])
    branch = upper if took_lower else lower  # the branch the first seed alone does not take
    layerset, stack = LayerSet(radargram=rg), CommandStack()
    stack.push(AddLayer(layerset, (30, STEM_ROW), N=40, H=8, P=4, mode=mode))
    layer_id = layerset.ids[-1]
    fix = (175, int(round(branch[175])))
    stack.push(RetraceRegion(layerset, layer_id, (SPLIT_TRACE, 299), fix))
    assert layerset[layer_id].seeds == [(30, STEM_ROW), fix]
    before, steps = layerset.snapshot(), stack.count

    stack.push(RetraceWithSettings(layerset, layer_id, **new))
    layer = layerset[layer_id]
    assert layer.H == 12 and stack.count == steps + 1
    for t, row in layer.seeds:
        assert abs(layer.picks[t] - row) <= 2, "every seed is on the retraced layer (P/2)"
    assert np.mean(np.abs(layer.picks[:145] - STEM_ROW) <= 2) >= 0.95
    assert np.mean(np.abs(layer.picks[160:] - branch[160:]) <= 2) >= 0.95
    assert np.mean(np.abs(alone[160:] - branch[160:]) <= 2) == 0, "the second seed matters"
    retraced = layerset.snapshot()
    stack.undo()
    assert layerset.snapshot() == before, "undo restores the picks, flags and settings exactly"
    stack.redo()
    assert layerset.snapshot() == retraced


def test_retrace_with_settings_that_cannot_reach_a_seed_changes_nothing():
    """Seeds further apart than the new H/2 rows per trace allow are refused (typed error),
    and neither the settings nor the picks change."""
    rg, upper, _ = forked_reflector()
    layerset, stack = LayerSet(radargram=rg), CommandStack()
    stack.push(AddLayer(layerset, (30, STEM_ROW), N=40, H=8, P=4))
    layer_id = layerset.ids[-1]
    stack.push(RetraceRegion(layerset, layer_id, (170, 180), (175, int(round(upper[175])))))
    before = layerset.snapshot()
    layerset.set_attributes(layer_id, seeds=[*layerset[layer_id].seeds, (176, 40)])
    moved = layerset.snapshot()
    with pytest.raises(ALPSParameterError, match="H/2"):
        stack.push(RetraceWithSettings(layerset, layer_id, H=4))
    assert layerset.snapshot() == moved and moved != before
