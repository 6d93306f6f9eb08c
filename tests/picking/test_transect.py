"""The Qt-free transect model: Next File, propagation, processing, sessions and recovery,
headless on a writable copy of the sample transect (real DZT/DZG files)."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from alps_app.cli import main
from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io import read_radargram
from alps_app.picking import transect as transect_module
from alps_app.picking.autosave import AutosavePolicy
from alps_app.picking.commands import AddLayer, DeleteLayer, MovePoint
from alps_app.picking.propagation import PropagationCancelled, propagate_layerset
from alps_app.picking.session import RecoveryStore, load_session
from alps_app.picking.transect import (
    NewerSessionError,
    Transect,
    next_in_folder,
    session_path,
)
from alps_app.processing import apply_recipe, load_recipe
from alps_app.progress import Task
from alps_app.sample_truth import read_truth

SEED_TRACE = 0
LAYERS = (1, 2)
"""Layers L01 and L02 of the sample: resolvable, well apart."""


def seed(transect: Transect, layer_id: int, trace: int = SEED_TRACE) -> int:
    """Add the truth layer ``layer_id`` of the current file from its true row at ``trace``."""
    truth = read_truth(transect.state.path).rows[layer_id]
    command = AddLayer(transect.layerset, (trace, int(truth[trace])), N=100, H=10, P=4)
    transect.push(command)
    return command.layer.id


def test_session_path_is_one_policy(files, tmp_path):
    assert session_path(files[0]) == files[0].with_name("transect_001_layers.h5")
    assert session_path(files[0], tmp_path / "out") == tmp_path / "out" / "transect_001_layers.h5"
    assert next_in_folder(files[0]) == files[1]
    assert next_in_folder(files[2]) is None


def test_open_next_from_the_folder_propagates_as_one_undo_step(files):
    t = Transect()
    t.open(files[:1])
    ids = [seed(t, k) for k in LAYERS]
    first = t.layerset
    second = t.open_next()
    assert [f.path for f in t.files] == files[:2], "the next file comes from the folder"
    assert t.current == 1 and second.stack.count == 1 and second.modified
    expected = propagate_layerset(first, second.radargram)
    for i in ids:
        np.testing.assert_array_equal(second.layerset[i].picks, expected[i].picks)
    truth = read_truth(files[1]).rows[LAYERS[0]]
    assert np.mean(np.abs(second.layerset[ids[0]].picks - truth) <= 2) >= 0.75
    second.stack.undo()
    assert len(second.layerset) == 0 and first.snapshot() == t.files[0].layerset.snapshot()
    t.show(0)
    assert t.layerset is first and t.files[0].stack.count == 2


def test_propagate_all_reaches_unopened_folder_files_and_keeps_edits_of_opened_ones(files):
    t = Transect()
    t.open(files[:1])
    a = seed(t, LAYERS[0])
    t.open_next()
    edited = t.layerset[a].picks.copy()
    edited[:50] = edited[:50] + 3  # a hand fix on file 2 that propagation must keep
    t.push(MovePoint(t.layerset, a, np.arange(50), edited[:50]))
    t.show(0)
    b = seed(t, LAYERS[1])  # picked upstream after file 2 was opened

    fractions: list[float] = []
    results = t.propagate_following(task=Task(lambda f, _msg: fractions.append(f)))
    assert [f.path for f in t.files] == files, "the folder's later files were added"
    assert fractions == [0.5, 1.0]
    assert t.attach_propagated(results) == 2

    second, third = t.files[1], t.files[2]
    np.testing.assert_array_equal(second.layerset[a].picks, edited)  # the hand fix is kept
    assert set(second.layerset.ids) == {a, b} and second.stack.count == 3
    second.stack.undo()
    assert set(second.layerset.ids) == {a}, "the new layer came as one undoable step"
    second.stack.redo()
    assert third.loaded and set(third.layerset.ids) == {a, b}
    continued = propagate_layerset(second.layerset, third.radargram)
    np.testing.assert_array_equal(third.layerset[a].picks, continued[a].picks)
    assert third.layerset.link.previous_uid == second.layerset.uid


def test_files_attached_by_propagate_all_keep_their_raw_data(files):
    t = Transect()
    t.open(files[:1])
    a = seed(t, LAYERS[0])
    t.attach_processed(t.process(load_recipe("default")))
    steps = [s.name for s in t.state.radargram.history]
    assert t.propagate_all() == 2
    for index in (1, 2):
        raw = read_radargram(files[index])
        shown = t.files[index].radargram
        assert [s.name for s in shown.history] == steps and shown.n_traces < raw.n_traces
        assert t.has_processed(index), "the raw/processed switch has two sides"
        np.testing.assert_array_equal(t.raw_data(index).data, raw.data)
        t.show(index)
        assert t.show_raw(True)
        assert t.state.radargram.n_traces == raw.n_traces and not t.state.radargram.history
        assert np.mean(t.layerset[a].picks >= 0) > 0.9
        assert t.show_raw(False) and t.state.radargram is shown


def test_cancelled_propagation_changes_nothing(files):
    t = Transect()
    t.open(files[:1])
    seed(t, LAYERS[0])
    task = Task()
    task.cancel()
    with pytest.raises(PropagationCancelled):
        t.propagate_following(task=task)
    assert [f.loaded for f in t.files] == [True, False, False]
    empty = Transect()
    empty.open(files[:1])
    with pytest.raises(ALPSParameterError, match="no layers"):
        empty.propagate_following()


def test_processing_is_reapplied_to_reopened_sessions_and_next_files(files):
    t = Transect()
    t.open(files[:1])
    recipe = load_recipe("default")
    t.attach_processed(t.process(recipe))
    expected = apply_recipe(read_radargram(files[0]), recipe)
    np.testing.assert_array_equal(t.state.radargram.data, expected.data)
    truth_row = int(np.argmax(t.state.radargram.data[:, 0]))
    t.push(AddLayer(t.layerset, (0, truth_row), N=100, H=10, P=4))
    nxt = t.open_next()
    next_expected = apply_recipe(read_radargram(files[1]), recipe)
    np.testing.assert_array_equal(nxt.radargram.data, next_expected.data)
    t.save(0)

    again = Transect()
    again.open(files[:1])
    assert again.state.session_path == session_path(files[0])
    np.testing.assert_array_equal(again.state.radargram.data, expected.data)
    assert again.layerset.snapshot() == t.files[0].layerset.snapshot()
    assert not again.state.modified


def test_the_app_model_finds_the_sessions_alps_cli_propagate_writes(files, capsys):
    t = Transect()
    t.open(files[:1])
    seed(t, LAYERS[0])
    written = t.save()
    assert main(["propagate", str(written), str(files[1]), str(files[2])]) == 0
    capsys.readouterr()
    reopened = Transect()
    reopened.open(files[1:2])
    assert reopened.state.session_path == session_path(files[1])
    cli = load_session(session_path(files[1]))
    assert reopened.layerset.snapshot() == cli.snapshot() and len(cli) == 1


def test_autosave_recovery_and_clean_save(files, tmp_path):
    store = RecoveryStore(tmp_path / "recovery")
    t = Transect(store)
    t.open(files[:1])
    seed(t, LAYERS[0])
    assert t.autosave() == []
    (entry,) = t.recovery_entries()
    assert entry.n_layers == 1 and Path(entry.source) == files[0]

    crashed = t.layerset.snapshot()
    restart = Transect(store)
    layersets, errors = restart.recovered_layersets(restart.recovery_entries())
    assert errors == []
    restart.open(sorted(layersets), recovered=layersets)
    assert restart.layerset.snapshot() == crashed
    assert restart.state.modified, "restored edits are unsaved until saved"
    restart.save()
    assert restart.recovery_entries() == [] and not restart.state.modified
    assert load_session(session_path(files[0])).snapshot() == crashed


def test_saving_a_stale_recovery_asks_before_replacing_a_newer_session(files, tmp_path):
    store = RecoveryStore(tmp_path / "recovery")
    crashed = Transect(store)
    crashed.open(files[:1])
    seed(crashed, LAYERS[0])
    assert crashed.autosave() == []  # ... and the app is killed
    time.sleep(0.05)
    later = Transect()  # another run picks two layers and saves them: the newer session
    later.open(files[:1])
    seed(later, LAYERS[0])
    seed(later, LAYERS[1])
    newer = later.save()
    newer_bytes = newer.read_bytes()

    restart = Transect(store)
    entries = restart.recovery_entries()
    assert entries[0].older_than_session is False  # the recovery belongs to no saved file...
    layersets, _ = restart.recovered_layersets(entries)
    restart.open(sorted(layersets), recovered=layersets)  # ...and the user accepts it
    assert len(restart.layerset) == 1
    with pytest.raises(NewerSessionError, match="recovered layers") as info:
        restart.save()
    assert info.value.path == newer and info.value.recovered
    assert newer.read_bytes() == newer_bytes, "the newer session was not touched"
    assert restart.state.modified and restart.recovery_entries()
    assert restart.save(overwrite_newer=True) == newer  # the user said yes
    assert len(load_session(newer)) == 1 and not restart.recovery_entries()
    restart.push(AddLayer(restart.layerset, (0, 100), N=100, H=10, P=4))
    restart.save()  # in step with the file it wrote: no question


def test_save_layers_never_replaces_a_session_another_program_wrote_meanwhile(files):
    mine = Transect()
    mine.open(files[:1])
    seed(mine, LAYERS[1])
    other = Transect()  # a second window (or alps-cli propagate) on the same file
    other.open(files[:1])
    seed(other, LAYERS[0])
    seed(other, LAYERS[1])
    theirs = other.save()
    with pytest.raises(NewerSessionError, match="these new layers"):
        mine.save()
    assert len(load_session(theirs)) == 2
    assert mine.save(path=theirs) == theirs  # Save As, whose dialog asked: written as told
    assert len(load_session(theirs)) == 1


def test_failed_autosave_and_save_keep_the_edits(files, tmp_path):
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("a file where the recovery folder should be")
    t = Transect(RecoveryStore(blocker))
    t.open(files[:1])
    seed(t, LAYERS[0])
    before = t.layerset.snapshot()
    (failure,) = t.autosave()
    assert failure[0] is t.state
    with pytest.raises((OSError, ALPSFormatError)):
        t.save(path=blocker / "x_layers.h5")
    assert t.layerset.snapshot() == before and t.state.modified and t.state.stack.count == 1


def _autosave_times(policy: AutosavePolicy, edits: list[float]) -> list[float]:
    """When a single-shot timer re-armed after every edit with ``policy`` fires."""
    saves, timer = [], None
    for t in edits:
        if timer is not None and timer <= t:
            saves.append(timer)
            policy.saved()
        timer = t + policy.edited(t)
    return [*saves, timer]


def test_autosave_policy_has_a_maximum_wait():
    steady = [float(k) for k in range(13)]  # one edit a second for 12 s, as in issue 15
    # first edit at 0 s: due at min(last + 1.5, 0 + 5) -> 5 s; again from the edit at 5 s
    assert _autosave_times(AutosavePolicy(1.5, 5.0), steady) == [5.0, 10.0, 13.5]
    # without a maximum wait the only autosave would come after the edits stop
    assert _autosave_times(AutosavePolicy(1.5, float("inf")), steady) == [13.5]
    quiet = AutosavePolicy(delay_s=1.5, max_wait_s=5.0)
    assert not quiet.pending and quiet.due_in(0.0) == float("inf")
    assert quiet.edited(10.0) == 1.5 and quiet.due_in(11.0) == pytest.approx(0.5)
    with pytest.raises(ALPSParameterError):
        AutosavePolicy(delay_s=6.0, max_wait_s=5.0)


def test_removing_a_layer_is_undone_per_file(files):
    t = Transect()
    t.open(files[:1])
    a = seed(t, LAYERS[0])
    t.push(DeleteLayer(t.layerset, a))
    assert len(t.layerset) == 0
    t.state.stack.undo()
    assert t.layerset.ids == (a,)


def test_reading_a_file_warms_the_tracer(files, monkeypatch):
    calls = []
    monkeypatch.setattr(transect_module, "warm_up", lambda: calls.append("warm"))
    t = Transect()
    t.set_paths(files[:1])
    opened = t.read(0)
    assert calls == ["warm"] and opened.radargram.n_traces == opened.layerset.n_traces


WARM_UP_IN_FRESH_PROCESS = """
from alps_app.picking import _asdf_kernels as kernels, tracer
passes = (kernels.forward_pass, kernels.backward_pass)
assert not any(k.signatures for k in passes), "kernels compiled before warm_up"
tracer.warm_up()
assert all(k.signatures for k in passes), "warm_up left a pass kernel uncompiled"
"""


def test_warm_up_compiles_both_pass_kernels_in_a_fresh_process():
    done = subprocess.run(
        [sys.executable, "-c", WARM_UP_IN_FRESH_PROCESS], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
