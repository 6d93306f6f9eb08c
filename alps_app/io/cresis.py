"""CReSIS / Open Polar Radar echograms: MATLAB ``.mat`` (v5 and v7.3) and the netCDF form.

Layout of the ``.mat`` echogram (CReSIS data products, *Echogram file format*):

* ``Data``: samples x traces, linear power (or amplitude) of the focused echogram;
* ``Time``: fast time of each sample, s (two-way travel time from the radar; it may start
  before zero, so time zero is the row where ``Time`` is 0);
* ``Latitude``, ``Longitude`` (decimal degrees), ``Elevation`` (m, WGS-84) and ``GPS_time``
  (s since 1970 on the GPS time scale, taken as POSIX time; GPS time runs ahead of UTC by the
  leap seconds) per trace;
* ``Surface``: two-way time of the surface echo per trace, s, offered as the surface pick
  (rows in ``header["surface_row"]``, None where unknown, taken by
  :func:`alps_app.processing.surface.detect_surface_rows`); ``Bottom`` is kept likewise in
  ``header["bottom_row"]``.

The netCDF form (NSIDC CReSIS products) holds ``amplitude`` (samples x traces, with a
``matlab_size`` attribute), ``fasttime`` (µs), ``lat``, ``lon`` and ``time``.
"""

from __future__ import annotations

import os
from typing import Any

import h5py
import numpy as np

from alps_app.errors import ALPSFormatError
from alps_app.io.radargram import RECORDED_SURFACE_KEY, Radargram

MAT_KEYS = ("Data", "Time")
"""Variables that mark a CReSIS echogram ``.mat`` file."""

NC_KEYS = ("amplitude", "fasttime")
"""Variables that mark the netCDF form."""


def is_cresis_mat(variables: dict[str, Any]) -> bool:
    return all(isinstance(variables.get(k), np.ndarray) for k in MAT_KEYS)


def _vector(path: str | os.PathLike[str], name: str, value: Any, n: int) -> np.ndarray | None:
    if value is None:
        return None
    v = np.asarray(value, dtype=float).ravel()
    if v.size != n:
        raise ALPSFormatError(path, f"{name} has {v.size} values for {n} traces")
    return v


def _rows(twtt_s: np.ndarray | None, time0_s: float, dt_s: float) -> list[float | None] | None:
    if twtt_s is None or not np.isfinite(twtt_s).any():
        return None
    rows = (twtt_s - time0_s) / dt_s
    return [float(r) if np.isfinite(r) else None for r in rows]


def _fast_time(path: str | os.PathLike[str], time_s: np.ndarray, n_samples: int) -> float:
    """Sample interval (s) of a fast-time axis, checked to be uniform and increasing."""
    t = np.asarray(time_s, dtype=float).ravel()
    if t.size != n_samples or not np.isfinite(t).all():
        raise ALPSFormatError(path, f"the time axis has {t.size} values for {n_samples} samples")
    if n_samples < 2:
        raise ALPSFormatError(path, "a time axis needs at least two samples")
    steps = np.diff(t)
    dt = float(np.mean(steps))
    if not dt > 0 or np.max(np.abs(steps - dt)) > 1e-3 * dt:
        raise ALPSFormatError(path, "the time axis is not uniform and increasing")
    return dt


def _build(
    path: str | os.PathLike[str],
    data: np.ndarray,
    time_s: np.ndarray,
    per_trace: dict[str, Any],
    header: dict[str, Any],
) -> Radargram:
    data = np.asarray(data, dtype=np.float32)
    if data.ndim != 2 or data.size == 0:
        raise ALPSFormatError(path, f"echogram data of shape {data.shape} is not a 2-D matrix")
    if not np.isfinite(data).all():
        raise ALPSFormatError(path, "echogram data hold non-finite values")
    n_samples, n_traces = data.shape
    dt_s = _fast_time(path, time_s, n_samples)
    t0 = float(np.ravel(time_s)[0])
    v = {k: _vector(path, k, per_trace.get(k), n_traces) for k in per_trace}
    header = {
        **header,
        RECORDED_SURFACE_KEY: _rows(v.pop("surface", None), t0, dt_s),
        "bottom_row": _rows(v.pop("bottom", None), t0, dt_s),
        "first_sample_time_s": t0,
    }
    return Radargram(
        data=data,
        sample_interval_ns=dt_s * 1e9,
        time_zero_sample=-t0 / dt_s,
        trace_time=v.get("time"),
        lat=v.get("lat"),
        lon=v.get("lon"),
        elevation=v.get("elevation"),
        sources=(str(path),),
        header=header,
    )


def read_cresis_variables(path: str | os.PathLike[str], variables: dict[str, Any]) -> Radargram:
    """A radargram from the variables of a CReSIS echogram ``.mat`` file (any MATLAB version).

    Raises
    ------
    ALPSFormatError
        ``Data`` not a finite 2-D matrix, a ``Time`` axis that does not match it or is not
        uniform, per-trace variables of the wrong length.
    """
    per_trace = {
        "lat": variables.get("Latitude"),
        "lon": variables.get("Longitude"),
        "elevation": variables.get("Elevation"),
        "time": variables.get("GPS_time"),
        "surface": variables.get("Surface"),
        "bottom": variables.get("Bottom"),
    }
    header = {"format": "CReSIS echogram (MATLAB)", "variables": sorted(variables)}
    return _build(path, variables["Data"], variables["Time"], per_trace, header)


def read_cresis_nc(f: h5py.File) -> Radargram:
    """A radargram from an open CReSIS netCDF file (``amplitude``, ``fasttime`` in µs, ...)."""
    path = f.filename
    try:
        data = np.asarray(f["amplitude"][()], dtype=np.float32)
        fast_us = np.asarray(f["fasttime"][()], dtype=float).ravel()
        per_trace = {k: f[n][()] if n in f else None for k, n in _NC_PER_TRACE.items()}
    except (KeyError, TypeError, ValueError, OSError) as exc:
        raise ALPSFormatError(path, f"unreadable CReSIS netCDF variables ({exc})") from exc
    if data.ndim == 2 and data.shape[0] != fast_us.size and data.shape[1] == fast_us.size:
        data = data.T
    header = {"format": "CReSIS echogram (netCDF)", "variables": sorted(f)}
    return _build(path, data, fast_us * 1e-6, per_trace, header)


_NC_PER_TRACE = {"lat": "lat", "lon": "lon", "time": "time"}
