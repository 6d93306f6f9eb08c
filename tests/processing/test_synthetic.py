"""The synthetic firn generator: determinism, truth on maxima, continuity of a transect."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.io.radargram import haversine_m
from alps_app.processing import envelope
from alps_app.synthetic import (
    peak_rows,
    ricker,
    synthetic_firn,
    synthetic_radargram,
    synthetic_transect,
)


def test_ricker_main_lobe_is_a_positive_maximum_at_zero():
    t = np.linspace(-3, 3, 6001)
    w = ricker(t, 400.0)
    assert w[3000] == 1.0 and np.argmax(w) == 3000
    # zero crossings at t = +/- 1 / (sqrt(2) pi f)
    crossing = 1.0 / (np.sqrt(2) * np.pi * 0.4)
    assert ricker(np.array([crossing]), 400.0)[0] == pytest.approx(0.0, abs=1e-12)
    assert np.sum(w) * (t[1] - t[0]) == pytest.approx(0.0, abs=1e-4)  # zero mean


def test_same_seed_same_radargram_other_seed_other():
    a, ta = synthetic_radargram(512, 300, seed=4)
    b, tb = synthetic_radargram(512, 300, seed=4)
    c, _ = synthetic_radargram(512, 300, seed=5)
    np.testing.assert_array_equal(a.data, b.data)
    np.testing.assert_array_equal(ta, tb)
    np.testing.assert_array_equal(a.lat, b.lat)
    assert not np.array_equal(a.data, c.data)
    assert ta.shape == (12, 300)
    assert a.data.dtype == np.float32 and a.data.shape == (512, 300)


def test_noise_free_maxima_are_on_the_truth():
    rg, layers = synthetic_firn(1024, 400, seed=6, noise=0.0, diffractions=0, bursts=0)
    # each layer is the positive maximum of its neighbourhood, on the row nearest its centre
    assert np.all(np.abs(layers.peak_rows - layers.rows) <= 1.0)
    assert np.mean(layers.peak_rows == np.round(layers.rows)) > 0.99
    np.testing.assert_array_equal(peak_rows(rg.data, layers.rows), layers.peak_rows)
    cols = np.arange(rg.n_traces)
    for r in layers.peak_rows:
        assert np.all(rg.data[r, cols] > rg.data[r - 1, cols])
        assert np.all(rg.data[r, cols] >= rg.data[r + 1, cols])


def test_truth_survives_an_envelope():
    rg, layers = synthetic_firn(1024, 400, seed=7, noise=0.0, diffractions=0, bursts=0)
    env = envelope(rg).data
    found = peak_rows(env, layers.rows, half_window=3)
    ok = layers.resolvable
    assert ok.sum() >= 3
    assert np.mean(np.abs(found[ok] - layers.rows[ok]) <= 1.0) > 0.99


def test_noisy_data_keeps_resolvable_layers_on_maxima():
    rg, layers = synthetic_firn(2048, 1000, seed=8)
    near = np.abs(peak_rows(rg.data, layers.rows) - layers.peak_rows) <= 1
    assert near[layers.resolvable].mean() > 0.97
    assert near[~layers.resolvable].mean() < near[layers.resolvable].mean()


def test_layer_geometry_is_firn_like():
    _, layers = synthetic_firn(2048, 2000, seed=9, layers=12, pairs=3)
    rows = layers.rows
    assert np.all(np.diff(rows, axis=0) > 0)  # ordered, never crossing
    gaps = np.diff(rows, axis=0).min(axis=1)
    tight = np.sort(gaps)[:3]
    assert np.all((tight >= 10.0) & (tight <= 30.0))  # three tight pairs
    assert np.abs(np.diff(rows, axis=1)).max() < 1.0  # smooth: < 1 row per trace
    assert np.ptp(rows, axis=1).min() > 5.0  # yet undulating
    amp = layers.amplitude
    assert np.all(amp > 0) and np.all(amp.max(1) / amp.min(1) > 1.2)  # varies along track
    assert not layers.resolvable[np.argsort(gaps)[:1]].any()  # 10-15 row pairs are not


def test_gps_track_speed_and_site():
    rg, _ = synthetic_radargram(512, 3000, seed=10, scans_per_s=1.5)
    step = haversine_m(rg.lat[:-1], rg.lon[:-1], rg.lat[1:], rg.lon[1:])
    speed = step * 1.5
    assert speed.min() >= 0.99 * 0.45 * 4.6 and speed.max() <= 1.01 * 1.55 * 4.6
    assert speed.mean() == pytest.approx(4.6, rel=0.15)
    assert rg.lat.min() > 70 and rg.lat.max() < 80
    np.testing.assert_allclose(np.diff(rg.trace_time), 1 / 1.5, atol=1e-6)


def test_without_gps():
    rg, _ = synthetic_radargram(512, 50, seed=1, gps=False)
    assert not rg.has_gps


def test_transect_files_continue_each_other():
    files, truths = synthetic_transect(3, 512, 200, seed=12)
    whole, truth = synthetic_firn(512, 600, seed=12)
    np.testing.assert_array_equal(np.concatenate([f.data for f in files], axis=1), whole.data)
    np.testing.assert_array_equal(np.concatenate([t.rows for t in truths], axis=1), truth.rows)
    for a, b in zip(truths[:-1], truths[1:]):
        assert np.all(np.abs(b.rows[:, 0] - a.rows[:, -1]) < 1.0)
    assert files[1].trace_time[0] > files[0].trace_time[-1]


def test_close_firn_is_deterministic_with_close_conformal_layers():
    from alps_app.synthetic import CLOSE_GAP_ROWS, synthetic_close_firn

    rg, truth = synthetic_close_firn(1024, 600, seed=4)
    again, same = synthetic_close_firn(1024, 600, seed=4)
    np.testing.assert_array_equal(rg.data, again.data)
    np.testing.assert_array_equal(truth.peak_rows, same.peak_rows)
    gaps = np.diff(truth.rows, axis=0)
    assert (gaps >= CLOSE_GAP_ROWS[0] - 1e-9).all()  # never closer than 10 rows, never crossing
    close = gaps.max(axis=1) <= CLOSE_GAP_ROWS[1]
    assert close.sum() >= truth.n_layers // 3  # most layers sit in close groups
    # steep sections: ramps of 0.3-1.5 rows per trace (plus the undulation)
    slope = np.abs(np.diff(truth.rows, axis=1)).max()
    assert 0.5 <= slope <= 2.0
    # fading: some layer drops to below 40 % of its median amplitude somewhere
    fade = truth.amplitude.min(axis=1) / np.median(truth.amplitude, axis=1)
    assert (fade < 0.4).any()
