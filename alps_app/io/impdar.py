"""ImpDAR's own ``.mat`` files: the radargram and the picks of an ImpDAR session.

Layout (ImpDAR ``RadarData.save``, MATLAB v5):

* ``data`` (``snum`` x ``tnum``), ``dt`` (sample interval, s), ``snum``, ``tnum``,
  ``travel_time`` (µs per sample, 0 at time zero), ``trace_num`` (1-based), ``lat``, ``long``
  (decimal degrees; all zeros when the profile has no GPS), ``elev`` (m), ``dist`` (along-track
  distance, km), ``x_coord``, ``y_coord`` (projected, m), ``decday``, ``trig``, ``chan``, and
  the processing ``flags`` struct;
* optional ``picks`` struct: ``samp1``, ``samp2``, ``samp3`` (picks x traces: 0-based rows of
  the top, centre and bottom of each picked wavelet, NaN where a trace has no pick),
  ``time``, ``power``, ``picknums`` (the number of each pick), and the ``lasttrace``, ``lt``
  and ``pickparams`` structs. A scalar 0 in place of a matrix means "none".
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any

import numpy as np

from alps_app.errors import ALPSFormatError
from alps_app.io.mat5_check import check_mat5
from alps_app.io.radargram import Radargram

MARKER_KEYS = ("data", "dt", "snum", "tnum", "trace_num")
"""Variables that mark an ImpDAR ``.mat`` file."""


def is_impdar(variables: dict[str, Any]) -> bool:
    return all(k in variables for k in MARKER_KEYS)


def _scalar(path: str | os.PathLike[str], variables: dict[str, Any], name: str) -> float:
    v = np.asarray(variables.get(name, np.nan), dtype=float).ravel()
    if v.size != 1 or not np.isfinite(v[0]):
        raise ALPSFormatError(path, f"ImpDAR variable {name!r} is missing or not a number")
    return float(v[0])


def _trace_vector(variables: dict[str, Any], name: str, n: int) -> np.ndarray | None:
    v = variables.get(name)
    if not isinstance(v, np.ndarray) or v.size != n:
        return None
    return np.asarray(v, dtype=float).ravel()


def read_impdar_variables(path: str | os.PathLike[str], variables: dict[str, Any]) -> Radargram:
    """A radargram from the variables of an ImpDAR ``.mat`` file.

    Raises
    ------
    ALPSFormatError
        ``data`` not a finite 2-D matrix, ``dt`` not positive, ``snum``/``tnum`` that do not
        match ``data``.
    """
    data = np.asarray(variables["data"])
    if data.ndim != 2 or data.size == 0 or data.dtype.kind not in "biuf":
        raise ALPSFormatError(path, f"ImpDAR data of shape {data.shape} is not a 2-D matrix")
    data = data.astype(np.float32)
    if not np.isfinite(data).all():
        raise ALPSFormatError(path, "ImpDAR data hold non-finite values")
    n_samples, n_traces = data.shape
    if (_scalar(path, variables, "snum"), _scalar(path, variables, "tnum")) != data.shape:
        raise ALPSFormatError(path, f"snum/tnum do not match the data shape {data.shape}")
    dt_s = _scalar(path, variables, "dt")
    if not 0 < dt_s < 1:
        raise ALPSFormatError(path, f"sample interval dt = {dt_s:g} s is out of range")
    lat = _trace_vector(variables, "lat", n_traces)
    lon = _trace_vector(variables, "long", n_traces)
    if lat is None or lon is None or not (np.any(lat != 0) or np.any(lon != 0)):
        lat = lon = None
    elif np.nanmax(np.abs(lat)) > 90 or np.nanmax(np.abs(lon)) > 360:
        raise ALPSFormatError(path, "ImpDAR lat/long out of range")
    dist_km = _trace_vector(variables, "dist", n_traces)
    travel_us = _trace_vector(variables, "travel_time", n_samples)
    time_zero = 0.0
    if travel_us is not None and np.isfinite(travel_us[0]):
        time_zero = -travel_us[0] * 1e-6 / dt_s
    return Radargram(
        data=data,
        sample_interval_ns=dt_s * 1e9,
        time_zero_sample=time_zero,
        lat=lat,
        lon=lon,
        elevation=_trace_vector(variables, "elev", n_traces),
        distance=None if dist_km is None or lat is not None else dist_km * 1000.0,
        sources=(str(path),),
        header={"format": "ImpDAR", "variables": sorted(variables)},
    )


@dataclass(frozen=True)
class ImpdarPicks:
    """The picks of an ImpDAR file: ``numbers[i]`` is the pick number of row ``rows[i]``.

    ``rows`` is float ``[n_picks, n_traces]``: 0-based data rows of the pick centres
    (``samp2``), NaN where a trace has no pick.
    """

    numbers: tuple[int, ...]
    rows: np.ndarray


def _field(struct: np.ndarray, name: str) -> np.ndarray | None:
    if struct.dtype.names is None or name not in struct.dtype.names:
        return None
    value = np.asarray(struct[name].ravel()[0])
    return None if value.size == 1 and not np.any(value) else value


def read_impdar_picks(path: str | os.PathLike[str], n_traces: int) -> ImpdarPicks:
    """The ``picks`` struct of an ImpDAR (v5) ``.mat`` file; no picks gives an empty result.

    Raises
    ------
    ALPSFormatError
        Unreadable file, or ``samp2``/``picknums`` whose shapes do not fit ``n_traces``.
    """
    import scipy.io

    check_mat5(path)
    try:
        raw = scipy.io.loadmat(path, variable_names=["picks"], squeeze_me=False)
    except Exception as exc:  # scipy raises ValueError, TypeError, zlib.error, ...
        raise ALPSFormatError(path, f"cannot read ImpDAR picks ({type(exc).__name__})") from exc
    struct = raw.get("picks")
    empty = ImpdarPicks((), np.zeros((0, n_traces)))
    if not isinstance(struct, np.ndarray) or struct.dtype.names is None or struct.size != 1:
        return empty
    samp2 = _field(struct, "samp2")
    if samp2 is None:
        return empty
    rows = np.atleast_2d(np.asarray(samp2, dtype=float))
    if rows.shape[1] != n_traces and rows.shape[0] == n_traces:
        rows = rows.T
    if rows.shape[1] != n_traces:
        raise ALPSFormatError(path, f"picks.samp2 has shape {rows.shape}, not (picks, {n_traces})")
    nums = _field(struct, "picknums")
    numbers = (
        tuple(int(n) for n in np.asarray(nums, dtype=float).ravel())
        if nums is not None
        else tuple(range(1, rows.shape[0] + 1))
    )
    if len(numbers) != rows.shape[0]:
        raise ALPSFormatError(path, f"{len(numbers)} pick numbers for {rows.shape[0]} picks")
    return ImpdarPicks(numbers, rows)
