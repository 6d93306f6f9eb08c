"""Means over consecutive windows of traces, without a Python loop over traces.

Distance normalisation and stacking both replace groups of consecutive traces by their mean.
A window is given by ``lo`` (first trace, inclusive) and ``hi`` (last trace, exclusive).
"""

from __future__ import annotations

import numpy as np

_ROW_BLOCK = 256
"""Rows summed at a time, so the float64 sums of a large radargram stay small."""


def window_mean(data: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Mean of ``data[:, lo[k]:hi[k]]`` for consecutive, non-empty windows ``k``.

    The windows must tile a range of traces (``hi[k] == lo[k + 1]``, ``hi > lo``), as the
    stations of a distance normalisation or the groups of a stack do. They are summed in
    float64 by a segmented sum (``numpy.add.reduceat``), which is exact to rounding whatever
    the length of the profile (a difference of cumulative sums loses precision on long ones).

    Parameters
    ----------
    data
        Array ``[sample, trace]``.
    lo, hi
        Integer arrays of equal length, ``0 <= lo < hi <= n_traces``.

    Returns
    -------
    numpy.ndarray
        float32 array ``[sample, window]``.
    """
    lo = np.asarray(lo, dtype=np.intp)
    hi = np.asarray(hi, dtype=np.intp)
    if lo.size == 0 or np.any(hi <= lo) or np.any(hi[:-1] != lo[1:]):
        raise ValueError("windows must be non-empty and follow each other")
    part = data[:, lo[0] : hi[-1]]
    starts = lo - lo[0]
    count = (hi - lo).astype(np.float64)
    out = np.empty((data.shape[0], lo.size), dtype=np.float32)
    for r0 in range(0, data.shape[0], _ROW_BLOCK):
        sums = np.add.reduceat(part[r0 : r0 + _ROW_BLOCK], starts, axis=1, dtype=np.float64)
        np.divide(sums, count, out=out[r0 : r0 + _ROW_BLOCK], casting="unsafe")
    return out


def window_nanmean(values: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Mean of the finite values of a per-trace array in each window (NaN when none)."""
    values = np.asarray(values, dtype=np.float64)
    ok = np.isfinite(values)
    csum = np.concatenate([[0.0], np.cumsum(np.where(ok, values, 0.0))])
    cnum = np.concatenate([[0], np.cumsum(ok)])
    n = cnum[hi] - cnum[lo]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(n > 0, (csum[hi] - csum[lo]) / n, np.nan)


def per_trace_window_means(
    arrays: dict[str, np.ndarray | None], lo: np.ndarray, hi: np.ndarray
) -> dict[str, np.ndarray | None]:
    """Apply :func:`window_nanmean` to each per-trace array of ``arrays`` (None stays None)."""
    return {k: None if v is None else window_nanmean(v, lo, hi) for k, v in arrays.items()}
