"""Distances on the WGS84 ellipsoid and projected coordinates, through pyproj.

* :func:`along_track_distance_m`: cumulative geodesic distance (Karney's algorithm, as
  ``pyproj.Geod(ellps="WGS84").inv``) along a track of decimal-degree positions.
* :func:`resolve_crs`: a projected CRS from ``EPSG:NNNN`` (any code pyproj knows whose axes are in
  metres) or ``auto``: NSIDC Polar Stereographic North (EPSG:3413) for a track north of 60 N,
  Antarctic Polar Stereographic (EPSG:3031) south of 60 S, the UTM zone of the track elsewhere.
* :func:`project`: WGS84 longitude/latitude to ``x_m, y_m`` of a CRS.

pyproj is imported on first use, so importing this module costs nothing at start-up.
"""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING

import numpy as np

from alps_app.errors import ALPSParameterError

if TYPE_CHECKING:
    import pyproj

WGS84 = "EPSG:4326"
"""Geographic WGS84 (latitude/longitude in degrees): the CRS of GPS positions."""

AUTO_CRS = "auto"
POLAR_LATITUDE_DEG = 60.0
"""``auto`` uses a polar stereographic projection for tracks poleward of this latitude."""
ARCTIC_CRS, ANTARCTIC_CRS = "EPSG:3413", "EPSG:3031"


@cache
def _geod() -> pyproj.Geod:
    import pyproj

    return pyproj.Geod(ellps="WGS84")


def geodesic_distance_m(
    lat1: np.ndarray | float,
    lon1: np.ndarray | float,
    lat2: np.ndarray | float,
    lon2: np.ndarray | float,
) -> np.ndarray:
    """Geodesic distance (m) on the WGS84 ellipsoid between points in decimal degrees."""
    lat1, lon1, lat2, lon2 = np.broadcast_arrays(
        *(np.asarray(v, float) for v in (lat1, lon1, lat2, lon2))
    )
    _, _, dist = _geod().inv(lon1.ravel(), lat1.ravel(), lon2.ravel(), lat2.ravel())
    return np.asarray(dist, float).reshape(lat1.shape)


def along_track_distance_m(lat: np.ndarray, lon: np.ndarray) -> np.ndarray:
    """Cumulative geodesic distance (m) along a track, 0 at the first point.

    NaN positions contribute no distance (the distance is carried over them) and stay NaN in the
    output, so a gap in the GPS record never produces a NaN for later traces.
    """
    lat = np.asarray(lat, dtype=float)
    lon = np.asarray(lon, dtype=float)
    out = np.full(lat.shape, np.nan)
    ok = np.isfinite(lat) & np.isfinite(lon)
    if not ok.any():
        return out
    la, lo = lat[ok], lon[ok]
    steps = geodesic_distance_m(la[:-1], lo[:-1], la[1:], lo[1:])
    out[ok] = np.concatenate([[0.0], np.cumsum(steps)])
    return out


def _auto_crs(lat: np.ndarray, lon: np.ndarray) -> pyproj.CRS:
    import pyproj
    from pyproj.aoi import AreaOfInterest
    from pyproj.database import query_utm_crs_info

    ok = np.isfinite(lat) & np.isfinite(lon)
    if not ok.any():
        raise ALPSParameterError("--crs auto needs GPS positions, and the file has none")
    la, lo = lat[ok], lon[ok]
    if la.min() > POLAR_LATITUDE_DEG:
        return pyproj.CRS.from_user_input(ARCTIC_CRS)
    if la.max() < -POLAR_LATITUDE_DEG:
        return pyproj.CRS.from_user_input(ANTARCTIC_CRS)
    centre_lat, centre_lon = float(np.median(la)), float(np.median(lo))
    zones = query_utm_crs_info(
        datum_name="WGS 84",
        area_of_interest=AreaOfInterest(centre_lon, centre_lat, centre_lon, centre_lat),
    )
    return pyproj.CRS.from_epsg(int(zones[0].code))


def resolve_crs(spec: str, lat: np.ndarray, lon: np.ndarray) -> pyproj.CRS:
    """The projected CRS named by ``spec`` (``EPSG:NNNN`` or ``auto`` from the positions).

    Raises
    ------
    ALPSParameterError
        pyproj does not know ``spec``, or its axes are not in metres (a geographic CRS).
    """
    if spec.strip().lower() == AUTO_CRS:
        return _auto_crs(np.asarray(lat, float), np.asarray(lon, float))
    import pyproj

    try:
        crs = pyproj.CRS.from_user_input(spec)
    except pyproj.exceptions.CRSError:
        raise ALPSParameterError(f"unknown CRS {spec!r} (give EPSG:NNNN or auto)") from None
    units = {axis.unit_name for axis in crs.axis_info}
    if not crs.is_projected or units != {"metre"}:
        raise ALPSParameterError(
            f"CRS {spec!r} ({crs.name}) is not a projected CRS in metres; "
            "give one for x_m/y_m, e.g. EPSG:3413, or auto"
        )
    return crs


def crs_code(crs: pyproj.CRS) -> str:
    """``AUTHORITY:CODE`` of ``crs`` (its WKT name when it has no code)."""
    authority = crs.to_authority()
    return ":".join(authority) if authority else crs.name


def project(crs: pyproj.CRS, lat: np.ndarray, lon: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(x_m, y_m)`` of WGS84 positions in ``crs`` (NaN stays NaN)."""
    import pyproj

    transformer = pyproj.Transformer.from_crs(WGS84, crs, always_xy=True)
    x, y = transformer.transform(np.asarray(lon, float), np.asarray(lat, float))
    return np.asarray(x, float), np.asarray(y, float)
