"""Propagation through a transect (ALPS' Next File) and accuracy on the sample transect."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.io import read_radargram
from alps_app.picking.commands import AddLayer, SmoothLayer
from alps_app.picking.layers import Layer, LayerSet, RadargramRef
from alps_app.picking.propagation import (
    PropagationCancelled,
    continuation_row,
    next_file_row,
    propagate_layerset,
    propagate_transect,
)
from alps_app.picking.tracer import trace_layers
from alps_app.processing import crop_time, envelope
from alps_app.progress import Task
from alps_app.sample_truth import read_truth, read_truth_layers, sample_files


@pytest.fixture(scope="module")
def transect(small_transect):
    files, truths = small_transect
    return [envelope(f) for f in files], [t.rows for t in truths]


def test_continuation_row_uses_last_valid_pick():
    assert continuation_row(Layer(id=1, picks=[5, 6, 7])) == 7
    assert continuation_row(Layer(id=1, picks=[5, 9, -1, -1])) == 9
    assert continuation_row(Layer(id=1, picks=[-1, -1])) is None


def test_propagate_layerset_seeds_first_trace_with_own_parameters(transect):
    files, truths = transect
    first = LayerSet(radargram=files[0])
    AddLayer(first, (0, int(round(truths[0][0, 0]))), N=60, H=8, P=4, name="a").do()
    AddLayer(first, (0, int(round(truths[0][3, 0]))), N=100, H=12, P=6, mode="global").do()
    first.insert(Layer(id=9, picks=np.full(first.n_traces, -1)))  # nothing to propagate
    nxt = propagate_layerset(first, files[1])
    assert nxt.ids == (1, 2)
    assert nxt.link.previous_uid == first.uid and nxt.link.layer_map == {1: 1, 2: 2}
    layers = list(first)[:2]
    rows = [continuation_row(old) for old in layers]
    # the layers of the file are traced together, each with its own parameters
    direct = trace_layers(
        files[1].data,
        [(0, row) for row in rows],
        N=[old.N for old in layers],
        H=[old.H for old in layers],
        P=[old.P for old in layers],
        mode=[old.mode for old in layers],
    )
    for old, new, row, result in zip(layers, nxt, rows, direct):
        assert new.seeds == [(0, row)]
        assert (new.N, new.H, new.P, new.mode, new.name) == (
            old.N,
            old.H,
            old.P,
            old.mode,
            old.name,
        )
        np.testing.assert_array_equal(new.picks, result.picks)


def test_a_layer_edited_by_hand_is_traced_afresh_in_the_next_file(transect):
    files, truths = transect
    first = LayerSet(radargram=files[0])
    AddLayer(first, (0, int(round(truths[0][0, 0]))), N=60, H=8, P=4).do()
    SmoothLayer(first, 1).do()
    assert first[1].edited
    assert not propagate_layerset(first, files[1])[1].edited, "its picks there are the tracer's"


def test_seed_row_is_clipped_into_the_next_file(transect):
    files, _ = transect
    first = LayerSet(radargram=files[0])
    first.insert(Layer(id=1, picks=np.full(first.n_traces, 5000)))
    (layer,) = propagate_layerset(first, files[1])
    assert layer.seeds == [(0, files[1].n_samples - 1)]
    assert layer.picks.max() < files[1].n_samples


@pytest.mark.parametrize("mode", ["alps", "global"])
def test_continuation_keeps_two_way_time_when_the_next_file_is_cropped(transect, mode):
    # Per-file time-zero correction crops each file by its own number of rows; the reflector
    # is continuous in two-way time (the row index alone would seed the next file off it).
    files, truths = transect
    first = LayerSet(radargram=files[0])
    AddLayer(first, (0, int(round(truths[0][2, 0]))), N=60, H=8, P=4, mode=mode).do()
    cut = 7
    cropped = crop_time(files[1], start_row=cut)
    (uncut,) = propagate_layerset(first, files[1])
    (layer,) = propagate_layerset(first, cropped)
    assert layer.seeds == [(0, uncut.seeds[0][1] - cut)]
    np.testing.assert_array_equal(cropped.twtt_ns(layer.picks), files[1].twtt_ns(uncut.picks))


def test_propagate_transect_progress_cancel_and_paths(transect, tmp_path):
    files, truths = transect
    first = LayerSet(radargram=files[0])
    AddLayer(first, (0, int(round(truths[0][0, 0]))), N=60, H=8, P=4).do()
    calls = []
    out = propagate_transect(first, files[1:], task=Task(lambda f, _msg: calls.append(f)))
    assert calls == [0.5, 1.0] and len(out) == 2
    assert out[1].link.previous_uid == out[0].uid
    assert out[0].radargram is files[1]
    light = propagate_transect(first, files[1:], keep_radargrams=False)
    assert [ls.radargram for ls in light] == [None, None]
    assert [ls.snapshot() for ls in light] == [ls.snapshot() for ls in out]
    with pytest.raises(PropagationCancelled):
        cancelled = Task()
        cancelled.cancel()
        propagate_transect(first, files[1:], task=cancelled)
    with pytest.raises(ALPSParameterError):
        propagate_transect(LayerSet(radargram=files[0]), files[1:])
    loaded = propagate_transect(first, ["f2", "f3"], loader=lambda p: files[1 + int(p.name[1]) - 2])
    assert [ls.snapshot() for ls in loaded] == [ls.snapshot() for ls in out]


def test_layers_continue_across_file_boundaries(transect):
    files, truths = transect
    first = LayerSet(radargram=files[0])
    AddLayer(first, (0, int(round(truths[0][0, 0]))), N=60, H=8, P=4).do()
    sets = [first, *propagate_transect(first, files[1:])]
    for a, b in zip(sets, sets[1:]):
        (la,), (lb,) = list(a), list(b)
        assert abs(lb.picks[0] - la.picks[-1]) <= la.H // 2 + la.P // 2


# --- the bundled sample transect ---------------------------------------------------------------
@pytest.fixture(scope="module")
def sample_run():
    """Every layer of the sample transect seeded on its true row at trace 500 of file 1 and
    propagated through the three files: with the GUI defaults (raw data, N/H/P 200/20/4, the
    default mode) as ``"global"``, and ``alps`` on the envelope, the original program's best
    case."""
    paths = sample_files()
    layers = [(layer.id, layer.resolvable) for layer in read_truth_layers()]
    raw = [read_radargram(p) for p in paths]
    truths = [read_truth(p).rows for p in paths]
    picks = {}
    for mode, files in (("alps", [envelope(f) for f in raw]), ("global", raw)):
        first = LayerSet(radargram=files[0])
        for lid, _ in layers:
            seed = (500, int(truths[0][lid][500]))
            (AddLayer(first, seed, mode="alps") if mode == "alps" else AddLayer(first, seed)).do()
        sets = [first, *propagate_transect(first, files[1:])]
        picks[mode] = {lid: [ls[k + 1].picks for ls in sets] for k, (lid, _) in enumerate(layers)}
    return layers, truths, picks


@pytest.mark.slow
def test_default_mode_follows_every_resolvable_layer_on_every_file(sample_run):
    layers, truths, picks = sample_run
    report = {}
    for lid, resolvable in layers:
        for f, truth in enumerate(truths):
            if resolvable:
                report[lid, f + 1] = np.mean(np.abs(picks["global"][lid][f] - truth[lid]) <= 2)
    assert min(report.values()) >= 0.95, report


@pytest.mark.slow
def test_no_layer_jumps_to_a_neighbour(sample_run):
    layers, truths, picks = sample_run
    for f, truth in enumerate(truths):
        all_rows = np.array([truth[lid] for lid, _ in layers])
        for k, (lid, resolvable) in enumerate(layers):
            if not resolvable:
                continue
            p = picks["global"][lid][f]
            own = np.abs(p - truth[lid])
            others = np.abs(np.delete(all_rows, k, axis=0) - p).min(axis=0)
            assert not np.any(others < own), f"layer {lid} jumps to a neighbour in file {f + 1}"


@pytest.mark.slow
def test_alps_mode_follows_the_clean_shallow_layers(sample_run):
    layers, truths, picks = sample_run
    for lid in (1, 2):
        p, truth = np.concatenate(picks["alps"][lid]), np.concatenate([t[lid] for t in truths])
        assert np.mean(np.abs(p - truth) <= 2) >= 0.95


def test_without_a_time_axis_the_full_trace_index_is_kept(transect):
    files, _ = transect
    imported = RadargramRef(source="old_layers.mat", n_traces=10, first_sample=1)
    assert files[1].first_sample == 0
    assert next_file_row(40, imported, files[1]) == 41  # same 1-based ALPS index, 42
    assert next_file_row(-5, imported, files[1]) == 0
