"""Hypothesis identification (thesis section 7.2) on synthetic first-order systems."""

from __future__ import annotations

import numpy as np
import pytest

from rover_tools.errors import ParameterError
from rover_tools.idea.bank import IMMOBILIZATION, NOMINAL, default_bank
from rover_tools.idea.compare import compare_banks
from rover_tools.idea.identify import (
    Segment,
    auto_segments,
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


def test_constrained_fit_stays_within_its_groups_bounds():
    """An unstable system (phi = 1.05) and a torque that slows it: the constrained nominal fit
    keeps 0 < phi <= 1 and positive Gammas, the immobilization fit a negative torque gain."""
    u = _excitation(200, 5)
    x = simulate(1.05, np.array([-0.001, 0.02]), 0.2, u)
    free = fit_first_order(x, u)
    assert free.phi > 1
    nominal = fit_first_order(x, u, group=NOMINAL)
    assert 0 < nominal.phi <= 1 and np.all(nominal.gamma > 0)
    stuck = fit_first_order(x, u, group=IMMOBILIZATION)
    assert 0 < stuck.phi <= 1 and stuck.gamma[0] < 0


def test_auto_segments_follow_the_documented_rule():
    n = 300
    v = np.concatenate([np.linspace(0, 1.5, 30), np.full(170, 1.5), np.linspace(1.5, 0, 40)])
    v = np.concatenate([v, np.zeros(n - v.size)])
    log = RoverLog(
        t=np.arange(n) * 0.1,
        v_x=v,
        wheel_speed=np.ones((n, 4)),
        torque=np.ones((n, 4)),
        events={"start": 200, "stop": 240},
    )
    nominal, immobilization = auto_segments(log)
    ramp_end = int(np.argmax(v >= 0.9 * 1.5))
    assert (nominal.group, nominal.start, nominal.stop) == (NOMINAL, 0, ramp_end + 50)
    assert not nominal.mean_wheels
    assert (immobilization.start, immobilization.stop) == (200, 241)
    assert immobilization.mean_wheels
    with pytest.raises(ParameterError, match="start and stop"):
        auto_segments(RoverLog(t=log.t, v_x=v, wheel_speed=log.wheel_speed, torque=log.torque))


@pytest.mark.shared
def test_identification_from_the_site1_logs_recovers_the_published_bank(frostyboy_logs):
    """Acceptance: only 0 < Phi <= 1 and the published sign pattern (nominal Gamma_1 > 0,
    immobilization Gamma_1 < 0); replaying the nine logs with the bank finds at least 8 of
    their final published detections within 2 samples, as the published bank does (9)."""
    logs = list(frostyboy_logs.values())
    bank = identify_bank(logs, [auto_segments(log) for log in logs])
    assert np.all((bank.phi > 0) & (bank.phi <= 1))
    nominal = np.array(bank.groups) == NOMINAL
    assert np.all(bank.gamma[nominal, 0] > 0) and np.all(bank.gamma[nominal, 1] > 0)
    assert np.all(bank.gamma[~nominal, 0] < 0)
    published = default_bank()
    assert np.all(published.gamma[: published.n_nominal, 0] > 0)
    assert np.all(published.gamma[published.n_nominal :, 0] < 0)
    comparison = compare_banks(bank, published, logs)
    assert comparison.found("identified") >= 8
    assert comparison.found("reference") >= comparison.found("identified") - 1
    assert comparison.agreeing >= 8
    report = comparison.as_dict()
    assert len(report["hypotheses"]) == bank.size
    assert report["summary"]["max_distance"] < 1.0


def test_a_bank_compared_with_itself_agrees_everywhere(sample_logs):
    bank = default_bank()
    logs = list(sample_logs.values())
    comparison = compare_banks(bank, bank, logs)
    assert all(h.distance == 0 and h.reference_index == h.index for h in comparison.hypotheses)
    assert comparison.agreeing == sum(a.reference is not None for a in comparison.logs)
