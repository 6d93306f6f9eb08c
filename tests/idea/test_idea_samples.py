"""The shipped simulated logs: immobilization detected in time, no false alarm otherwise."""

from __future__ import annotations

import importlib.util

import numpy as np

from alps_app.resources import sample_data_path
from rover_tools.idea import replay
from rover_tools.logio import read_log


def test_immobilization_flagged_before_the_rover_stops(sample_logs):
    log = sample_logs["immobilization_run.csv"]
    result = replay(log)
    first = result.detections[0].index
    assert log.events["start"] <= first < log.events["stop"]
    assert log.v_x[first] > 0.3
    assert result.metrics.early is False
    assert result.metrics.time_to_stop_s > 0.5


def test_nominal_run_and_commanded_stop_never_flag(sample_logs):
    assert not replay(sample_logs["nominal_run.csv"]).flags.any()
    stop = sample_logs["commanded_stop.h5"]
    assert stop.v_x[-1] < 0.05, "the commanded stop must bring the rover to rest"
    assert not replay(stop).flags.any()


def test_shipped_logs_are_what_the_generator_writes(tmp_path):
    folder = sample_data_path("rover_logs")
    spec = importlib.util.spec_from_file_location("make_logs", folder / "make_sample_logs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.main(tmp_path)
    sidecars = sorted(p.name for p in tmp_path.glob("*.json"))
    assert sidecars == ["immobilization_run.csv.json", "nominal_run.csv.json"]
    for name in sidecars:
        assert (tmp_path / name).read_text() == (folder / name).read_text()
    for path in sorted(p for p in tmp_path.iterdir() if p.suffix != ".json"):
        shipped, fresh = read_log(folder / path.name), read_log(path)
        for name in shipped.column_names():
            np.testing.assert_allclose(shipped.column(name), fresh.column(name), atol=1e-9)
        assert shipped.events == fresh.events
