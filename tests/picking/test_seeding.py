"""Seeding on the reflector: snapping a click, seeds at a typed time or depth, raw-peak picks."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import SPEED_OF_LIGHT_M_PER_NS
from alps_app.picking.seeding import row_at_depth, row_at_twtt, snap_radius, snap_to_reflector
from alps_app.picking.tracer import trace_layer
from alps_app.synthetic import synthetic_firn


@pytest.fixture(scope="module")
def clean_firn():
    """Raw synthetic firn, well separated layers, little noise: the true peak rows are known."""
    return synthetic_firn(1024, 600, seed=3, layers=6, pairs=0, bursts=0, diffractions=0)


def test_click_far_above_a_layer_snaps_to_its_peak(clean_firn):
    rg, truth = clean_firn
    k, t = 2, 300
    peak = int(truth.peak_rows[k, t])
    # 12 rows above, as a click at full-file zoom lands (several samples per pixel)
    assert snap_to_reflector(rg.data, t, peak - 12, radius=16) == peak
    assert snap_to_reflector(rg.data, t, peak + 12, radius=16) == peak
    # a small radius does not reach it: the click stays off the peak
    assert snap_to_reflector(rg.data, t, peak - 12, radius=2) != peak


def test_polarity_selects_the_trough(clean_firn):
    rg, truth = clean_firn
    k, t = 2, 300
    peak = int(truth.peak_rows[k, t])
    trough = snap_to_reflector(rg.data, t, peak, radius=12, polarity=-1)
    # a Ricker wavelet's side lobes are 0.45 of its peak, about 0.27 periods from it
    period = 1000.0 / rg.frequency_mhz / rg.sample_interval_ns
    assert rg.data[trough, t] < 0
    assert 0.2 * period <= abs(trough - peak) <= 0.4 * period


def test_snap_radius_grows_with_the_zoom():
    assert snap_radius(0.5) == 2
    assert snap_radius(3.7) == 15  # four pixels of 3.7 samples
    assert snap_radius(3.7, pixels=2) == 8


def test_bad_clicks_raise(clean_firn):
    rg, _ = clean_firn
    with pytest.raises(ALPSParameterError, match="outside"):
        snap_to_reflector(rg.data, 10_000, 5, 4)
    with pytest.raises(ALPSParameterError, match="polarity"):
        snap_to_reflector(rg.data, 1, 5, 4, polarity=0)
    with pytest.raises(ALPSParameterError, match="radius"):
        snap_to_reflector(rg.data, 1, 5, -1)


def test_typed_time_and_depth_give_the_row(clean_firn):
    rg, _ = clean_firn
    # 20 ns two-way at 800/4096 ns per sample is row 102.4 -> 102
    assert row_at_twtt(rg, 20.0) == round(20.0 / rg.sample_interval_ns)
    depth = 20.0 * SPEED_OF_LIGHT_M_PER_NS / np.sqrt(rg.permittivity) / 2.0
    assert row_at_depth(rg, depth) == row_at_twtt(rg, 20.0)
    with pytest.raises(ALPSParameterError, match="outside the radargram"):
        row_at_twtt(rg, 1e6)


def test_global_picks_sit_on_the_raw_peak(clean_firn):
    """Median signed error at most 0.5 sample on clean layers (picks on the raw maximum)."""
    rg, truth = clean_firn
    errors = []
    for k in np.flatnonzero(truth.resolvable):
        seed = int(truth.peak_rows[k, 300])
        picks = trace_layer(rg.data, 300, seed, mode="global").picks
        errors.append(picks - truth.peak_rows[k])
    errors = np.concatenate(errors)
    assert abs(np.median(errors)) <= 0.5
    assert np.mean(np.abs(errors) <= 1) >= 0.97
