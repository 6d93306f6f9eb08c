"""Distance normalisation: one trace per fixed along-track spacing (thesis section 2.3.2).

A snowmobile or rover does not move at a constant speed, so a radar triggered in time records
traces at an irregular spacing. Averaging every trace that falls within +/- d/2 of stations
spaced d apart along the GPS track gives a profile with one trace every d metres (the thesis
uses d = 5 m on the GreenTrACS 400 and 900 MHz data).
"""

from __future__ import annotations

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import Radargram
from alps_app.processing._validate import StepNotApplicable, allocation, positive
from alps_app.processing.windows import per_trace_window_means, window_mean


def station_windows(
    distance_m: np.ndarray, spacing_m: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stations every ``spacing_m`` along a track and the trace window of each.

    Parameters
    ----------
    distance_m
        Non-decreasing along-track distance of each trace, m.
    spacing_m
        Station spacing d, m.

    Returns
    -------
    stations, lo, hi
        Station positions (m, the first one at the first trace) and, for each station, the
        first (inclusive) and last (exclusive) trace whose distance lies in
        ``[station - d/2, station + d/2)``.
    """
    d0, d1 = float(distance_m[0]), float(distance_m[-1])
    n = int(np.floor((d1 - d0) / spacing_m + 0.5)) + 1
    stations = d0 + spacing_m * np.arange(n)
    lo = np.searchsorted(distance_m, stations - spacing_m / 2, side="left")
    hi = np.searchsorted(distance_m, stations + spacing_m / 2, side="left")
    return stations, lo, hi


def distance_normalise(rg: Radargram, spacing_m: float = 5.0) -> Radargram:
    """Average traces into stations spaced ``spacing_m`` apart along the track.

    Each output trace is the mean of all input traces within +/- ``spacing_m``/2 of its
    station (geodesic along-track distance from :meth:`Radargram.distance_m`); a station with
    no trace in its window (the vehicle moved more than d between two traces) takes the
    nearest trace. Per-trace time, position and elevation are averaged the same way and the
    output's ``distance`` is the station position. Thesis section 2.3.2 (d = 5 m).

    Parameters
    ----------
    rg
        Radargram with positions (or a stored distance) for its traces.
    spacing_m
        Station spacing d, m (default 5 m).

    Returns
    -------
    Radargram
        One trace per station, ``scans_per_m = 1 / spacing_m``.

    Raises
    ------
    StepNotApplicable
        When the traces have no GPS position/distance, or the track is shorter than one
        station spacing (a recording made standing still): a recipe skips the step then.
    ALPSParameterError
        When the distance decreases along the track.
    """
    spacing_m = positive("spacing_m", spacing_m)
    dist = rg.distance_m()
    ok = np.isfinite(dist)
    if not ok.any():
        raise StepNotApplicable(
            "distance normalisation needs trace positions, but this radargram has no GPS"
        )
    span = float(np.nanmax(dist) - np.nanmin(dist))
    if span < spacing_m:
        raise StepNotApplicable(
            f"the track is {span:.3g} m long, less than one station spacing "
            f"({spacing_m:g} m): a stationary recording is not distance-normalised"
        )
    n_stations = span / spacing_m + 1
    allocation(
        f"distance normalisation at spacing_m = {spacing_m:g} ({n_stations:.3g} traces)",
        n_stations * rg.n_samples * 4 * 2,
    )
    if np.any(np.diff(dist[ok]) < 0):
        raise ALPSParameterError(
            "distance normalisation needs a non-decreasing along-track distance"
        )
    keep = slice(None) if ok.all() else np.flatnonzero(ok)
    data = rg.data[:, keep]
    per_trace = rg.select_traces(keep)
    dist = dist[keep]
    stations, lo, hi = station_windows(dist, spacing_m)
    filled = hi > lo
    out = window_mean(data, lo[filled], hi[filled])
    if not filled.all():
        nearest = _nearest_trace(dist, stations[~filled])
        out = _insert_columns(out, filled, data[:, nearest])
        lo[~filled], hi[~filled] = nearest, nearest + 1
    per_trace = per_trace_window_means(per_trace, lo, hi)
    per_trace["distance"] = stations
    return rg.with_step(
        "distance_normalise",
        out,
        params={"spacing_m": spacing_m},
        scans_per_m=1.0 / spacing_m,
        scans_per_s=None,
        **per_trace,
    )


def _nearest_trace(dist: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Index of the trace nearest in distance to each position of ``at``."""
    right = np.clip(np.searchsorted(dist, at), 1, dist.size - 1)
    left = right - 1
    return np.where(np.abs(dist[left] - at) <= np.abs(dist[right] - at), left, right)


def _insert_columns(present: np.ndarray, where: np.ndarray, missing: np.ndarray) -> np.ndarray:
    """Columns ``present`` at the True positions of ``where`` and ``missing`` at the others."""
    out = np.empty((present.shape[0], where.size), dtype=np.float32)
    out[:, where] = present
    out[:, ~where] = missing
    return out
