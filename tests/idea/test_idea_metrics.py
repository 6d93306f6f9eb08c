"""Table 7.1 metrics on a hand-built log whose answers are known."""

from __future__ import annotations

import numpy as np
import pytest

from rover_tools.idea import event_metrics, summarize
from rover_tools.logs import RoverLog


def _log(events):
    n = 50
    t = np.arange(n) * 0.1
    v = np.clip(2.0 - 0.05 * np.arange(n), 0, None)
    return RoverLog(
        t=t,
        v_x=v,
        wheel_speed=np.zeros((n, 4)),
        torque=np.zeros((n, 4)),
        distance=np.cumsum(v) * 0.1,
        events=events,
    )


def test_in_bounds_detection():
    log = _log({"start": 10, "stop": 40})
    m = event_metrics(log, [5 + 25, 45])
    d = log.distance
    assert m.stop_distance_m == pytest.approx(d[40] - d[10])
    assert m.stop_time_s == pytest.approx(3.0)
    assert m.velocity_at_detect_mps == pytest.approx(2.0 - 0.05 * 30)
    assert m.distance_to_stop_m == pytest.approx(d[40] - d[30])
    assert m.time_to_stop_s == pytest.approx(1.0)
    assert m.early is False
    assert m.outside_detections == (45,)


def test_an_earlier_flag_is_an_alarm_and_a_run_into_the_window_is_early():
    log = _log({"start": 10, "stop": 40})
    m = event_metrics(log, [4, 20])
    assert m.early is False and m.detection_index == 20
    assert m.time_to_stop_s == pytest.approx(2.0)
    (alarm,) = m.alarms
    assert (alarm.index, alarm.kind) == (4, "before")
    assert alarm.v_mps == pytest.approx(2.0 - 0.05 * 4)
    assert alarm.distance_to_stop_m == pytest.approx(log.distance[40] - log.distance[4])
    assert alarm.time_to_stop_s == pytest.approx(3.6)
    flags = np.zeros(50, bool)
    flags[4:15] = True  # the run of sample 4 lasts into the event window: an early detection
    flags[20:25] = True
    early = event_metrics(log, [4, 20], flags)
    assert early.early is True and early.detection_index == 4
    assert early.distance_to_stop_m is None and early.time_to_stop_s is None
    assert early.outside_detections == (20,)
    none = event_metrics(log, [])
    assert none.velocity_at_detect_mps is None and none.early is None
    assert none.stop_time_s == pytest.approx(3.0)


def test_log_without_bounds_uses_the_stop_the_detection_precedes():
    """No annotations: the rover stops at sample 40 (v < 0.02 m/s); the detection is the last
    one before it, earlier ones are alarms and later ones are after the stop."""
    m = event_metrics(_log({}), [7, 30, 45])
    assert m.stop_distance_m is None and m.early is None
    assert m.detection_index == 30
    assert m.velocity_at_detect_mps == pytest.approx(2.0 - 0.05 * 30)
    assert m.time_to_stop_s == pytest.approx(1.0)
    assert [(a.index, a.kind) for a in m.alarms] == [(7, "before"), (45, "after")]


def test_summary_skips_undefined_values():
    log = _log({"start": 10, "stop": 40})
    flags = np.zeros(50, bool)
    flags[4:12] = True
    rows = [event_metrics(log, [30]), event_metrics(log, [20]), event_metrics(log, [4], flags)]
    summary = summarize(rows)
    speeds = [2.0 - 0.05 * 30, 2.0 - 0.05 * 20, 2.0 - 0.05 * 4]
    assert summary["velocity_at_detect_mps"]["avg"] == pytest.approx(np.mean(speeds))
    assert summary["velocity_at_detect_mps"]["min"] == pytest.approx(min(speeds))
    assert summary["velocity_at_detect_mps"]["max"] == pytest.approx(max(speeds))
    assert summary["time_to_stop_s"]["n"] == 2
    assert summary["time_to_stop_s"]["max"] == pytest.approx(2.0)
