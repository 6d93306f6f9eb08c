"""Distance normalisation, stacking and crops: operations along the track."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import EARTH_RADIUS_M
from alps_app.processing import crop_distance, crop_time, distance_normalise, stack


def meridian_track(distance_m: np.ndarray, lat0: float = 75.0, lon0: float = -36.0):
    """Positions at the given distances due north along a meridian (haversine-exact)."""
    return lat0 + np.degrees(np.asarray(distance_m) / EARTH_RADIUS_M), np.full(
        len(distance_m), lon0
    )


def test_regular_track_gives_one_station_per_spacing(make_radargram):
    dist = np.arange(101.0)  # one trace per metre over 100 m
    lat, lon = meridian_track(dist)
    data = np.tile(np.arange(101.0), (3, 1))  # every trace holds its own index
    out = distance_normalise(make_radargram(data, lat=lat, lon=lon), spacing_m=5.0)
    assert out.n_traces == 21  # stations at 0, 5, ..., 100 m
    np.testing.assert_allclose(out.distance, np.arange(0.0, 101.0, 5.0))
    # interior stations average the 5 traces within +/- 2.5 m: the mean is the centre trace
    np.testing.assert_allclose(out.data[0, 1:-1], np.arange(5.0, 100.0, 5.0), atol=1e-4)
    assert out.data[0, 0] == pytest.approx(1.0)  # traces 0, 1, 2
    assert out.data[0, -1] == pytest.approx(99.0)  # traces 98, 99, 100
    np.testing.assert_allclose(out.lat[1:-1], lat[5:100:5], atol=1e-9)
    assert out.scans_per_m == pytest.approx(0.2)


def test_variable_speed_averages_what_falls_in_each_window(make_radargram):
    # dense traces (0.5 m apart) for 20 m, then sparse ones (2 m apart), none on a window edge
    dist = np.concatenate([[0.0], np.arange(0.25, 20.0, 0.5), np.arange(20.5, 60.0, 2.0)])
    lat, lon = meridian_track(dist)
    values = dist**2
    out = distance_normalise(make_radargram(values[None, :], lat=lat, lon=lon), spacing_m=10.0)
    for k, station in enumerate(out.distance):
        inside = (dist >= station - 5.0) & (dist < station + 5.0)
        assert out.data[0, k] == pytest.approx(values[inside].mean(), rel=1e-5)


def test_station_without_traces_takes_the_nearest(make_radargram):
    dist = np.array([0.0, 1.0, 2.0, 30.0, 31.0])
    lat, lon = meridian_track(dist)
    out = distance_normalise(make_radargram(dist[None, :], lat=lat, lon=lon), spacing_m=10.0)
    np.testing.assert_allclose(out.distance, [0.0, 10.0, 20.0, 30.0])
    np.testing.assert_allclose(out.data[0], [1.0, 2.0, 30.0, 30.5], atol=1e-5)


def test_traces_without_positions_are_left_out(make_radargram):
    dist = np.arange(20.0)
    lat, lon = meridian_track(dist)
    lat[5] = np.nan
    data = np.ones((2, 20))
    data[:, 5] = 1000.0
    out = distance_normalise(make_radargram(data, lat=lat, lon=lon), spacing_m=5.0)
    np.testing.assert_allclose(out.data, 1.0)


def test_distance_normalisation_without_gps_raises(make_radargram):
    with pytest.raises(ALPSParameterError, match="GPS"):
        distance_normalise(make_radargram(np.ones((4, 10))))


def test_stack_averages_groups_and_keeps_the_remainder(make_radargram):
    data = np.arange(2 * 10, dtype=float).reshape(2, 10)
    lat = np.linspace(70.0, 71.0, 10)
    out = stack(make_radargram(data, lat=lat, lon=np.zeros(10), scans_per_m=1.0), factor=3)
    expected = np.stack(
        [data[:, 0:3].mean(1), data[:, 3:6].mean(1), data[:, 6:9].mean(1), data[:, 9]], 1
    )
    np.testing.assert_allclose(out.data, expected)
    np.testing.assert_allclose(out.lat, [lat[0:3].mean(), lat[3:6].mean(), lat[6:9].mean(), lat[9]])
    assert out.scans_per_m == pytest.approx(1.0 / 3)
    assert out.history[-1].params == {"factor": 3}


def test_stacking_reduces_incoherent_noise(make_radargram):
    rng = np.random.default_rng(3)
    noise = rng.normal(size=(200, 7000))
    out = stack(make_radargram(noise), factor=7).data
    assert np.std(out) == pytest.approx(1 / np.sqrt(7), rel=0.02)


def test_crop_time_keeps_the_time_axis(make_radargram):
    rg = make_radargram(np.arange(100.0), dt_ns=0.5, time_zero_sample=10.0, first_sample=1)
    out = crop_time(rg, start_ns=5.0, end_ns=20.0)
    np.testing.assert_allclose(out.twtt_ns(), np.arange(5.0, 20.01, 0.5))
    # the retained rows hold the same samples as before
    np.testing.assert_allclose(out.data[:, 0], rg.data[20:51, 0])
    assert out.first_sample == 1 + 20
    by_rows = crop_time(rg, start_row=20, end_row=51)
    np.testing.assert_array_equal(by_rows.data, out.data)


def test_crop_distance_by_metres_and_traces(make_radargram):
    dist = np.arange(50.0) * 2.0
    data = np.tile(np.arange(50.0), (2, 1))
    rg = make_radargram(data, distance=dist)
    out = crop_distance(rg, start_m=10.0, end_m=20.0)
    np.testing.assert_allclose(out.distance, [10.0, 12.0, 14.0, 16.0, 18.0, 20.0])
    np.testing.assert_allclose(out.data[0], np.arange(5.0, 11.0))
    np.testing.assert_array_equal(crop_distance(rg, start_trace=5, end_trace=11).data, out.data)


def test_empty_crops_raise(make_radargram):
    rg = make_radargram(np.ones((10, 10)))
    with pytest.raises(ALPSParameterError, match="no rows"):
        crop_time(rg, start_row=8, end_row=2)
    with pytest.raises(ALPSParameterError, match="positions"):
        crop_distance(rg, start_m=3.0)
    with pytest.raises(ALPSParameterError, match="either"):
        crop_time(rg, start_ns=1.0, start_row=2)
