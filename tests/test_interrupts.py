"""Ctrl-C and SIGTERM end a command cleanly: exit code 130, no traceback, no temporaries, and
a Monte Carlo keeps the runs that finished."""

from __future__ import annotations

import os
import select
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from alps_app.resources import resource_path

REPO = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": str(REPO)}

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")


def test_sigterm_during_a_write_removes_the_temporary_and_exits_130(tmp_path):
    code = textwrap.dedent(
        """
        import os, signal, sys, time
        from alps_app.atomic import atomic_target
        from alps_app.interrupts import run_command

        def command():
            with atomic_target(sys.argv[1]) as tmp:
                tmp.write_bytes(b"x" * 100_000)
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(30)
            return 0

        sys.exit(run_command("writer", command))
        """
    )
    out = tmp_path / "a.h5"
    done = subprocess.run(
        [sys.executable, "-c", code, str(out)], capture_output=True, text=True, env=ENV, timeout=60
    )
    assert done.returncode == 130
    assert done.stderr.strip() == "writer: interrupted"
    assert list(tmp_path.iterdir()) == []


def test_ctrl_c_of_a_monte_carlo_writes_the_finished_runs_and_exits_cleanly(tmp_path):
    text = resource_path("scenarios", "commanded_stop.toml").read_text()
    short = text.replace("duration_s = 14.0", "duration_s = 1.0").replace(
        "time_s = 8.0", "time_s = 0.5"
    )
    assert short != text
    scenario = tmp_path / "short.toml"
    scenario.write_text(short)
    out = tmp_path / "summary.csv"
    argv = ["montecarlo", str(scenario), "--runs", "200", "--workers", "1", "--out", str(out)]
    child = subprocess.Popen(
        [sys.executable, "-c", "import sys; from rover_tools.cli import main; sys.exit(main())"]
        + argv,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ENV,
        start_new_session=True,  # its own process group, as a terminal's foreground job
    )
    seen = ""
    try:
        while "2 of 200 runs" not in seen:
            ready, _, _ = select.select([child.stderr], [], [], 300)
            assert ready, f"no progress from the Monte Carlo: {seen}"
            char = child.stderr.read(1)
            assert char, f"the Monte Carlo ended early: {seen}"
            seen += char
        os.killpg(child.pid, signal.SIGINT)  # what Ctrl-C does
        stdout, stderr = child.communicate(timeout=120)
    finally:
        if child.poll() is None:
            os.killpg(child.pid, signal.SIGKILL)
            child.wait()
    assert child.returncode == 130, stderr
    assert "Traceback" not in seen + stderr
    rows = out.read_text().splitlines()
    assert rows[0].startswith("run,seed,")
    assert 2 <= len(rows) - 1 < 200
    assert f"interrupted after {len(rows) - 1} of 200 runs" in stdout


def test_a_ctrl_c_swallowed_where_it_landed_still_stops_the_monte_carlo():
    """The KeyboardInterrupt of SIGINT is raised wherever the main thread is; landing in code
    that swallows it (a finaliser, a library's clean-up: seen under load as a Monte Carlo that
    ran on after Ctrl-C), it must still stop the runs at the next one that comes in."""
    import time

    from alps_app.progress import Task
    from rover_tools.simulation import load_scenario, run_montecarlo
    from rover_tools.simulation.montecarlo import MonteCarloInterrupted

    def swallow_at_the_second(_fraction: float, message: str) -> None:
        if message.startswith("2 of"):
            try:
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(1.0)  # the handler runs here
            except KeyboardInterrupt:
                pass

    scenario = load_scenario("fig6_10").replace(duration_s=1.0)
    with pytest.raises(MonteCarloInterrupted) as stop:
        run_montecarlo(
            scenario, 8, workers=1, backend="processes", task=Task(swallow_at_the_second)
        )
    assert 2 <= len(stop.value.summaries) < 8


def test_a_mat_write_is_interrupted_between_pieces_and_keeps_the_old_file(tmp_path, monkeypatch):
    """Ctrl-C reaches Python between two compressed pieces of the data (one zlib call on a whole
    radargram ignored it for a minute); the old file stays and no temporary is left."""
    import numpy as np

    from alps_app.io import matlab
    from alps_app.io.radargram import Radargram

    path = tmp_path / "rg.mat"
    old = Radargram(np.ones((8, 4), np.float32), 0.5)
    matlab.write_mat_radargram(path, old)
    before = path.read_bytes()
    monkeypatch.setattr(matlab, "_COMPRESS_CHUNK_BYTES", 4096)
    pieces = []
    real = matlab.zlib.compressobj

    class Interrupted:
        def __init__(self):
            self.inner = real()

        def compress(self, data):
            pieces.append(len(data))
            if len(pieces) == 3:
                raise KeyboardInterrupt
            return self.inner.compress(data)

        def flush(self):
            return self.inner.flush()

    monkeypatch.setattr(matlab.zlib, "compressobj", Interrupted)
    big = Radargram(np.random.default_rng(0).normal(size=(256, 64)).astype(np.float32), 0.5)
    with pytest.raises(KeyboardInterrupt):
        matlab.write_mat_radargram(path, big)
    assert pieces == [4096, 4096, 4096]
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["rg.mat"]
