"""Run fuzz cases in a separate worker process (:mod:`tests.fuzz.worker`).

The worker is started once per test module and fed one case at a time. A case fails the test
when it prints a traceback, hangs (no answer within :data:`CASE_WAIT_S`; the worker is killed
and restarted), kills the worker with a signal (a crash), or changes an input file.
"""

from __future__ import annotations

import base64
import json
import os
import select
import subprocess
import sys
from pathlib import Path

from hypothesis import HealthCheck, settings

REPO = Path(__file__).resolve().parents[2]

START_WAIT_S = 300.0
"""Time the worker may take to start (its imports, on a loaded machine), s."""

CASE_WAIT_S = 30.0
"""Time the parent waits for the answer to one case, s (the worker's alarm is shorter)."""

FUZZ = settings(
    derandomize=True,
    database=None,
    deadline=None,
    max_examples=15,
    suppress_health_check=list(HealthCheck),
)
"""Hypothesis settings of the fuzz suite: a fixed, bounded sequence of cases."""


class Worker:
    """A worker process and the cases sent to it."""

    def __init__(self) -> None:
        self.process: subprocess.Popen | None = None

    def _start(self) -> subprocess.Popen:
        env = {**os.environ, "PYTHONPATH": str(REPO), "QT_QPA_PLATFORM": "offscreen"}
        proc = subprocess.Popen(
            [sys.executable, "-m", "tests.fuzz.worker"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            text=True,
            cwd=REPO,
            env=env,
        )
        ready, _, _ = select.select([proc.stdout], [], [], START_WAIT_S)
        if not ready or proc.stdout.readline().strip() != "ready":
            proc.kill()
            proc.wait()
            raise AssertionError(f"the fuzz worker did not start in {START_WAIT_S:.0f} s")
        return proc

    def run(self, case: dict) -> None:
        """Run ``case``; raise AssertionError describing the finding, if any."""
        if self.process is None or self.process.poll() is not None:
            self.process = self._start()
        proc = self.process
        proc.stdin.write(json.dumps(case) + "\n")
        proc.stdin.flush()
        ready, _, _ = select.select([proc.stdout], [], [], CASE_WAIT_S)
        line = proc.stdout.readline() if ready else ""
        if not line:
            code = proc.poll()
            self.close()
            if code is None:
                raise AssertionError(f"hang: no answer in {CASE_WAIT_S:.0f} s for {_show(case)}")
            raise AssertionError(f"the worker died (exit {code}) on {_show(case)}")
        result = json.loads(line)
        if result["outcome"] != "ok":
            raise AssertionError(f"{result['outcome']} on {_show(case)}:\n{result['detail']}")

    def close(self) -> None:
        if self.process is not None:
            if self.process.poll() is None:
                self.process.kill()
            self.process.wait()
            self.process.stdin.close()
            self.process.stdout.close()
        self.process = None


def files(**contents: bytes) -> dict[str, str]:
    """File contents of a case, encoded for the worker."""
    return {name: base64.b64encode(data).decode("ascii") for name, data in contents.items()}


def _show(case: dict) -> str:
    shown = {k: v for k, v in case.items() if k != "files"}
    sizes = {name: len(base64.b64decode(data)) for name, data in case.get("files", {}).items()}
    return f"{shown} with files {sizes}"
