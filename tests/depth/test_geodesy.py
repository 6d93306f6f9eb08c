"""Geodesic distance and projected coordinates through pyproj."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.geodesy import (
    along_track_distance_m,
    crs_code,
    geodesic_distance_m,
    project,
    resolve_crs,
)

A, F = 6_378_137.0, 1 / 298.257223563  # WGS84
E2 = F * (2 - F)


def test_geodesic_distance_along_the_equator_and_a_meridian():
    # one degree of the equator is a * pi / 180 on the ellipsoid
    assert geodesic_distance_m(0, 10, 0, 11) == pytest.approx(A * np.pi / 180, rel=1e-12)
    # a short step along a meridian: the meridional radius of curvature at the mid latitude
    m = A * (1 - E2) / (1 - E2 * np.sin(np.radians(72.0005)) ** 2) ** 1.5
    assert geodesic_distance_m(72.0, -38, 72.001, -38) == pytest.approx(
        np.radians(0.001) * m, rel=1e-8
    )


def test_along_track_distance_carries_over_gps_gaps():
    lat = np.array([72.0, 72.001, np.nan, 72.002])
    d = along_track_distance_m(lat, np.full(4, -38.0))
    assert d[0] == 0 and np.isnan(d[2])
    assert d[3] == pytest.approx(geodesic_distance_m(72.0, -38, 72.002, -38), rel=1e-9)


@pytest.mark.parametrize(
    ("lat", "lon", "code"),
    [
        (72.5, -38.5, "EPSG:3413"),  # Greenland summit
        (-75.1, 123.3, "EPSG:3031"),  # Dome C
        (46.5, 8.0, "EPSG:32632"),  # the Alps: UTM 32 N
        (-45.0, 170.0, "EPSG:32759"),  # New Zealand: UTM 59 S
    ],
)
def test_auto_crs(lat, lon, code):
    lats, lons = np.full(3, lat) + [0, 0.01, np.nan], np.full(3, lon)
    assert crs_code(resolve_crs("auto", lats, lons)) == code


def test_polar_stereographic_coordinates():
    crs = resolve_crs("EPSG:3413", np.zeros(0), np.zeros(0))
    # the pole is the origin, and the central meridian (45 W) points along -y
    x, y = project(crs, np.array([90.0, 70.0]), np.array([0.0, -45.0]))
    assert abs(x[0]) < 1e-6 and abs(y[0]) < 1e-6
    assert abs(x[1]) < 1e-6 and y[1] < -2e6
    x, y = project(crs, np.array([np.nan]), np.array([0.0]))
    assert np.isnan(x[0])


@pytest.mark.parametrize("spec", ["EPSG:999999", "not a crs"])
def test_unknown_crs_is_a_one_line_error(spec):
    with pytest.raises(ALPSParameterError) as info:
        resolve_crs(spec, np.zeros(1), np.zeros(1))
    assert "\n" not in str(info.value) and "unknown CRS" in str(info.value)


def test_geographic_crs_is_refused_and_auto_needs_positions():
    with pytest.raises(ALPSParameterError, match="not a projected CRS"):
        resolve_crs("EPSG:4326", np.zeros(1), np.zeros(1))
    with pytest.raises(ALPSParameterError, match="GPS"):
        resolve_crs("auto", np.full(2, np.nan), np.full(2, np.nan))
