"""The nine FrostyBoy events: published detections (Appendix A) and thesis table 7.1."""

from __future__ import annotations

import pytest

from rover_tools.idea import event_metrics, replay

# Thesis table 7.1, rows of the events in the reference data: stop distance [m], stop time [s],
# velocity at detection [m/s], distance and time to v_x = 0 ([m], [s]; None = "early").
TABLE_7_1 = {
    "event_1_1": (0.54, 1.2, 0.97, 0.45, 1.1),
    "event_1_2": (0.88, 1.5, 0.86, 0.38, 1.0),
    "event_1_3": (1.34, 1.8, 0.45, None, None),
    "event_1_4": (1.58, 2.6, 0.91, None, None),
    "event_1_5": (0.46, 1.0, 0.82, 0.15, 0.7),
    "event_1_6": (2.66, 4.7, 0.58, 0.67, 2.1),
    "event_1_7": (2.31, 3.7, 0.95, 1.26, 2.8),
    "event_1_8": (6.07, 8.0, 0.98, 4.42, 6.6),
    "event_1_9": (4.69, 5.2, 0.99, None, None),
}
DISTANCE_TOL_M, TIME_TOL_S, SPEED_TOL_MPS = 0.3, 0.2, 0.1

# The second published detection of event 1-4 (sample 123) lies at 1.13 m/s, above the 1 m/s
# gate of the published algorithm, so no gated detector can raise it there; it is reproduced
# as the first gated sample of the same run of negative pair values instead.
GATED_LATE = {("event_1_4", "detect_imm2")}


def _published(log):
    return {k: v for k, v in log.events.items() if k.startswith("detect_imm")}


@pytest.mark.shared
def test_published_detections_within_two_samples(frostyboy_logs):
    checked = 0
    for name, log in frostyboy_logs.items():
        found = replay(log).detection_indices
        for label, index in _published(log).items():
            if (name, label) in GATED_LATE:
                continue
            nearest = min(found, key=lambda d: abs(d - index))
            assert abs(nearest - index) <= 2, f"{name} {label}: published {index}, found {found}"
            checked += 1
    assert checked == 12


@pytest.mark.shared
def test_detection_above_the_gate_is_reproduced_at_the_gate(frostyboy_logs):
    for name, label in GATED_LATE:
        log = frostyboy_logs[name]
        index = log.events[label]
        result = replay(log)
        assert log.v_x[index] > 1.0
        assert (result.pairs[index] < 0).any()
        first_slow = next(s for s in range(index, log.n_samples) if log.v_x[s] < 1.0)
        assert (result.pairs[index : first_slow + 1] < 0).any(axis=1).all()
        assert first_slow in result.detection_indices


@pytest.mark.shared
@pytest.mark.parametrize("gate", [1.13, 1.16, 1.2])
def test_no_higher_gate_reproduces_every_published_detection(frostyboy_logs, gate):
    """The detection above the 1 m/s gate is not a gate set too low: a gate high enough to let
    it through flags other events (1-7, 1-8 or 1-9) more than 2 samples before their published
    detections, where the rover still ran faster than 1 m/s."""
    missed = []
    for name, log in frostyboy_logs.items():
        found = replay(log, gate_speed=gate).detection_indices
        for label, index in _published(log).items():
            if min(abs(d - index) for d in found) > 2:
                missed.append((name, label))
    assert set(missed) - GATED_LATE


# Table 7.1 took each log's first detection: for these events an earlier flag that ended before
# the event window (its speed is the table's "velocity at detection"); the per-event metrics use
# the final published detection, in the window, and list the earlier flags as alarms.
FIRST_FLAG_EARLY = ("event_1_3", "event_1_4", "event_1_9")


@pytest.mark.shared
@pytest.mark.parametrize("name", sorted(TABLE_7_1))
def test_table_7_1_rows_from_the_published_detections(frostyboy_logs, name):
    stop_d, stop_t, speed, to_stop_d, to_stop_t = TABLE_7_1[name]
    log = frostyboy_logs[name]
    published = sorted(_published(log).values())
    if name == "event_1_9":
        published = [66, *published]  # the table's early flag (0.99 m/s), not in Appendix A
    m = event_metrics(log, published)
    assert m.stop_distance_m == pytest.approx(stop_d, abs=DISTANCE_TOL_M)
    assert m.stop_time_s == pytest.approx(stop_t, abs=TIME_TOL_S)
    assert m.detection_index == published[-1]
    assert m.early is False
    if name in FIRST_FLAG_EARLY:
        first = m.alarms[0]
        assert first.kind == "before" and first.index == published[0]
        assert first.v_mps == pytest.approx(speed, abs=SPEED_TOL_MPS)
        assert first.distance_to_stop_m > m.distance_to_stop_m
    else:
        assert m.alarms == ()
        assert m.velocity_at_detect_mps == pytest.approx(speed, abs=SPEED_TOL_MPS)
        assert m.distance_to_stop_m == pytest.approx(to_stop_d, abs=DISTANCE_TOL_M)
        assert m.time_to_stop_s == pytest.approx(to_stop_t, abs=TIME_TOL_S)


@pytest.mark.shared
def test_replay_metrics_come_from_the_final_published_detection(frostyboy_logs):
    """With the default 2-sample trailing mean, 7 of the 9 final published detections are found
    at their sample (average 1: 6), and every event's detection is within 2 samples of it."""
    exact = {1: 0, 2: 0}
    for name, log in frostyboy_logs.items():
        final = max(_published(log).values())
        for average in exact:
            m = replay(log, average=average).metrics
            assert abs(m.detection_index - final) <= 2, (name, average)
            exact[average] += m.detection_index == final
        default = replay(log).metrics
        assert default.early is False
        for alarm in default.alarms:
            before = alarm.index < default.detection_index
            assert alarm.kind == ("before" if before else "repeat"), name
            assert before == (alarm.index < log.events["start"]), name
    assert exact == {1: 6, 2: 7}


@pytest.mark.shared
def test_every_event_is_detected_before_it_stops(frostyboy_logs):
    for name, log in frostyboy_logs.items():
        m = replay(log).metrics
        assert m.detection_index is not None and m.detection_index <= log.events["stop"], name
