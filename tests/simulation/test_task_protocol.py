"""Simulation, Monte Carlo and identification report progress and stop on the one Task
protocol (alps_app.progress.Task)."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.progress import Cancelled, Task
from alps_app.resources import sample_data_path
from rover_tools.idea.bank import IMMOBILIZATION, NOMINAL
from rover_tools.idea.identify import Segment, identify_bank
from rover_tools.logio import read_log
from rover_tools.simulation import load_scenario, run_montecarlo, simulate


def _short():
    return load_scenario("fig6_10").replace(duration_s=1.0)


def test_simulation_reports_a_monotone_fraction_and_messages():
    seen = []
    simulate(_short(), task=Task(lambda f, m: seen.append((f, m))))
    fractions = [f for f, _ in seen]
    assert len(seen) >= 50 and fractions[-1] == 1.0
    assert np.all(np.diff(fractions) >= 0)
    assert all("fig6_10" in m for _, m in seen)


def test_a_cancelled_simulation_raises_cancelled():
    def stop_at_half(fraction: float, _message: str) -> None:
        if fraction >= 0.5:
            task.cancel()

    task = Task(stop_at_half)
    with pytest.raises(Cancelled, match="fig6_10"):
        simulate(_short(), task=task)


def test_monte_carlo_reports_runs_and_stops_when_cancelled():
    seen = []
    summaries = run_montecarlo(
        _short(), 2, workers=1, backend="processes", task=Task(lambda f, m: seen.append((f, m)))
    )
    assert len(summaries) == 2
    assert seen == [(0.5, "1 of 2 runs"), (1.0, "2 of 2 runs")]
    task = Task(lambda _f, _m: task.cancel())
    with pytest.raises(Cancelled, match="Monte Carlo"):
        run_montecarlo(_short(), 3, workers=1, backend="processes", task=task)


def test_identification_stops_when_cancelled():
    log = read_log(sample_data_path("rover_logs", "immobilization_run.csv"))
    segments = [[Segment(NOMINAL, 0, 60), Segment(IMMOBILIZATION, 97, 121)]]
    seen = []
    identify_bank([log], segments, task=Task(lambda f, m: seen.append(f)))
    assert seen[0] == 0.0 and seen[-1] == 1.0
    task = Task()
    task.cancel()
    with pytest.raises(Cancelled, match="identification"):
        identify_bank([log], segments, task=task)
