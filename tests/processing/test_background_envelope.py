"""Background removal and Hilbert envelope against analytic expectations."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.processing import background_removal, envelope
from alps_app.synthetic import ricker


@pytest.mark.parametrize("n_traces, window", [(800, 501), (300, 501), (50, 7), (1, 501)])
def test_constant_background_is_removed_exactly(make_radargram, n_traces, window):
    rng = np.random.default_rng(0)
    trace = rng.normal(size=256) * 1000.0
    data = np.repeat(trace[:, None], n_traces, axis=1)
    out = background_removal(make_radargram(data), window=window).data
    assert np.max(np.abs(out)) < 1e-6 * np.max(np.abs(trace)) * 10


def test_spike_keeps_all_but_its_share_of_the_mean(make_radargram):
    data = np.zeros((10, 1001))
    data[:, 500] = 1.0
    out = background_removal(make_radargram(data), window=501).data
    np.testing.assert_allclose(out[:, 500], 1.0 - 1.0 / 501, rtol=1e-6)
    # traces within the window of the spike see -1/501, traces further away nothing
    np.testing.assert_allclose(out[:, 250], -1.0 / 501, rtol=1e-5)
    np.testing.assert_allclose(out[:, 249], 0.0, atol=1e-7)


def test_edges_use_the_traces_available(make_radargram):
    data = np.zeros((4, 100))
    data[:, 0] = 1.0
    out = background_removal(make_radargram(data), window=21).data
    # at trace 0 the window holds traces 0..10: 11 traces
    np.testing.assert_allclose(out[:, 0], 1.0 - 1.0 / 11, rtol=1e-5)


def test_whole_profile_window_removes_mean_trace(make_radargram):
    rng = np.random.default_rng(1)
    data = rng.normal(size=(32, 40))
    out = background_removal(make_radargram(data), window=501).data
    np.testing.assert_allclose(out, data - data.mean(axis=1, keepdims=True), atol=1e-5)


@pytest.mark.parametrize("window", [0, 500, 2.5, "501"])
def test_bad_window_raises(make_radargram, window):
    with pytest.raises(ALPSParameterError, match="window"):
        background_removal(make_radargram(np.ones((4, 4))), window=window)


def test_envelope_of_modulated_carrier_is_the_modulation(make_radargram):
    dt = 0.125
    t = np.arange(2000) * dt  # 250 ns: whole periods of 400 MHz and 20 MHz
    modulation = 1.0 + 0.5 * np.cos(2 * np.pi * 0.020 * t)
    carrier = np.cos(2 * np.pi * 0.400 * t)
    data = np.stack([modulation * carrier, 3.0 * modulation * carrier], axis=1)
    out = envelope(make_radargram(data, dt)).data
    np.testing.assert_allclose(out[:, 0], modulation, atol=1e-3)
    np.testing.assert_allclose(out[:, 1], 3.0 * modulation, atol=3e-3)
    assert out.dtype == np.float32


def test_envelope_peak_stays_on_wavelet_centre(make_radargram):
    dt = 0.1953125
    rows = np.arange(1024)
    data = np.stack([ricker((rows - c) * dt, 400.0) for c in (300, 301, 700)], axis=1)
    out = envelope(make_radargram(data, dt)).data
    assert list(np.argmax(out, axis=0)) == [300, 301, 700]
    assert envelope(make_radargram(data, dt)).history[-1].name == "envelope"
