"""Crop a radargram in two-way time (or rows) and in along-track distance (or traces)."""

from __future__ import annotations

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import Radargram
from alps_app.processing._validate import number


def _one_of(kind: str, metric: float | None, index: int | None) -> None:
    if metric is not None and index is not None:
        raise ALPSParameterError(f"give the {kind} crop either in physical units or as an index")


def _index(name: str, value: int | None, default: int, n: int) -> int:
    if value is None:
        return default
    if isinstance(value, bool) or not float(number(name, value)).is_integer():
        raise ALPSParameterError(f"{name} must be an integer, got {value!r}")
    return int(np.clip(int(value), 0, n))


def crop_time(
    rg: Radargram,
    start_ns: float | None = None,
    end_ns: float | None = None,
    start_row: int | None = None,
    end_row: int | None = None,
) -> Radargram:
    """Keep the rows between two two-way times (ns from time zero) or two row indices.

    Times select the rows whose two-way time lies in ``[start_ns, end_ns]``; rows are a
    half-open range ``[start_row, end_row)``. ``time_zero_sample`` and ``first_sample`` are
    shifted so the time axis and the full-trace sample indices are unchanged.
    """
    _one_of("start", start_ns, start_row)
    _one_of("end", end_ns, end_row)
    twtt = rg.twtt_ns()
    r0 = _index("start_row", start_row, 0, rg.n_samples)
    r1 = _index("end_row", end_row, rg.n_samples, rg.n_samples)
    if start_ns is not None:
        r0 = int(np.searchsorted(twtt, number("start_ns", start_ns) - 1e-9, side="left"))
    if end_ns is not None:
        r1 = int(np.searchsorted(twtt, number("end_ns", end_ns) + 1e-9, side="right"))
    if r1 <= r0:
        raise ALPSParameterError(f"time crop keeps no rows (rows {r0} to {r1})")
    params = _given(start_ns=start_ns, end_ns=end_ns) | _given(start_row=start_row, end_row=end_row)
    return rg.with_step(
        "crop_time",
        rg.data[r0:r1],
        params=params,
        time_zero_sample=rg.time_zero_sample - r0,
        first_sample=rg.first_sample + r0,
    )


def crop_distance(
    rg: Radargram,
    start_m: float | None = None,
    end_m: float | None = None,
    start_trace: int | None = None,
    end_trace: int | None = None,
) -> Radargram:
    """Keep the traces between two along-track distances (m) or two trace indices.

    Distances select the traces whose :meth:`Radargram.distance_m` lies in
    ``[start_m, end_m]``; traces are a half-open range ``[start_trace, end_trace)``.
    """
    _one_of("start", start_m, start_trace)
    _one_of("end", end_m, end_trace)
    keep = np.zeros(rg.n_traces, dtype=bool)
    t0 = _index("start_trace", start_trace, 0, rg.n_traces)
    t1 = _index("end_trace", end_trace, rg.n_traces, rg.n_traces)
    keep[t0:t1] = True
    if start_m is not None or end_m is not None:
        dist = rg.distance_m()
        if not np.isfinite(dist).any():
            raise ALPSParameterError("a crop in metres needs trace positions; crop by trace index")
        if start_m is not None:
            keep &= dist >= number("start_m", start_m)
        if end_m is not None:
            keep &= dist <= number("end_m", end_m)
    index = np.flatnonzero(keep)
    if index.size == 0:
        raise ALPSParameterError("distance crop keeps no traces")
    params = _given(start_m=start_m, end_m=end_m) | _given(
        start_trace=start_trace, end_trace=end_trace
    )
    return rg.with_step(
        "crop_distance", rg.data[:, index], params=params, **rg.select_traces(index)
    )


def _given(**kwargs: float | None) -> dict[str, float | int]:
    """The given keyword arguments as plain floats (``*_m``, ``*_ns``) or ints (indices).

    History entries hold no None and no numpy scalars, so they can be saved as a recipe.
    """
    return {
        k: float(v) if k.endswith(("_m", "_ns")) else int(v)
        for k, v in kwargs.items()
        if v is not None
    }
