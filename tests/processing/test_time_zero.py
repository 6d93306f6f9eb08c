"""Time-zero correction: surface row, antenna offset and bookkeeping of the rows removed."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.processing import time_zero
from alps_app.synthetic import ricker, synthetic_firn


def direct_wave_data(rise_row: int = 50, n: int = 400, n_traces: int = 6) -> np.ndarray:
    data = np.full((n, n_traces), 100.0)  # DC offset of raw data
    data[rise_row : rise_row + 10] += 50.0
    data[rise_row + 10 : rise_row + 20] -= 50.0
    return data


def test_surface_is_the_offset_before_the_rise(make_radargram):
    rg = make_radargram(direct_wave_data(50), dt_ns=0.1, first_sample=1)
    out = time_zero(rg, offset_ns=0.53)
    # surface at row 50 - 5.3 = 44.7: 44 rows cropped, 0.7 rows of fraction remain
    assert out.n_samples == 400 - 44
    assert out.time_zero_sample == pytest.approx(0.7)
    assert out.first_sample == 1 + 44
    assert float(out.twtt_ns(50 - 44)) == pytest.approx(0.53)
    np.testing.assert_array_equal(out.data, rg.data[44:])
    assert out.history[-1].params["derived_rise_row"] == 50


def test_given_sample_overrides_detection(make_radargram):
    rg = make_radargram(direct_wave_data(50), dt_ns=0.1)
    out = time_zero(rg, sample=30)
    assert out.n_samples == 370 and out.time_zero_sample == 0
    assert out.history[-1].params == {"offset_ns": 0.0, "sample": 30.0}


def test_time_zero_outside_the_trace_raises(make_radargram):
    rg = make_radargram(direct_wave_data(3), dt_ns=0.1)
    with pytest.raises(ALPSParameterError, match="outside"):
        time_zero(rg, offset_ns=0.53)


def test_constant_data_has_no_first_break(make_radargram):
    with pytest.raises(ALPSParameterError, match="first break"):
        time_zero(make_radargram(np.ones((50, 3))))


def test_detects_the_direct_wave_of_synthetic_data():
    rg, _ = synthetic_firn(1024, 200, seed=5, direct_row=60.0)
    out = time_zero(rg)
    rise = out.history[-1].params["derived_rise_row"]
    # the direct wave is a Ricker centred on row 60: its first break is the first row where
    # the wavelet (its leading side lobe included) reaches 20 % of the peak
    rows = np.arange(30, 61)
    wavelet = np.abs(ricker((rows - 60.0) * rg.sample_interval_ns, 400.0))
    first_above = int(rows[np.argmax(wavelet >= 0.2)])
    assert abs(rise - first_above) <= 1
