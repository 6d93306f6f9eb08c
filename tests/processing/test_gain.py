"""Automatic gain control and the point gain curve."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.processing import agc, point_gain


def rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x**2)))


def test_agc_flattens_a_decaying_signal(make_radargram):
    dt = 0.125
    t = np.arange(4000) * dt
    x = 100.0 * np.exp(-t / 60.0) * np.sin(2 * np.pi * 0.4 * t)  # 1/e every 60 ns
    out = agc(make_radargram(x, dt), window_ns=20.0).data[:, 0]
    early, late = slice(400, 800), slice(3000, 3400)
    assert rms(x[late]) / rms(x[early]) < 0.01
    # a running RMS over whole periods: the gained signal has unit RMS at every time
    assert rms(out[early]) == pytest.approx(1.0, rel=0.05)
    assert rms(out[late]) == pytest.approx(1.0, rel=0.05)


def test_agc_leaves_silence_silent(make_radargram):
    out = agc(make_radargram(np.zeros((100, 3)))).data
    assert np.all(out == 0)


def test_point_gain_interpolates_db_linearly(make_radargram):
    n = 101
    out = point_gain(make_radargram(np.ones(n)), gains_db=[0.0, 20.0]).data[:, 0]
    assert out[0] == pytest.approx(1.0)
    assert out[-1] == pytest.approx(10.0, rel=1e-6)
    assert out[50] == pytest.approx(10**0.5, rel=1e-6)  # 10 dB halfway


def test_eight_points_are_spread_over_the_trace(make_radargram):
    n = 701  # points every 100 rows
    gains = [0.0, 6.0, 12.0, 6.0, 0.0, 20.0, 40.0, 0.0]
    out = point_gain(make_radargram(np.ones(n)), gains_db=gains).data[:, 0]
    at_points = 20 * np.log10(out[::100])
    np.testing.assert_allclose(at_points, gains, atol=1e-4)


def test_auto_gain_equalises_the_points(make_radargram):
    n_points, n = 8, 701  # gain points every 100 rows
    rng = np.random.default_rng(2)
    level_db = -6.0 * np.arange(n_points)  # each point 6 dB weaker than the one above
    nearest_point = np.floor(np.arange(n) / 100.0 + 0.5).astype(int)  # ties go down the trace
    amp = 10 ** (level_db[nearest_point] / 20)
    data = amp[:, None] * np.sign(rng.normal(size=(n, 5)))
    rg = point_gain(make_radargram(data), n_points=n_points)
    np.testing.assert_allclose(rg.history[-1].params["derived_gains_db"], -level_db, atol=1e-4)
    # the gained data has the same amplitude at every gain point
    np.testing.assert_allclose(np.abs(rg.data[::100]), 1.0, rtol=1e-5)


@pytest.mark.parametrize("gains", [[3.0], "0 10", [0.0, float("nan")], 3.0, 6, True])
def test_bad_gain_curve_raises(make_radargram, gains):
    with pytest.raises(ALPSParameterError, match="gains_db"):
        point_gain(make_radargram(np.ones(10)), gains_db=gains)
