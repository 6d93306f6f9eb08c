"""HDF5 session files and the autosave/recovery store."""

from __future__ import annotations

import dataclasses

import h5py
import numpy as np
import pytest

from alps_app.errors import ALPSFormatError
from alps_app.picking.commands import AddLayer, CommandStack, MovePoint, SetLayerParams
from alps_app.picking.layers import LayerSet, TransectLink, data_hash
from alps_app.picking.session import RecoveryStore, load_session, save_session


@pytest.fixture
def picked(small_firn) -> LayerSet:
    rg, truth = small_firn
    ls = LayerSet(radargram=rg, link=TransectLink("prev.DZT", "abc", {1: 4, 2: 7}))
    stack = CommandStack()
    for k in (0, 2):
        stack.push(AddLayer(ls, (10, int(round(truth[k, 10]))), N=40, H=10, P=4))
    stack.push(SetLayerParams(ls, 2, notes="check near trace 90", colour=(0.1, 0.2, 0.3)))
    stack.push(MovePoint(ls, 1, [3, 4], [100, 101]))
    return ls


def test_session_round_trip_without_data(tmp_path, picked):
    path = save_session(tmp_path / "s.h5", picked)
    back = load_session(path)
    assert back.snapshot() == picked.snapshot()
    assert back.uid == picked.uid and back.link == picked.link
    assert back.radargram is None
    ref, orig = back.ref, picked.ref
    assert (ref.n_traces, ref.n_samples, ref.content_hash) == (
        orig.n_traces, orig.n_samples, data_hash(picked.radargram.data)
    )  # fmt: skip
    assert ref.history == orig.history and ref.sample_interval_ns == orig.sample_interval_ns
    np.testing.assert_array_equal(ref.lat, orig.lat)
    with h5py.File(path) as h5:
        assert h5.attrs["version"] == 1 and list(h5["layers"].attrs["order"]) == [1, 2]
    assert [layer.edited for layer in back] == [True, False], "the moved layer keeps its mark"


def test_a_session_written_before_the_edited_mark_reads_unedited(tmp_path, picked, monkeypatch):
    path = save_session(tmp_path / "s.h5", picked)
    with h5py.File(path, "r+") as h5:
        del h5["layers/1"].attrs["edited"]
    monkeypatch.setenv("ALPS_TRUSTED_HDF5", str(path))  # changed on purpose: no seal check
    assert [layer.edited for layer in load_session(path)] == [False, False]


def test_session_with_data_restores_the_radargram(tmp_path, picked):
    back = load_session(save_session(tmp_path / "s.h5", picked, include_data=True))
    np.testing.assert_array_equal(back.radargram.data, picked.radargram.data)
    assert back.snapshot() == picked.snapshot()


def test_malformed_sessions_raise_format_errors(tmp_path, picked):
    not_h5 = tmp_path / "bad.h5"
    not_h5.write_bytes(b"not hdf5 at all")
    other = tmp_path / "other.h5"
    with h5py.File(other, "w") as h5:
        h5.attrs["format"] = "something else"
    broken = save_session(tmp_path / "broken.h5", picked)
    with h5py.File(broken, "a") as h5:
        del h5["layers"]["1"]["picks"]
    newer = save_session(tmp_path / "newer.h5", picked)
    with h5py.File(newer, "a") as h5:
        h5.attrs["version"] = 99
    for path in (tmp_path / "missing.h5", not_h5, other, broken, newer):
        with pytest.raises(ALPSFormatError, match=path.name):
            load_session(path)


def test_recovery_store_cycle(tmp_path, picked, small_firn):
    store = RecoveryStore(tmp_path / "recovery")
    assert store.entries() == []
    other = LayerSet(radargram=dataclasses.replace(small_firn[0], sources=("other.DZT",)))
    store.save(other)
    store.save(picked)  # saved later: listed first
    (tmp_path / "recovery" / f"junk{'.alps-recovery.h5'}").write_bytes(b"crash mid-write")
    entries = store.entries()
    assert [e.uid for e in entries] == [picked.uid, other.uid]
    assert entries[0].n_layers == 2
    assert store.load(entries[0]).snapshot() == picked.snapshot()
    store.discard(picked.uid)
    assert [e.uid for e in store.entries()] == [other.uid]
    store.discard_all()
    assert store.entries() == []
    assert [p.name for p in (tmp_path / "recovery").iterdir()] == ["junk.alps-recovery.h5"]
