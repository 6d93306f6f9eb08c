"""The filter bank against filterpy's KalmanFilter, and the probability arithmetic."""

from __future__ import annotations

import numpy as np
import pytest
from filterpy.kalman import KalmanFilter
from scipy.stats import norm

from rover_tools.idea.bank import HypothesisBank, default_bank
from rover_tools.idea.filterbank import FilterBankState, run_filter_bank

Q, R = 0.1 * 20 * 0.1, 1.0


def _filterpy_run(phi, gamma, torque, speed, v_x):
    """One filterpy filter: predict with the same-sample input, update, and the posterior S."""
    kf = KalmanFilter(dim_x=1, dim_z=1, dim_u=2)
    kf.x = np.zeros((1, 1))
    kf.P = np.eye(1)
    kf.F = np.array([[phi]])
    kf.B = np.array([gamma])
    kf.H = np.eye(1)
    kf.Q = np.array([[Q]])
    kf.R = np.array([[R]])
    x_post, loglik = [], []
    for s in range(v_x.size):
        kf.predict(u=np.array([[torque[s]], [speed[s]]]))
        kf.update(np.array([[v_x[s]]]))
        x_post.append(kf.x[0, 0])
        loglik.append(norm.logpdf(kf.y[0, 0], scale=np.sqrt(kf.P[0, 0] + R)))
    return np.array(x_post), np.array(loglik)


def test_every_filter_matches_filterpy(sample_logs):
    log = sample_logs["immobilization_run.csv"]
    bank = default_bank()
    n = 80
    sl = slice(100, 100 + n)
    state = FilterBankState.initial(bank.size)
    result = run_filter_bank(bank, log.torque[sl], log.wheel_speed[sl], log.v_x[sl], state, Q, R)
    for a in range(bank.size):
        for w in (0, 3):
            x_ref, ll_ref = _filterpy_run(
                bank.phi[a], bank.gamma[a], log.torque[sl, w], log.wheel_speed[sl, w], log.v_x[sl]
            )
            np.testing.assert_allclose(result.log_likelihood[:, w, a], ll_ref, rtol=1e-10)
            assert state.x[w, a] == pytest.approx(x_ref[-1], rel=1e-10, abs=1e-12)


def test_probabilities_are_a_softmax_and_never_underflow():
    bank = default_bank()
    n = 1
    torque = np.zeros((n, 4))
    speed = np.full((n, 4), 100.0)
    v_x = np.full(n, 1e3)
    result = run_filter_bank(bank, torque, speed, v_x, FilterBankState.initial(bank.size))
    assert np.all(np.isfinite(result.probability))
    np.testing.assert_allclose(result.probability.sum(axis=-1), 1.0)
    ll = result.log_likelihood
    expected = np.exp(ll - ll.max(-1, keepdims=True))
    expected /= expected.sum(-1, keepdims=True)
    np.testing.assert_allclose(result.probability, expected)
    assert ll.max(axis=-1).max() < -746, "the test must reach the regime where exp underflows"


def test_identical_hypotheses_give_zero_xi():
    bank = HypothesisBank(phi=np.full(4, 0.5), gamma=np.tile([0.002, 0.1], (4, 1)), n_nominal=2)
    rng = np.random.default_rng(0)
    result = run_filter_bank(
        bank,
        rng.normal(30, 5, (20, 4)),
        rng.normal(6, 1, (20, 4)),
        rng.normal(1.4, 0.1, 20),
        FilterBankState.initial(bank.size),
    )
    np.testing.assert_allclose(result.xi, 0.0, atol=1e-15)


def test_xi_is_plus_minus_one_when_one_group_explains_everything():
    bank = HypothesisBank(
        phi=np.array([0.0, 0.0]), gamma=np.array([[0, 1.0], [0, -1.0]]), n_nominal=1
    )
    speed = np.full((3, 4), 40.0)
    result = run_filter_bank(
        bank, np.zeros((3, 4)), speed, np.full(3, 40.0), FilterBankState.initial(2)
    )
    np.testing.assert_allclose(result.xi, 1.0)
    result = run_filter_bank(
        bank, np.zeros((3, 4)), speed, np.full(3, -40.0), FilterBankState.initial(2)
    )
    np.testing.assert_allclose(result.xi, -1.0)
