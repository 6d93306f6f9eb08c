"""The snow surface in a radargram: the direct-wave pick per trace, and times measured from it.

Raw GPR traces start with air: a surface-coupled antenna records nothing until the direct
coupling wave arrives, so row 0 is not the surface (the real 200 MHz GSSI test file has about
200 rows before it). The surface is placed at the rise of the direct wave, trace by trace, as
the time-zero correction of thesis section 2.3.2 does for the whole file
(:func:`alps_app.processing.timezero.first_break_row`). Two-way time and depth of a reflector
are then measured from the surface row of its own trace:

``twtt = (row - surface_row) * dt`` (ns) and ``depth = twtt c / (2 sqrt(eps_r))`` (m).

This is the one place that defines those times; the view, the exports and the depth models
(:mod:`alps_app.depth`) take :func:`twtt_below_surface_ns`.
"""

from __future__ import annotations

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import Radargram, recorded_surface_rows
from alps_app.processing._validate import positive
from alps_app.processing.timezero import first_break_row

SMOOTH_TRACES = 15
"""Traces of the running median that removes single-trace outliers from the surface pick."""

SEARCH_NS = 25.0
"""Half width (ns) of the window around the file-wide first break searched in each trace."""

ANCHOR_TRACES = 512
"""At most this many (evenly spaced) traces locate the file-wide first break."""

DC_ROW_STEP = 8
"""Every this many rows enter the per-trace median that removes the DC offset."""


def detect_surface_rows(rg: Radargram, threshold: float = 0.2) -> np.ndarray:
    """Row of the direct-wave rise in every trace (float64 ``[n_traces]``).

    The file-wide rise (:func:`first_break_row`) anchors a window of +/- :data:`SEARCH_NS`;
    in each trace the first row of that window whose DC-free amplitude reaches ``threshold``
    times the trace's largest one in the window is the rise. A running median over
    :data:`SMOOTH_TRACES` traces removes outliers (a dead or clipped trace).

    Data that were already time-zero corrected (history step ``time_zero``) have their surface
    at ``rg.time_zero_sample`` in every trace; it is returned as such. A surface recorded in the
    file (:func:`~alps_app.io.radargram.recorded_surface_rows`, e.g. the CReSIS ``Surface``)
    is taken where it is known.

    Raises
    ------
    ALPSParameterError
        For an all-constant radargram (no direct wave to find).
    """
    threshold = positive("threshold", threshold)
    if threshold > 1:
        raise ALPSParameterError(f"threshold must be <= 1, got {threshold}")
    if any(step.name == "time_zero" for step in rg.history):
        return np.full(rg.n_traces, float(rg.time_zero_sample))
    recorded = recorded_surface_rows(rg)
    if recorded is not None and np.isfinite(recorded).all():
        return recorded
    step = max(1, rg.n_traces // ANCHOR_TRACES)
    anchor = first_break_row(rg.data[:, ::step], threshold)
    half = max(1, int(round(SEARCH_NS / rg.sample_interval_ns)))
    detected = _rise_rows(rg, slice(None), anchor - half, anchor + half, anchor, threshold)
    return detected if recorded is None else np.where(np.isfinite(recorded), recorded, detected)


def _rise_rows(
    rg: Radargram, traces: slice, top: int, bottom: int, fallback: float, threshold: float
) -> np.ndarray:
    """Per trace of ``traces``: the first row of ``top..bottom`` (clipped to the data) whose
    DC-free amplitude reaches ``threshold`` times the largest one there (``fallback`` in a
    flat trace), smoothed by a running median over :data:`SMOOTH_TRACES` traces."""
    r0, r1 = max(int(top), 0), min(int(bottom) + 1, rg.n_samples)
    window = rg.data[r0:r1, traces].astype(np.float64)
    window -= np.median(rg.data[::DC_ROW_STEP, traces], axis=0, keepdims=True)
    level = np.abs(window)
    peak = level.max(axis=0)
    rise = np.argmax(level >= threshold * np.maximum(peak, 1e-30), axis=0).astype(float) + r0
    rise[~(peak > 0)] = fallback
    from scipy import ndimage  # imported on use: scipy is slow to import for the command line

    return ndimage.median_filter(rise, size=min(SMOOTH_TRACES, rise.size), mode="nearest")


def retrace_surface_rows(
    rg: Radargram, t0: int, t1: int, row: float, threshold: float = 0.2
) -> np.ndarray:
    """The surface of traces ``t0..t1`` (inclusive) detected again near ``row``, a row the user
    pointed at on the direct wave (where the automatic pick jumped to a multiple, say).

    As :func:`detect_surface_rows`, but the rise is searched within one period of the antenna
    centre frequency (:func:`~alps_app.processing.display.antenna_period_ns`) of ``row``
    instead of around the file-wide first break. Returns float64 rows ``[t1 - t0 + 1]``.
    """
    from alps_app.processing.display import antenna_period_ns

    threshold = positive("threshold", threshold)
    if threshold > 1:
        raise ALPSParameterError(f"threshold must be <= 1, got {threshold}")
    t0, t1 = sorted((int(t0), int(t1)))
    if not 0 <= t0 <= t1 < rg.n_traces:
        raise ALPSParameterError(f"surface traces must lie in 0..{rg.n_traces - 1}")
    if not (np.isfinite(row) and 0 <= row < rg.n_samples):
        raise ALPSParameterError(f"the surface row must lie in 0..{rg.n_samples - 1}")
    half = max(2, int(round(antenna_period_ns(rg) / rg.sample_interval_ns)))
    centre = int(round(row))
    return _rise_rows(rg, slice(t0, t1 + 1), centre - half, centre + half, row, threshold)


def surface_rows(rg: Radargram, picked: np.ndarray | None = None) -> np.ndarray:
    """The surface row of every trace: ``picked`` where given (>= 0), detected elsewhere.

    ``picked`` holds the user's edited surface (-1 or NaN where the user left it unset).
    """
    detected = detect_surface_rows(rg)
    if picked is None:
        return detected
    picked = np.asarray(picked, dtype=float)
    if picked.shape != (rg.n_traces,):
        raise ALPSParameterError(
            f"a surface pick needs one row per trace ({rg.n_traces}), got shape {picked.shape}"
        )
    return np.where(np.isfinite(picked) & (picked >= 0), picked, detected)


def twtt_below_surface_ns(
    rows: np.ndarray,
    surface: np.ndarray,
    sample_interval_ns: float,
    traces: np.ndarray | None = None,
) -> np.ndarray:
    """Two-way time (ns) of ``rows`` measured from the surface row of their trace.

    Parameters
    ----------
    rows
        Rows (0-based) in traces ``traces``; negative rows (no pick) give NaN.
    surface
        Surface row of every trace (:func:`surface_rows`).
    sample_interval_ns
        Time between two samples, ns.
    traces
        Trace of each row (``arange(len(surface))`` when None: one row per trace).
    """
    rows = np.asarray(rows, dtype=float)
    surface = np.asarray(surface, dtype=float)
    idx = np.arange(surface.size) if traces is None else np.asarray(traces, dtype=np.int64)
    twtt = (rows - surface[idx]) * sample_interval_ns
    return np.where(rows >= 0, twtt, np.nan)
