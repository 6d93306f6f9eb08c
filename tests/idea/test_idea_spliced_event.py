"""An event whose log holds an early unrelated slowdown: a real site-1 slowdown (event 1-3,
samples 0-69, down to 0.41 m/s and back) spliced before the whole of event 1-2."""

from __future__ import annotations

import numpy as np
import pytest

from rover_tools.idea import replay
from rover_tools.logs import RoverLog

SPLICE = 70


def splice(first: RoverLog, second: RoverLog, n_first: int) -> RoverLog:
    """``first[:n_first]`` then all of ``second``, on one time and distance axis; ``second``'s
    annotations shifted to the spliced indices."""
    dt = second.sample_interval_s
    t = np.concatenate([first.t[:n_first], first.t[n_first - 1] + dt + second.t - second.t[0]])
    distance = np.concatenate(
        [
            first.distance[:n_first],
            first.distance[n_first - 1] + second.distance - second.distance[0],
        ]
    )

    def both(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.concatenate([a[:n_first], b])

    events = {k: v + n_first for k, v in second.events.items() if k in ("start", "stop")}
    return RoverLog(
        t=t,
        v_x=both(first.v_x, second.v_x),
        wheel_speed=both(first.wheel_speed, second.wheel_speed),
        torque=both(first.torque, second.torque),
        slip=both(first.slip, second.slip),
        distance=distance,
        events=events,
        source="event_1_3[:70] + event_1_2",
    )


@pytest.mark.shared
def test_metrics_come_from_the_in_window_detection(frostyboy_logs):
    own = frostyboy_logs["event_1_2"]
    log = splice(frostyboy_logs["event_1_3"], own, SPLICE)
    assert log.v_x[:SPLICE].min() < 0.5 and log.v_x[SPLICE - 5 : SPLICE].min() > 0.8
    result = replay(log)
    alone = replay(own).metrics
    m = result.metrics
    assert len(result.detections) >= 2  # replay reports every detection
    assert m.detection_index == alone.detection_index + SPLICE
    assert m.early is False
    assert m.velocity_at_detect_mps == pytest.approx(alone.velocity_at_detect_mps)
    assert m.distance_to_stop_m == pytest.approx(alone.distance_to_stop_m)
    assert m.time_to_stop_s == pytest.approx(alone.time_to_stop_s)
    assert m.stop_distance_m == pytest.approx(0.88, abs=0.3)  # thesis table 7.1, event 1-2
    slowdown = [a for a in m.alarms if a.index < SPLICE]
    assert slowdown and all(a.kind == "before" for a in slowdown)
    first = slowdown[0]
    assert first.v_mps == pytest.approx(log.v_x[first.index]) and first.v_mps < 0.6
    assert first.distance_to_stop_m > m.distance_to_stop_m + 5.0
    doc = result.as_dict()
    assert doc["metrics"]["detection_index"] == m.detection_index
    assert [a["index"] for a in doc["metrics"]["alarms"]] == [a.index for a in m.alarms]
