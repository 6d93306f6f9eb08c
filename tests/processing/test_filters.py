"""Band-pass and dewow against analytic responses."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.processing import agc, bandpass, dewow

DT_NS = 0.125  # 8 GHz sampling
N = 4000  # 500 ns


def sinusoid(f_mhz: float, n: int = N, dt_ns: float = DT_NS) -> np.ndarray:
    t = np.arange(n) * dt_ns
    return np.sin(2 * np.pi * f_mhz * 1e-3 * t)


def butterworth_bandpass_gain(f_mhz, low, high, order, fs_mhz):
    """Analytic |H| of the bilinear-transformed analogue Butterworth band-pass (pre-warped)."""

    def warp(f):
        return 2 * fs_mhz * np.tan(np.pi * f / fs_mhz)

    w, w1, w2 = warp(f_mhz), warp(low), warp(high)
    x = (w**2 - w1 * w2) / (w * (w2 - w1))
    return 1.0 / np.sqrt(1.0 + x ** (2 * order))


def interior_amplitude(x: np.ndarray) -> float:
    core = x[N // 4 : 3 * N // 4]
    return float(np.sqrt(2.0 * np.mean(core**2)))


@pytest.mark.parametrize("f_mhz", [330.0, 400.0, 450.0])
def test_in_band_sinusoid_keeps_amplitude_and_phase(make_radargram, f_mhz):
    x = sinusoid(f_mhz)
    out = bandpass(make_radargram(x, DT_NS)).data[:, 0]
    assert interior_amplitude(out) == pytest.approx(1.0, rel=0.02)
    core = slice(N // 4, 3 * N // 4)
    # zero phase: the output matches the input sample by sample, no time shift
    assert np.max(np.abs(out[core] - x[core])) < 0.03
    lags = np.arange(-9, 10)  # less than half a period at 450 MHz
    xc = [np.dot(out[core], np.roll(x, k)[core]) for k in lags]
    assert lags[int(np.argmax(xc))] == 0


@pytest.mark.parametrize("f_mhz", [50.0, 100.0, 150.0, 250.0, 550.0, 800.0, 1500.0])
def test_response_is_squared_butterworth(make_radargram, f_mhz):
    out = bandpass(make_radargram(sinusoid(f_mhz), DT_NS), 250.0, 550.0, order=4).data[:, 0]
    expected = butterworth_bandpass_gain(f_mhz, 250.0, 550.0, 4, 1000.0 / DT_NS) ** 2
    assert interior_amplitude(out) == pytest.approx(expected, rel=0.02, abs=2e-3)


def test_out_of_band_is_attenuated(make_radargram):
    for f_mhz in (50.0, 1500.0):
        out = bandpass(make_radargram(sinusoid(f_mhz), DT_NS)).data[:, 0]
        assert interior_amplitude(out) < 0.01


def test_bandpass_acts_on_every_trace_alike(make_radargram):
    x = sinusoid(400.0)
    data = np.stack([x, 2 * x, -x], axis=1)
    out = bandpass(make_radargram(data, DT_NS)).data
    np.testing.assert_allclose(out[:, 1], 2 * out[:, 0], atol=1e-5)
    np.testing.assert_allclose(out[:, 2], -out[:, 0], atol=1e-5)
    assert out.dtype == np.float32


@pytest.mark.parametrize("low, high", [(550.0, 250.0), (250.0, 5000.0), (0.0, 300.0)])
def test_bad_corners_raise(make_radargram, low, high):
    with pytest.raises(ALPSParameterError, match="mhz"):
        bandpass(make_radargram(sinusoid(400.0), DT_NS), low, high)


def test_dewow_removes_offset_and_keeps_carrier(make_radargram):
    x = sinusoid(400.0)  # period 20 rows; a 5 ns window is exactly two periods
    out = dewow(make_radargram(x + 3.0, DT_NS), window_ns=5.0).data[:, 0]
    core = slice(100, N - 100)
    np.testing.assert_allclose(out[core], x[core], atol=1e-4)


def test_history_records_parameters(make_radargram):
    rg = bandpass(make_radargram(sinusoid(400.0), DT_NS), 300.0, 500.0, order=3)
    assert rg.history[-1].name == "bandpass"
    assert rg.history[-1].params == {"low_mhz": 300.0, "high_mhz": 500.0, "order": 3}


def test_too_short_traces_raise(make_radargram):
    with pytest.raises(ALPSParameterError, match="longer than"):
        bandpass(make_radargram(sinusoid(400.0, n=20), DT_NS))


@pytest.mark.parametrize("step", [dewow, agc])
def test_time_window_longer_than_the_trace_is_cut_to_the_trace(make_radargram, step):
    rng = np.random.default_rng(3)
    rg = make_radargram(rng.normal(size=(64, 3)), DT_NS)  # 64 rows: 8 ns
    whole = step(rg, window_ns=64 * DT_NS).data
    np.testing.assert_array_equal(step(rg, window_ns=1e9).data, whole)
