"""The surface (direct-wave) pick per trace and the times measured from it."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.io import read_radargram
from alps_app.processing import time_zero
from alps_app.processing.surface import (
    detect_surface_rows,
    surface_rows,
    twtt_below_surface_ns,
)


def _sloping_surface(make_radargram):
    rng = np.random.default_rng(0)
    data = 500.0 + rng.normal(0.0, 1.0, (300, 40))
    rise = 50 + np.arange(40) // 4  # the antenna height changes along the line
    for t, r in enumerate(rise):
        data[r : r + 3, t] += [800.0, -900.0, 600.0]
    return make_radargram(data, dt_ns=0.5, permittivity=4.0), rise


def test_surface_follows_the_direct_wave_trace_by_trace(make_radargram):
    rg, rise = _sloping_surface(make_radargram)
    np.testing.assert_array_equal(detect_surface_rows(rg), rise)


def test_times_are_measured_from_the_surface(make_radargram):
    rg, rise = _sloping_surface(make_radargram)
    surface = surface_rows(rg)
    rows = rise + 20
    twtt = twtt_below_surface_ns(rows, surface, rg.sample_interval_ns)
    np.testing.assert_allclose(twtt, 10.0)  # 20 rows of 0.5 ns below the surface
    # c / (2 sqrt(4)) = 0.0749 m/ns
    assert np.isnan(twtt_below_surface_ns(np.array([-1]), surface, 0.5, np.array([3])))[0]


def test_a_picked_surface_overrides_the_detection(make_radargram):
    rg, rise = _sloping_surface(make_radargram)
    picked = np.full(rg.n_traces, -1.0)
    picked[5] = 77.0
    out = surface_rows(rg, picked)
    assert out[5] == 77.0 and out[6] == rise[6]


def test_time_zero_corrected_data_have_their_surface_at_time_zero(make_radargram):
    rg, _ = _sloping_surface(make_radargram)
    corrected = time_zero(rg, sample=50.0, offset_ns=0.25)
    np.testing.assert_allclose(detect_surface_rows(corrected), corrected.time_zero_sample)


@pytest.mark.shared
def test_real_dzt_surface_is_the_direct_wave_not_row_0(shared_data):
    rg = read_radargram(shared_data / "impdar_gssi" / "test_gssi.DZT")
    surface = detect_surface_rows(rg)
    # the air gap: rows 1..~200 hold only noise of a few hundred counts around the DC offset
    centred = np.abs(rg.data - np.median(rg.data, axis=0))
    assert 150 < np.median(surface) < 260
    for t in (0, rg.n_traces // 2, rg.n_traces - 1):
        s = int(surface[t])
        assert centred[5 : s - 2, t].max() < 0.05 * centred[s : s + 20, t].max()
