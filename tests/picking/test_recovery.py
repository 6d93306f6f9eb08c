"""Recovery that recovers: the newest state of a radargram wins, file names are the program's,
and a recovery older than the saved session is flagged before anything is restored."""

from __future__ import annotations

import dataclasses
import os
import time

import pytest

from alps_app.picking.commands import AddLayer
from alps_app.picking.layers import LayerSet
from alps_app.picking.session import RecoveryStore, load_session, save_session


def _layerset(rg, n_layers: int, source: str = "line_07.DZT", uid: str | None = None) -> LayerSet:
    ls = LayerSet(radargram=dataclasses.replace(rg, sources=(source,)), uid=uid)
    for k in range(n_layers):
        AddLayer(ls, (10, 60 + 60 * k), N=40, H=10, P=4).do()
    return ls


def test_of_two_recoveries_of_one_radargram_the_newest_wins(tmp_path, small_firn):
    store = RecoveryStore(tmp_path)
    older = _layerset(small_firn[0], 1)
    newer = _layerset(small_firn[0], 3)
    store.save(newer)
    time.sleep(0.01)
    store.save(older)  # the earlier crash's file, rewritten last...
    os.utime(store.path_for(older.uid), (1, 1))  # ...or copied back: its mtime says nothing
    store.save(newer)  # the newest state: the second crash
    (entry,) = store.entries()
    assert entry.uid == newer.uid and entry.n_layers == 3
    assert len(store.load(entry)) == 3


@pytest.mark.parametrize("uid", ["../escaped", "/tmp/absolute", "a/../../b", "..", "C:\\evil"])
def test_a_hostile_uid_never_leads_a_save_or_discard_outside_the_folder(tmp_path, small_firn, uid):
    folder = tmp_path / "recovery"
    folder.mkdir()
    bait = tmp_path / "escaped.alps-recovery.h5"
    bait.write_text("a file of the user")
    store = RecoveryStore(folder)
    path = store.save(_layerset(small_firn[0], 1, uid=uid))
    assert path.parent == folder
    assert [p.parent for p in tmp_path.rglob("*.alps-recovery.h5") if p != bait] == [folder]
    (entry,) = store.entries()
    assert entry.uid == uid
    store.discard(uid)
    assert list(folder.iterdir()) == []
    assert bait.read_text() == "a file of the user"


def test_a_recovery_older_than_the_saved_session_is_flagged(tmp_path, small_firn):
    store = RecoveryStore(tmp_path / "recovery")
    session = tmp_path / "line_07_session.h5"
    stale = _layerset(small_firn[0], 1)
    store.save(stale, session_path=session)
    (entry,) = store.entries()
    assert entry.session_path == session and not entry.older_than_session  # never saved
    time.sleep(0.02)
    save_session(session, _layerset(small_firn[0], 4))  # a newer saved state (another run)
    (entry,) = store.entries()
    assert entry.older_than_session
    assert "OLDER than line_07_session.h5" in entry.describe()
    assert len(load_session(session)) == 4  # listing never touched the session


def test_a_recovery_newer_than_its_session_is_not_flagged_and_describes_itself(
    tmp_path, small_firn
):
    session = save_session(tmp_path / "s.h5", _layerset(small_firn[0], 1))
    time.sleep(0.02)
    store = RecoveryStore(tmp_path / "recovery")
    store.save(_layerset(small_firn[0], 2), session_path=session)
    (entry,) = store.entries()
    assert not entry.older_than_session
    text = entry.describe()
    assert text.startswith("line_07.DZT: 2 layer(s), autosaved ")
    assert time.strftime("%Y-%m-%d") in text and "OLDER" not in text


def test_a_failed_autosave_keeps_the_previous_recovery_file(tmp_path, small_firn, monkeypatch):
    from alps_app import atomic
    from alps_app.errors import ALPSWriteError

    store = RecoveryStore(tmp_path)
    ls = _layerset(small_firn[0], 1)
    path = store.save(ls)
    before = path.read_bytes()
    AddLayer(ls, (10, 300), N=40, H=10, P=4).do()

    def disk_full(*_args, **_kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "fsync", disk_full)
    with pytest.raises(ALPSWriteError, match="No space left"):
        store.save(ls)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == [path.name]
