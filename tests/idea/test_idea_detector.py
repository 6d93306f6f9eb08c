"""Decision rule, settings, and the streaming detector against the batch replay."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rover_tools.errors import ParameterError
from rover_tools.idea import Detector, DetectorSettings, replay
from rover_tools.idea.detector import onsets, pair_values, trailing_mean
from rover_tools.logs import RoverLog


def test_pairs_follow_eqs_7_15_to_7_18():
    xi = np.array([1.0, 10.0, 100.0, 1000.0])
    np.testing.assert_array_equal(pair_values(xi), [11.0, 1100.0, 1001.0, 110.0])


def test_trailing_mean_and_onsets():
    values = np.array([[1.0], [3.0], [5.0], [7.0]])
    np.testing.assert_array_equal(trailing_mean(values, 1), values)
    np.testing.assert_array_equal(trailing_mean(values, 2)[:, 0], [1.0, 2.0, 4.0, 6.0])
    np.testing.assert_array_equal(trailing_mean(values, 9)[:, 0], [1.0, 2.0, 3.0, 4.0])
    flags = np.array([1, 1, 0, 1, 0, 0, 1, 1], dtype=bool)
    np.testing.assert_array_equal(onsets(flags), [0, 3, 6])


def test_settings_are_validated():
    with pytest.raises(ParameterError, match="unknown detector setting"):
        DetectorSettings.from_kwargs(treshold=0.1)
    with pytest.raises(ParameterError):
        DetectorSettings(average=0)
    with pytest.raises(ParameterError):
        DetectorSettings(measurement_noise=0.0)
    with pytest.raises(ParameterError):
        DetectorSettings(gate_speed=-1.0)
    assert DetectorSettings().process_noise == pytest.approx(0.1 * 20 * 0.1)
    with pytest.raises(ParameterError, match="4 torques"):
        Detector().update([1.0, 2.0, 3.0], [1.0, 2.0, 3.0, 4.0], 1.0)


def _stream(log, **settings):
    det = Detector(**settings)
    outs = [det.update(log.torque[i], log.wheel_speed[i], log.v_x[i]) for i in range(log.n_samples)]
    return outs


@pytest.mark.parametrize("average", [1, 2])
def test_streaming_equals_batch_on_sample_logs(sample_logs, average):
    for log in sample_logs.values():
        batch = replay(log, average=average)
        outs = _stream(log, average=average)
        np.testing.assert_array_equal([o.flag for o in outs], batch.flags)
        np.testing.assert_array_equal(np.array([o.xi for o in outs]), batch.xi)
        np.testing.assert_array_equal(np.array([o.pairs for o in outs]), batch.pairs)
        stream_det = [i for i, o in enumerate(outs) if o.detection]
        assert stream_det == batch.detection_indices
        assert [outs[i].pair for i in stream_det] == [d.pair for d in batch.detections]


@pytest.mark.shared
def test_streaming_equals_batch_on_frostyboy(frostyboy_logs):
    for log in frostyboy_logs.values():
        np.testing.assert_array_equal([o.flag for o in _stream(log)], replay(log).flags)


def test_reset_forgets_the_past(sample_logs):
    log = sample_logs["immobilization_run.csv"]
    det = Detector()
    for i in range(50):
        det.update(log.torque[i], log.wheel_speed[i], log.v_x[i])
    det.reset()
    first = det.update(log.torque[0], log.wheel_speed[0], log.v_x[0])
    np.testing.assert_array_equal(first.xi, replay(log).xi[0])


def test_gate_and_threshold_are_applied(sample_logs):
    log = sample_logs["immobilization_run.csv"]
    result = replay(log)
    flagged = np.flatnonzero(result.flags)
    assert flagged.size > 0
    assert np.all(log.v_x[flagged] < 1.0)
    assert np.all((result.pairs[flagged] < 0).any(axis=1))
    slow = replay(log, gate_speed=0.3).flags
    np.testing.assert_array_equal(slow, result.flags & (log.v_x < 0.3))
    assert slow.sum() < result.flags.sum()
    assert not replay(log, threshold=-10.0).flags.any()


@settings(max_examples=25, deadline=None)
@given(
    n=st.integers(1, 60),
    seed=st.integers(0, 2**32 - 1),
    average=st.integers(1, 4),
    threshold=st.floats(-0.02, 0.02),
)
def test_streaming_equals_batch_on_random_signals(n, seed, average, threshold):
    rng = np.random.default_rng(seed)
    log = RoverLog(
        t=np.arange(n) * 0.1,
        v_x=rng.uniform(-0.1, 2.0, n),
        wheel_speed=rng.uniform(-1.0, 10.0, (n, 4)),
        torque=rng.uniform(-10.0, 90.0, (n, 4)),
    )
    outs = _stream(log, average=average, threshold=threshold)
    batch = replay(log, average=average, threshold=threshold)
    np.testing.assert_array_equal([o.flag for o in outs], batch.flags)
    assert [i for i, o in enumerate(outs) if o.detection] == batch.detection_indices


def test_a_missing_measurement_is_refused_and_leaves_the_filters_as_they_were(sample_logs):
    """A NaN would poison every filter estimate for good and silence the detector."""
    log = sample_logs["immobilization_run.csv"]
    det, clean = Detector(), Detector()
    for s in range(10):
        det.update(log.torque[s], log.wheel_speed[s], log.v_x[s])
        clean.update(log.torque[s], log.wheel_speed[s], log.v_x[s])
    bad_torque = log.torque[10].copy()
    bad_torque[2] = np.nan
    with pytest.raises(ParameterError, match="finite"):
        det.update(bad_torque, log.wheel_speed[10], log.v_x[10])
    with pytest.raises(ParameterError, match="finite"):
        det.update(log.torque[10], log.wheel_speed[10], float("nan"))
    for s in range(10, log.n_samples):
        a = det.update(log.torque[s], log.wheel_speed[s], log.v_x[s])
        b = clean.update(log.torque[s], log.wheel_speed[s], log.v_x[s])
        np.testing.assert_array_equal(a.xi, b.xi)


def test_batch_replay_refuses_non_finite_samples(sample_logs):
    log = sample_logs["immobilization_run.csv"]
    speeds = log.wheel_speed.copy()
    speeds[5, 1] = np.inf
    broken = RoverLog(t=log.t, v_x=log.v_x, wheel_speed=speeds, torque=log.torque)
    with pytest.raises(ParameterError, match="sample 5"):
        replay(broken)


def test_replay_refuses_a_log_sampled_at_another_rate_than_the_bank():
    # the published first-order hypotheses were identified at 10 Hz (thesis section 7.2): at
    # 100 Hz Phi and Gamma describe a different system, so replay must not run silently
    from rover_tools.idea import default_bank

    assert default_bank().sample_interval_s == pytest.approx(0.1)
    n = 50

    def log_at(dt: float) -> RoverLog:
        t = np.arange(n) * dt
        return RoverLog(t, np.full(n, 0.8), np.full((n, 4), 5.0), np.full((n, 4), 30.0))

    assert replay(log_at(0.1)).flags.shape == (n,)
    with pytest.raises(ParameterError, match="identified at 0.1 s"):
        replay(log_at(0.01))
