"""Seeding on the reflector: snapping a click, seeds at a typed time or depth, raw-peak picks."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.depth import ConstantPermittivity, DensityDepthModel
from alps_app.depth.density import ExponentialDensity
from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import SPEED_OF_LIGHT_M_PER_NS
from alps_app.picking.layers import LayerSet, RadargramRef
from alps_app.picking.seeding import (
    row_at_depth,
    row_at_twtt,
    snap_radius,
    snap_to_reflector,
    typed_seed,
)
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


def test_typed_time_and_depth_count_from_the_surface(clean_firn):
    rg, _ = clean_firn
    surface = np.full(rg.n_traces, 37.0)  # a surface pick 37 rows down
    layerset = LayerSet(RadargramRef.from_radargram(rg, surface_row=surface), radargram=rg)
    dt = rg.sample_interval_ns
    # 20 ns below the surface: 20 / dt rows below row 37
    assert row_at_twtt(layerset, 300, 20.0) == round(37 + 20.0 / dt)
    # constant permittivity 3.0: z = t c / (2 sqrt(3)), so 5 m is 2 * 5 * sqrt(3) / c ns down
    layerset.chosen_depth_model = ConstantPermittivity(3.0)
    twtt = 2 * 5.0 * np.sqrt(3.0) / SPEED_OF_LIGHT_M_PER_NS
    assert row_at_depth(layerset, 300, 5.0) == round(37 + twtt / dt)
    with pytest.raises(ALPSParameterError, match="outside"):
        row_at_twtt(layerset, 300, 1e6)
    with pytest.raises(ALPSParameterError, match="outside trace 300"):
        row_at_depth(layerset, 300, -1.0)
    with pytest.raises(ALPSParameterError, match="trace 5000"):
        row_at_depth(layerset, 5000, 1.0)


def test_typed_depth_goes_through_a_density_model(clean_firn):
    rg, _ = clean_firn
    layerset = LayerSet(radargram=rg)
    model = DensityDepthModel(ExponentialDensity(350.0, 30.0))
    layerset.chosen_depth_model = model
    row = row_at_depth(layerset, 100, 12.0)
    # the row's depth through the model is the typed one, within half a sample
    near = layerset.depth_m(np.array([row - 0.5, row + 0.5]), np.array([100, 100]))
    assert near[0] <= 12.0 <= near[1]
    constant = LayerSet(radargram=rg)
    assert row_at_depth(constant, 100, 12.0) != row, "the depth model is used"


def test_typed_seed_snaps_to_the_reflector(clean_firn):
    rg, truth = clean_firn
    layerset = LayerSet(radargram=rg)
    k, t = 2, 300
    peak = int(truth.peak_rows[k, t])
    twtt = float(layerset.ref.twtt_below_surface_ns(np.array([peak - 3]), np.array([t]))[0])
    assert typed_seed(layerset, t, twtt, "twtt", radius=6) == (t, peak)
    depth = float(layerset.depth_m(np.array([peak + 2]), np.array([t]))[0])
    assert typed_seed(layerset, t, depth, "depth", radius=6) == (t, peak)
    with pytest.raises(ALPSParameterError, match="depth or a twtt"):
        typed_seed(layerset, t, 1.0, "sample", radius=2)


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
