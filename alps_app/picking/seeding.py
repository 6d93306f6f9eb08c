"""Where a seed lands: snapping a click to its reflector, and seeds at a typed time or depth.

A click at full-file zoom can be many samples from the reflector the user means (one screen
pixel may be several samples). :func:`snap_to_reflector` moves it to the strongest extremum of
the chosen polarity of the data the user sees within a radius in samples (the GUI derives the
radius from the zoom: a few screen pixels), so the tracer starts on the reflector's peak.
:func:`row_at_twtt` and :func:`row_at_depth` turn a typed two-way time or depth (an ice-core
tie) below the surface of a trace into a row, as the view and the read-out count them
(``twtt = (row - surface) dt``, thesis section 2.3.1; depth through the session's depth model),
and :func:`typed_seed` snaps that row to its reflector.
"""

from __future__ import annotations

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.picking.layers import LayerSet


def snap_to_reflector(
    data: np.ndarray, trace: int, row: int, radius: int, polarity: int = 1
) -> int:
    """Row of the strongest ``polarity`` extremum of ``data[:, trace]`` within ``radius`` rows.

    Parameters
    ----------
    data
        ``[sample, trace]`` amplitudes (the data shown).
    trace, row
        The click (0-based).
    radius
        Search half-width, samples (>= 0); 0 returns ``row``.
    polarity
        1 for the largest maximum, -1 for the deepest minimum.

    Returns
    -------
    int
        The snapped row; the first of equal extrema nearest to ``row``. A strict local extremum
        is preferred to a value at the edge of the search window (which is on the flank of a
        reflector outside it).
    """
    array = np.asarray(getattr(data, "data", data))
    n_samples, n_traces = array.shape
    if not (0 <= trace < n_traces and 0 <= row < n_samples):
        raise ALPSParameterError(
            f"the click (trace {trace}, sample {row}) is outside the data "
            f"({n_traces} traces x {n_samples} samples)"
        )
    if polarity not in (1, -1):
        raise ALPSParameterError(f"polarity must be 1 (maxima) or -1 (minima), got {polarity!r}")
    if radius < 0:
        raise ALPSParameterError(f"the snap radius must be >= 0 samples, got {radius}")
    a, b = max(row - radius, 0), min(row + radius, n_samples - 1)
    values = polarity * array[a : b + 1, trace].astype(np.float64)
    inner = np.zeros(values.size, dtype=bool)
    inner[1:-1] = (values[1:-1] >= values[:-2]) & (values[1:-1] >= values[2:])
    if a == 0:
        inner[0] = values.size == 1 or values[0] >= values[1]
    if b == n_samples - 1:
        inner[-1] = values.size == 1 or values[-1] >= values[-2]
    candidates = np.flatnonzero(inner) if inner.any() else np.arange(values.size)
    best = values[candidates].max()
    ties = candidates[values[candidates] == best]
    return int(a + ties[np.argmin(np.abs(a + ties - row))])


def snap_radius(samples_per_pixel: float, pixels: float = 4.0) -> int:
    """Snap radius in samples for a view showing ``samples_per_pixel`` samples per screen pixel
    (``pixels`` screen pixels, at least 2 samples)."""
    return max(2, int(np.ceil(pixels * max(float(samples_per_pixel), 0.0))))


TYPED_UNITS = ("depth", "twtt")
"""What a typed seed position is: depth below the surface (m) or two-way time from it (ns)."""


def row_at_twtt(layerset: LayerSet, trace: int, twtt_ns: float) -> int:
    """Nearest row of ``trace`` at two-way time ``twtt_ns`` (ns) below the surface of that
    trace (the time the view and the read-out show: ``row = surface + twtt / dt``)."""
    _check_trace(layerset, trace)
    dt = layerset.ref.sample_interval_ns
    if dt is None:
        raise ALPSParameterError("the radargram has no sample interval: seed by sample instead")
    surface = float(layerset.ref.surface_rows()[trace])
    return _row_inside(layerset, surface + float(twtt_ns) / dt, f"two-way time {twtt_ns:g} ns")


def row_at_depth(layerset: LayerSet, trace: int, depth_m: float) -> int:
    """Nearest row of ``trace`` at depth ``depth_m`` (m) below the surface, through the session's
    depth model (:attr:`~alps_app.picking.layers.LayerSet.depth_model`: any model, inverted by
    interpolation of its depth over the rows below the surface)."""
    _check_trace(layerset, trace)
    surface = float(layerset.ref.surface_rows()[trace])
    n = int(layerset.ref.n_samples or layerset.require_radargram().n_samples)
    rows = np.arange(int(np.ceil(surface)), n)
    depths = layerset.depth_m(rows, np.full(rows.size, trace))
    what = f"depth {depth_m:g} m"
    if rows.size == 0 or not np.all(np.isfinite(depths)):
        raise ALPSParameterError(f"{what}: the radargram has no depth axis at trace {trace}")
    if not depths[0] <= depth_m <= depths[-1]:
        raise ALPSParameterError(
            f"{what} is outside trace {trace} ({depths[0]:.2f} to {depths[-1]:.2f} m)"
        )
    return _row_inside(layerset, float(np.interp(depth_m, depths, rows)), what)


def typed_seed(
    layerset: LayerSet,
    trace: int,
    value: float,
    unit: str,
    radius: int,
    polarity: int = 1,
) -> tuple[int, int]:
    """The seed ``(trace, row)`` of a layer at a typed depth (``unit="depth"``, m, through the
    session's depth model: :func:`row_at_depth`) or two-way time (``"twtt"``, ns,
    :func:`row_at_twtt`) below the surface: the row there, snapped to the strongest
    ``polarity`` extremum within ``radius`` rows (:func:`snap_to_reflector`)."""
    if unit not in TYPED_UNITS:
        raise ALPSParameterError(f"a typed seed is a {' or a '.join(TYPED_UNITS)}, not {unit!r}")
    at = row_at_depth if unit == "depth" else row_at_twtt
    row = at(layerset, trace, value)
    data = layerset.require_radargram().data
    return trace, snap_to_reflector(data, trace, row, radius, polarity)


def _check_trace(layerset: LayerSet, trace: int) -> None:
    if not 0 <= trace < layerset.n_traces:
        raise ALPSParameterError(f"trace {trace} is outside 0..{layerset.n_traces - 1}")


def _row_inside(layerset: LayerSet, row: float, what: str) -> int:
    n = int(layerset.ref.n_samples or layerset.require_radargram().n_samples)
    if not np.isfinite(row) or not 0 <= round(row) < n:
        raise ALPSParameterError(f"{what} is outside the radargram (rows 0 to {n - 1})")
    return int(round(row))
