"""Fixtures of the fuzz suite: one worker process per test module."""

from __future__ import annotations

import sys

import pytest

from tests.fuzz.harness import Worker

if sys.platform == "win32":
    collect_ignore_glob = ["test_*.py"]  # the worker relies on SIGALRM and select on pipes


@pytest.fixture(scope="module")
def worker():
    runner = Worker()
    yield runner
    runner.close()
