"""The atomic writer shared by every file writer of the project."""

from __future__ import annotations

import os
import stat
import threading

import pytest

from alps_app.atomic import atomic_write


def _current_umask() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return umask


def test_a_write_never_changes_the_process_umask(tmp_path, monkeypatch):
    # The GUI writes from worker threads: a writer that set the umask to 0, even briefly,
    # would let a file or folder created meanwhile by another thread be world-writable.
    umask = _current_umask()

    def forbidden(mask: int) -> int:
        raise AssertionError(f"os.umask({mask:o}) called during a write")

    monkeypatch.setattr(os, "umask", forbidden)
    path = atomic_write(tmp_path / "new.txt", lambda tmp: tmp.write_text("x"))
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask


def test_a_failed_write_keeps_the_old_content_and_leaves_no_temporary(tmp_path):
    path = atomic_write(tmp_path / "f.txt", lambda tmp: tmp.write_text("old"))

    def fail(tmp):
        tmp.write_text("half")
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        atomic_write(path, fail)
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["f.txt"]


def test_concurrent_writers_of_one_file_leave_one_complete_version(tmp_path):
    path = tmp_path / "shared.txt"
    texts = [str(i) * 100_000 for i in range(8)]
    threads = [
        threading.Thread(target=atomic_write, args=(path, lambda tmp, t=t: tmp.write_text(t)))
        for t in texts
    ]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert path.read_text() in texts
    assert [p.name for p in tmp_path.iterdir()] == ["shared.txt"]
