"""Amplitude gain along the time axis: automatic gain control and a point gain curve.

Reflections from deep firn are weaker than shallow ones (spreading, absorption); a time-varying
gain restores a usable dynamic range for display and picking. The thesis applies RADAN's
eight-point automatic gain (section 2.3.2); :func:`point_gain` implements a gain curve defined
in dB at points spread evenly over the trace, either given or derived from the data.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy import ndimage

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import Radargram
from alps_app.processing._validate import number, positive_int
from alps_app.processing.filters import window_rows


def agc(rg: Radargram, window_ns: float = 20.0) -> Radargram:
    """Automatic gain control: divide every sample by the RMS amplitude around it.

    The RMS is a centred running mean of the squared amplitudes over ``window_ns`` along each
    trace (edge value repeated at the ends), so after AGC the local RMS amplitude is close
    to 1 at every time. Samples where the local RMS is 0 stay 0.

    Parameters
    ----------
    rg
        Radargram.
    window_ns
        Length of the RMS window, ns.
    """
    size = window_rows(rg, window_ns)
    power = ndimage.uniform_filter1d(np.square(rg.data), size, axis=0, mode="nearest")
    rms = np.sqrt(np.maximum(power, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(rms > 0, rg.data / rms, 0.0).astype(np.float32)
    return rg.with_step("agc", out, params={"window_ns": float(window_ns)})


def gain_point_rows(n_samples: int, n_points: int) -> np.ndarray:
    """Rows of ``n_points`` gain points spread evenly from the first to the last row."""
    return np.linspace(0.0, n_samples - 1.0, n_points)


def auto_gain_db(data: np.ndarray, n_points: int) -> np.ndarray:
    """Gains (dB) that equalise the mean absolute amplitude at ``n_points`` points.

    Each gain point (:func:`gain_point_rows`) owns the rows nearer to it than to any other
    point; its gain brings the mean absolute amplitude of those rows (over all traces) to that
    of the strongest point, so every gain is >= 0 dB. Points without signal get 0 dB.
    """
    points = gain_point_rows(data.shape[0], n_points)
    middles = np.ceil((points[:-1] + points[1:]) / 2).astype(int)
    edges = np.concatenate([[0], middles, [data.shape[0]]])
    level = np.array(
        [np.mean(np.abs(data[a:b])) if b > a else 0.0 for a, b in zip(edges[:-1], edges[1:])]
    )
    safe = np.where(level > 0, level, 1.0)
    return np.where(level > 0, 20.0 * np.log10(level.max() / safe), 0.0)


def gain_curve(n_samples: int, gains_db: np.ndarray) -> np.ndarray:
    """Linear amplitude factor per row, interpolating ``gains_db`` (dB) between the points."""
    rows = gain_point_rows(n_samples, len(gains_db))
    db = np.interp(np.arange(n_samples), rows, gains_db)
    return np.power(10.0, db / 20.0)


def point_gain(
    rg: Radargram, gains_db: Sequence[float] | None = None, n_points: int = 8
) -> Radargram:
    """Multiply each trace by a gain curve defined in dB at points spread over the trace.

    The gain points sit at evenly spaced rows from the first to the last row; between them the
    gain is interpolated linearly in dB (as a RADAN range-gain curve). With ``gains_db`` None
    the gains are chosen automatically (:func:`auto_gain_db`), like RADAN's automatic gain
    with ``n_points`` points (8 in thesis section 2.3.2); the gains used are recorded in the
    history as ``derived_gains_db``.

    Parameters
    ----------
    rg
        Radargram.
    gains_db
        Gain at each point, dB; at least two values. Automatic when None.
    n_points
        Number of points of the automatic gain (ignored when ``gains_db`` is given).
    """
    params: dict[str, object] = {}
    if gains_db is None:
        n_points = positive_int("n_points", n_points)
        if n_points < 2:
            raise ALPSParameterError(f"n_points must be >= 2, got {n_points}")
        gains = auto_gain_db(rg.data, n_points)
        params["n_points"] = n_points
        params["derived_gains_db"] = [float(g) for g in gains]
    else:
        if isinstance(gains_db, str | bytes) or np.ndim(gains_db) != 1 or len(gains_db) < 2:
            raise ALPSParameterError(
                f"gains_db must be a list of at least 2 dB values, got {gains_db!r}"
            )
        gains = np.array([number("gains_db", g) for g in gains_db])
        params["gains_db"] = [float(g) for g in gains]
    factor = gain_curve(rg.n_samples, gains).astype(np.float32)
    return rg.with_step("point_gain", rg.data * factor[:, None], params=params)
