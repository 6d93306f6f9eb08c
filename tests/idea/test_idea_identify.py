"""Hypothesis identification (thesis section 7.2) on synthetic first-order systems."""

from __future__ import annotations

import numpy as np
import pytest

from rover_tools.errors import ParameterError
from rover_tools.idea.bank import IMMOBILIZATION, NOMINAL
from rover_tools.idea.identify import (
    Segment,
    fit_first_order,
    fit_percent,
    identify_bank,
    parse_segments,
    remove_duplicates,
    simulate,
)
from rover_tools.logs import RoverLog

PHI, GAMMA = 0.62, np.array([0.0025, 0.085])


def _excitation(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    steps = np.repeat(rng.uniform(0, 1, (n // 10 + 1, 2)), 10, axis=0)[:n]
    return steps * [60.0, 8.0]


def test_simulate_is_the_recursion():
    u = np.array([[0, 0], [10, 1], [20, 2]], dtype=float)
    x = simulate(0.5, np.array([0.1, 1.0]), 2.0, u)
    np.testing.assert_allclose(x, [2.0, 0.5 * 2 + 1 + 1, 0.5 * 3 + 2 + 2])


def test_fit_percent_limits():
    y = np.array([1.0, 2.0, 3.0, 4.0])
    assert fit_percent(y, y) == pytest.approx(100.0)
    assert fit_percent(y, np.full(4, y.mean())) == pytest.approx(0.0)


def test_least_squares_recovers_a_noise_free_system_exactly():
    u = _excitation(200, 1)
    x = simulate(PHI, GAMMA, 0.3, u)
    fit = fit_first_order(x, u, refine=False)
    assert fit.phi == pytest.approx(PHI, rel=1e-9)
    np.testing.assert_allclose(fit.gamma, GAMMA, rtol=1e-9)
    assert fit.fit_percent == pytest.approx(100.0)


def test_output_error_recovers_a_noisy_system_within_one_percent():
    u = _excitation(600, 2)
    x = simulate(PHI, GAMMA, 0.3, u)
    noisy = x + np.random.default_rng(3).normal(0, 0.01, x.size)
    fit = fit_first_order(noisy, u, refine=True)
    assert fit.phi == pytest.approx(PHI, rel=0.01)
    np.testing.assert_allclose(fit.gamma, GAMMA, rtol=0.01)
    assert fit.fit_percent > 95


def test_remove_duplicates():
    rows = np.array([[0.5, 0.002, 0.1], [0.501, 0.002, 0.1001], [0.9, -0.004, 0.01]])
    np.testing.assert_array_equal(remove_duplicates(rows, 0.05), [0, 2])
    np.testing.assert_array_equal(remove_duplicates(rows, 0.0), [0, 1, 2])


def _two_regime_log() -> RoverLog:
    n = 400
    u = _excitation(n, 4)
    immobile = (0.98, np.array([-0.004, 0.012]))
    x = np.concatenate([simulate(PHI, GAMMA, 0.0, u[:200]), simulate(*immobile, 0.0, u[200:])])
    return RoverLog(
        t=np.arange(n) * 0.1,
        v_x=x,
        wheel_speed=np.repeat(u[:, 1:2], 4, axis=1),
        torque=np.repeat(u[:, :1], 4, axis=1),
        events={"start": 200},
        source="two regimes",
    )


def test_identify_bank_groups_and_merges_identical_wheels():
    log = _two_regime_log()
    segments = parse_segments("nominal:0:start,immobilization:start:400", log)
    assert segments == [Segment(NOMINAL, 0, 200), Segment(IMMOBILIZATION, 200, 400)]
    bank = identify_bank([log], [segments], refine=False)
    assert (bank.n_nominal, bank.n_immobilization) == (1, 1)
    np.testing.assert_allclose(bank.phi, [PHI, 0.98], rtol=1e-6)
    np.testing.assert_allclose(bank.gamma[1], [-0.004, 0.012], rtol=1e-6)


def test_parse_segments_offsets_and_errors():
    log = _two_regime_log()
    assert parse_segments("imm:start-20:start+5", log) == [Segment(IMMOBILIZATION, 180, 205)]
    for spec, reason in [
        ("", "no segment"),
        ("nominal:0", "GROUP:START:STOP"),
        ("fast:0:10", "group"),
        ("nominal:0:stop", "no event"),
        ("nominal:50:10", "not within"),
        ("nominal:a b:10", "cannot read"),
    ]:
        with pytest.raises(ParameterError, match=reason):
            parse_segments(spec, log)
