"""Array operations behind the layer edits: Gaussian smoothing of picks and point moves."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from numpy.lib.stride_tricks import sliding_window_view

from alps_app.errors import ALPSParameterError

SMOOTH_WINDOW_TRACES = 10
"""Window (traces) of ALPS' Smooth Layer."""


def gaussian_window(window: int) -> tuple[np.ndarray, int]:
    """Weights and left extent of a MATLAB ``smoothdata(..., 'gaussian', window)`` window.

    The window spans ``window`` traces: centred for odd sizes, and for even sizes ``window/2``
    traces before and ``window/2 - 1`` after the current one (MATLAB's moving-window
    convention). The Gaussian is centred on the current trace with a standard deviation of one
    fifth of the window width.

    Returns
    -------
    weights
        float64 ``[window]``, unnormalised (normalisation is done over the valid points).
    before
        Number of traces of the window before the current one.
    """
    if int(window) != window or window < 1:
        raise ALPSParameterError(f"smoothing window must be a positive integer, got {window}")
    window = int(window)
    before = window // 2
    offsets = np.arange(-before, window - before, dtype=float)
    sigma = window / 5.0
    return np.exp(-0.5 * (offsets / sigma) ** 2), before


def gaussian_smooth(values: np.ndarray, window: int) -> np.ndarray:
    """Gaussian-weighted moving average that omits NaNs, as MATLAB ``smoothdata`` 'gaussian'.

    At the ends and around NaNs the weights are renormalised over the valid points of the
    window ("shrink" end points, "omitnan"). NaN inputs stay NaN.

    Parameters
    ----------
    values
        float ``[n]``.
    window
        Window length (points).
    """
    values = np.asarray(values, dtype=float)
    weights, before = gaussian_window(window)
    after = weights.size - 1 - before
    padded = np.concatenate([np.full(before, np.nan), values, np.full(after, np.nan)])
    windows = sliding_window_view(padded, weights.size)
    ok = np.isfinite(windows)
    w = np.where(ok, weights, 0.0)
    total = w.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(ok, windows, 0.0) @ weights / total
    out[~np.isfinite(values)] = np.nan
    return out


def smooth_picks(picks: np.ndarray, window: int = SMOOTH_WINDOW_TRACES) -> np.ndarray:
    """Smooth a layer as ALPS' Smooth Layer: Gaussian over ``window`` traces, rounded to rows.

    Gaps (-1) are left out of every window and stay -1. Rounding is half away from zero
    (MATLAB ``round``).

    Parameters
    ----------
    picks
        int ``[n_traces]`` rows, -1 for no pick.
    window
        Window length in traces (10 in ALPS).

    Returns
    -------
    numpy.ndarray
        int64 ``[n_traces]`` smoothed rows.
    """
    picks = np.asarray(picks, dtype=np.int64)
    values = np.where(picks >= 0, picks, np.nan).astype(float)
    smoothed = gaussian_smooth(values, window)
    out = np.full(picks.shape, -1, dtype=np.int64)
    ok = picks >= 0
    out[ok] = np.floor(smoothed[ok] + 0.5).astype(np.int64)
    return out


def clip_rows(rows: npt.ArrayLike, n_samples: int | None) -> np.ndarray:
    """Rows clipped into ``[0, n_samples - 1]`` (only below 0 when ``n_samples`` is unknown)."""
    rows = np.asarray(rows, dtype=np.int64)
    upper = None if n_samples is None else n_samples - 1
    return np.clip(rows, 0, upper)
