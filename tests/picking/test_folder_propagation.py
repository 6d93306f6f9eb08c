"""Propagate to All Following Files, headless: every later file of the folder, opened or not,
sessions written as each file is done, cancel keeping the files done so far (real sample DZTs)."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.depth import ConstantPermittivity
from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io import read_radargram
from alps_app.picking.commands import AddLayer, MovePoint
from alps_app.picking.folder_propagation import propagate_through_folder
from alps_app.picking.propagation import propagate_layerset
from alps_app.picking.session import load_session, save_session
from alps_app.picking.transect import Transect, session_path
from alps_app.progress import Task
from alps_app.sample_truth import read_truth
from tests.picking.test_transect import LAYERS, seed


def test_unopened_files_get_their_sessions_written(files):
    t = Transect()
    t.open(files[:1])
    ids = [seed(t, k) for k in LAYERS]
    t.set_depth_model(ConstantPermittivity(3.15))
    fractions: list[float] = []
    run = propagate_through_folder(t, task=Task(lambda f, _m: fractions.append(f)))

    assert [f.path for f in t.files] == files, "the folder's later files joined the transect"
    assert run.done == (1, 2) and not run.cancelled and run.pending == ()
    assert run.saved == (session_path(files[1]), session_path(files[2]))
    assert fractions == [0.5, 1.0]
    assert [f.loaded for f in t.files] == [True, False, False], "their data are not kept"
    second = propagate_layerset(t.layerset, read_radargram(files[1]))
    third = propagate_layerset(second, read_radargram(files[2]))
    for path, expected in zip(files[1:], (second, third)):
        written = load_session(session_path(path))
        assert written.ids == tuple(ids)
        assert written.depth_model == ConstantPermittivity(3.15), "the transect's depth model"
        for i in ids:
            np.testing.assert_array_equal(written[i].picks, expected[i].picks)
    truth = read_truth(files[2]).rows[LAYERS[0]]
    assert np.mean(np.abs(load_session(run.saved[1])[ids[0]].picks - truth) <= 2) >= 0.75

    reopened = Transect()
    reopened.open(files[2:])
    assert reopened.state.session_path == session_path(files[2])
    assert reopened.layerset.ids == tuple(ids)


def test_cancel_keeps_the_files_done_so_far(files):
    t = Transect()
    t.open(files[:1])
    seed(t, LAYERS[0])
    task = Task(lambda fraction, _m: task.cancel())  # cancel once the first file is done
    run = propagate_through_folder(t, task=task)
    assert run.cancelled and run.done == (1,) and run.total == 2
    assert session_path(files[1]).is_file() and not session_path(files[2]).exists()
    assert "cancelled" in run.summary(t) and "1 of 2" in run.summary(t)


def test_opened_files_get_an_undo_step_and_saved_sessions_keep_their_layers(files):
    t = Transect()
    t.open(files[:1])
    a = seed(t, LAYERS[0])
    t.open_next()
    edited = t.layerset[a].picks.copy()
    edited[-50:] += 3  # a hand fix at the end of file 2, where file 3 continues from
    t.push(MovePoint(t.layerset, a, np.arange(950, 1000), edited[-50:]))
    # file 3 has a session of its own with one layer picked there
    third = Transect()
    third.open(files[2:])
    row = int(read_truth(files[2]).rows[LAYERS[1]][500])
    third.push(AddLayer(third.layerset, (500, row), N=100, H=10, P=4))
    own = third.layerset.snapshot()[0]
    third.save()
    t.show(0)
    b = seed(t, LAYERS[1], trace=10)

    run = propagate_through_folder(t)
    assert run.done == (1, 2) and [p.index for p in run.pending] == [1]
    assert run.saved == (session_path(files[2]),)
    assert set(t.files[1].layerset.ids) == {a}, "opened files change only on attach"
    assert run.attach(t) == 1
    second = t.files[1]
    assert set(second.layerset.ids) == {a, b} and second.stack.count == 3
    np.testing.assert_array_equal(second.layerset[a].picks, edited)
    second.stack.undo()
    assert set(second.layerset.ids) == {a}
    second.stack.redo()

    written = load_session(session_path(files[2]))
    # file 3 keeps its own layer 1 (the id of a: a is not laid over it) and gets b, continued
    # from file 2 as it is after propagation
    assert written[own.id] == own and set(written.ids) == {own.id, b}
    continued = propagate_layerset(second.layerset, read_radargram(files[2]))
    np.testing.assert_array_equal(written[b].picks, continued[b].picks)


def test_without_sessions_an_existing_session_is_not_overwritten(files):
    t = Transect(use_sessions=False)
    t.open(files[:1])
    seed(t, LAYERS[0])
    save_session(session_path(files[2]), t.layerset)
    before = session_path(files[2]).read_bytes()
    with pytest.raises(ALPSParameterError, match="overwrite"):
        propagate_through_folder(t)
    assert session_path(files[2]).read_bytes() == before
    assert not session_path(files[1]).exists()


def test_an_unreadable_file_is_reported_and_gone_past(files):
    """A damaged radargram between two good ones: it is named with its reason, and the next
    file continues from the last one done, as if the damaged file were not in the folder."""
    broken = files[0].with_name("transect_001a.DZT")  # sorts between files 1 and 2
    broken.write_bytes(np.random.default_rng(3).integers(0, 256, 5000, np.uint8).tobytes())
    t = Transect()
    t.open(files[:1])
    ids = [seed(t, k) for k in LAYERS]
    messages: list[str] = []
    run = propagate_through_folder(t, task=Task(lambda _f, m: messages.append(m)))

    assert [f.path for f in t.files] == [files[0], broken, *files[1:]]
    assert run.done == (2, 3) and not run.cancelled and run.total == 3
    assert [(s.index, s.path) for s in run.skipped] == [(1, broken)]
    assert isinstance(run.skipped[0].error, ALPSFormatError)
    reason = run.skipped[0].reason
    assert reason and str(broken) not in reason, "the reason, without the path"
    assert f"Skipped transect_001a.DZT ({reason})" in messages
    assert "skipped 1 unreadable file(s): transect_001a.DZT (" + reason in run.summary(t)
    assert run.saved == (session_path(files[1]), session_path(files[2]))
    assert not session_path(broken).exists()
    second = propagate_layerset(t.layerset, read_radargram(files[1]))
    third = propagate_layerset(second, read_radargram(files[2]))
    for path, expected in zip(files[1:], (second, third)):
        written = load_session(session_path(path))
        for i in ids:
            np.testing.assert_array_equal(written[i].picks, expected[i].picks)


def test_an_unreadable_session_skips_its_file_and_keeps_the_session(files):
    t = Transect()
    t.open(files[:1])
    seed(t, LAYERS[0])
    damaged = session_path(files[1])
    damaged.write_bytes(b"not a session")
    run = propagate_through_folder(t)
    assert run.done == (2,) and [s.index for s in run.skipped] == [1]
    assert damaged.read_bytes() == b"not a session", "a session it cannot read is not replaced"
    assert session_path(files[2]).is_file()


def test_without_a_handler_an_unreadable_file_raises_its_typed_error(files):
    broken = files[0].with_name("transect_001a.DZT")
    broken.write_bytes(b"\0" * 3000)
    t = Transect()
    t.open(files[:1])
    seed(t, LAYERS[0])
    with pytest.raises(ALPSFormatError, match="transect_001a.DZT"):
        t.propagate_following()
