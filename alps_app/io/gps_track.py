"""GPS fixes of a profile and their mapping onto radargram traces.

Conventions
-----------
* A :class:`GpsTrack` holds fixes at (possibly fractional) 0-based trace indices ``index``.
  For a DZG file the index is the scan number of the ``$GSSIS`` sentence preceding the fix,
  taken as a 0-based trace number (as readgssi does); for a KML LineString it is the vertex
  number, spread over the traces by :func:`spread_over_traces`.
* :func:`interpolate_to_traces` interpolates linearly in latitude, longitude (unwrapped across
  the antimeridian), elevation and time between fixes. Traces before the first or after the
  last usable fix get NaN: no position is invented outside the recorded track (the behaviour of
  MATLAB's ``interp1``, which the original ALPS used).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class GpsTrack:
    """A sequence of GPS fixes.

    Attributes
    ----------
    index
        0-based trace index of each fix (float; the DZG scan number or the KML vertex number).
    lat, lon
        Decimal degrees (north and east positive).
    elevation
        Metres above mean sea level, NaN where the record has no altitude.
    time
        Seconds: POSIX time (UTC) when ``has_date`` is True, else seconds since midnight UTC of
        an unknown day; NaN where the record has no time.
    has_date
        Whether ``time`` carries a calendar date.
    """

    index: np.ndarray
    lat: np.ndarray
    lon: np.ndarray
    elevation: np.ndarray
    time: np.ndarray
    has_date: bool = False

    def __len__(self) -> int:
        return int(self.index.size)

    def as_tuple(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(index, lat, lon, elevation)``, the form returned by ``alps_app.io.read_gps``."""
        return self.index, self.lat, self.lon, self.elevation


def make_track(
    index: np.ndarray,
    lat: np.ndarray,
    lon: np.ndarray,
    elevation: np.ndarray | None = None,
    time: np.ndarray | None = None,
    *,
    has_date: bool = False,
) -> GpsTrack:
    """Build a :class:`GpsTrack` sorted by index, keeping the first fix of a repeated index."""
    index = np.asarray(index, dtype=float)
    n = index.size
    lat = np.asarray(lat, dtype=float)
    lon = np.asarray(lon, dtype=float)
    elevation = np.full(n, np.nan) if elevation is None else np.asarray(elevation, dtype=float)
    time = np.full(n, np.nan) if time is None else np.asarray(time, dtype=float)
    order = np.argsort(index, kind="stable")
    _, first = np.unique(index[order], return_index=True)
    keep = order[first]
    return GpsTrack(index[keep], lat[keep], lon[keep], elevation[keep], time[keep], has_date)


def spread_over_traces(track: GpsTrack, n_traces: int) -> GpsTrack:
    """Place the fixes of ``track`` uniformly from the first to the last trace.

    Used for KML tracks, which carry no scan numbers: vertex ``i`` of ``m`` is put at trace
    ``i (n_traces - 1) / (m - 1)``, as the original ALPS did.
    """
    m = len(track)
    index = np.linspace(0.0, n_traces - 1, m) if m > 1 else np.zeros(m)
    return GpsTrack(index, track.lat, track.lon, track.elevation, track.time, track.has_date)


def _interp(x: np.ndarray, xp: np.ndarray, fp: np.ndarray) -> np.ndarray:
    ok = np.isfinite(xp) & np.isfinite(fp)
    out = np.full(x.shape, np.nan)
    if not ok.any():
        return out
    xp, fp = xp[ok], fp[ok]
    inside = (x >= xp[0]) & (x <= xp[-1])
    out[inside] = np.interp(x[inside], xp, fp)
    return out


def interpolate_to_traces(track: GpsTrack, n_traces: int) -> dict[str, np.ndarray]:
    """Per-trace ``lat``, ``lon``, ``elevation`` and ``time`` (NaN outside the fixes' range).

    Each quantity is interpolated from the fixes where it is finite, so a record without
    altitudes still yields positions. ``track.index`` must be sorted (as :func:`make_track`
    returns it).
    """
    x = np.arange(n_traces, dtype=float)
    pos_ok = np.isfinite(track.lat) & np.isfinite(track.lon)
    idx = np.where(pos_ok, track.index, np.nan)
    lon = track.lon.copy()
    if pos_ok.any():
        lon[pos_ok] = np.unwrap(lon[pos_ok], period=360.0)
    lon_t = _interp(x, idx, lon)
    lon_t = (lon_t + 180.0) % 360.0 - 180.0
    return {
        "lat": _interp(x, idx, track.lat),
        "lon": lon_t,
        "elevation": _interp(x, track.index, track.elevation),
        "time": _interp(x, track.index, track.time),
    }
