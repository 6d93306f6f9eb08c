"""Nothing lost: a killed app and a full disk, on the real app and the sample transect.

* The app runs in a child process (:mod:`tests.gui.editing_session`), edited steadily with the
  default autosave policy, and is killed with SIGKILL; a new window restores every edit made up
  to the policy's maximum wait (plus the time an autosave takes) before the kill.
* The autosave of a running window meets a file-size limit (``RLIMIT_FSIZE``: the kernel
  refuses the write, as on a full disk): it says so, keeps the edits, and the next autosave,
  once there is room, holds all of them.
"""

from __future__ import annotations

import os
import resource
import select
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from alps_app.picking.autosave import AutosavePolicy
from alps_app.picking.commands import MovePoint
from alps_app.picking.session import RecoveryStore
from tests.gui.editing_session import FIRST_TRACE
from tests.gui.gui_driver import open_first, seed_by_click, tab_of

REPO = Path(__file__).resolve().parents[2]

EDIT_INTERVAL_MS = 300
EDITING_S = 8.0
"""How long the child is edited before the kill: longer than the autosave's maximum wait."""

AUTOSAVE_S = 1.0
"""Time an autosave of the sample file may take on a loaded machine, s."""

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="SIGKILL and RLIMIT_FSIZE")


def _line(proc: subprocess.Popen, timeout_s: float) -> str:
    ready, _, _ = select.select([proc.stdout], [], [], timeout_s)
    line = proc.stdout.readline() if ready else ""
    if not line:
        raise AssertionError(f"the app process said nothing in {timeout_s:.0f} s")
    return line.strip()


def test_kill_9_of_the_app_loses_no_edit_older_than_the_maximum_wait(
    qtbot, make_window, transect, answers, tmp_path
):
    env = {
        **os.environ,
        "PYTHONPATH": str(REPO),
        "QT_QPA_PLATFORM": "offscreen",
        "ALPS_CONFIG_DIR": str(tmp_path / "config"),
        "ALPS_RECOVERY_DIR": str(tmp_path / "recovery"),
    }
    cmd = [sys.executable, "-m", "tests.gui.editing_session", str(transect[0])]
    proc = subprocess.Popen(
        [*cmd, str(EDIT_INTERVAL_MS)],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
        cwd=REPO,
        env=env,
    )
    edits: list[tuple[int, int, float]] = []
    try:
        word, layer_id = _line(proc, 240.0).split()
        assert word == "ready"
        start = time.time()
        while time.time() - start < EDITING_S:
            _, trace, row, at = _line(proc, 30.0).split()
            edits.append((int(trace), int(row), float(at)))
    finally:
        proc.send_signal(signal.SIGKILL)
        killed_at = time.time()
        proc.wait()
        proc.stdout.close()
    assert proc.returncode == -signal.SIGKILL

    tab = tab_of(make_window())
    assert tab.offer_recovery()
    tab.wait_idle()
    picks = tab.current_layerset()[int(layer_id)].picks
    deadline = killed_at - AutosavePolicy().max_wait_s - AUTOSAVE_S
    older = [(trace, row) for trace, row, at in edits if at <= deadline]
    assert len(older) >= 5, "the run was too short to test the maximum wait"
    missing = [(trace, row) for trace, row in older if picks[trace] != row]
    assert not missing, f"edits older than {killed_at - deadline:.1f} s lost: {missing}"
    restored = [trace for trace, row, _ in edits if picks[trace] == row]
    assert restored == list(range(FIRST_TRACE, FIRST_TRACE + len(restored))), "a prefix"


@pytest.fixture
def file_size_limit():
    """Set the soft ``RLIMIT_FSIZE`` of this process (bytes) for the test; restored after."""
    soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)

    def limit(size: int | None) -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (soft if size is None else size, hard))

    yield limit
    resource.setrlimit(resource.RLIMIT_FSIZE, (soft, hard))


def test_autosave_on_a_full_disk_warns_and_the_next_one_holds_every_edit(
    qtbot, make_window, transect, tmp_path, file_size_limit
):
    tab = tab_of(make_window())
    tab.autosave_timer.policy = AutosavePolicy(delay_s=0.1, max_wait_s=0.3)
    open_first(qtbot, tab, transect)
    layer, truth = seed_by_click(qtbot, tab, transect)
    qtbot.waitUntil(lambda: any((tmp_path / "recovery").glob("*")), timeout=10_000)
    store = RecoveryStore(tmp_path / "recovery")
    before = {p.name: p.read_bytes() for p in store.directory.iterdir()}

    file_size_limit(4096)  # no file may grow past 4 kB: every autosave fails in the kernel
    try:
        for k in range(3):
            tab.push(MovePoint(tab.current_layerset(), layer.id, [100 + k], [truth[100 + k] + 3]))
        qtbot.waitUntil(lambda: "Autosave failed" in tab.file_label.text(), timeout=10_000)
    finally:
        file_size_limit(None)
    assert "kept in memory" in tab.file_label.text()
    assert tab.state.modified
    np.testing.assert_array_equal(
        tab.current_layerset()[layer.id].picks[100:103], truth[100:103] + 3
    )
    after = {p.name: p.read_bytes() for p in store.directory.iterdir()}
    assert after == before, "the failed autosave left the previous recovery file as it was"

    tab.push(MovePoint(tab.current_layerset(), layer.id, [200], [truth[200] + 3]))  # room again
    qtbot.waitUntil(lambda: "Autosave failed" not in tab.file_label.text(), timeout=10_000)
    (entry,) = store.entries()
    assert store.load(entry).snapshot() == tab.current_layerset().snapshot()
    np.testing.assert_array_equal(store.load(entry)[layer.id].picks[100:103], truth[100:103] + 3)
