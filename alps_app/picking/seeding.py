"""Where a seed lands: snapping a click to its reflector, and seeds at a typed time or depth.

A click at full-file zoom can be many samples from the reflector the user means (one screen
pixel may be several samples). :func:`snap_to_reflector` moves it to the strongest extremum of
the chosen polarity of the data the user sees within a radius in samples (the GUI derives the
radius from the zoom: a few screen pixels), so the tracer starts on the reflector's peak.
:func:`row_at_twtt` and :func:`row_at_depth` turn a typed two-way time or depth (an ice-core
tie) into a row of the radargram (thesis section 2.3.1: ``twtt = (row - t0) dt``, depth
``= twtt c / (2 sqrt(eps_r))``).
"""

from __future__ import annotations

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import SPEED_OF_LIGHT_M_PER_NS, Radargram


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


def row_at_twtt(radargram: Radargram, twtt_ns: float) -> int:
    """Nearest row of ``radargram`` at two-way time ``twtt_ns`` (ns from its time zero)."""
    row = twtt_ns / radargram.sample_interval_ns + radargram.time_zero_sample
    if not np.isfinite(row) or not 0 <= round(row) < radargram.n_samples:
        raise ALPSParameterError(
            f"two-way time {twtt_ns:g} ns is outside the radargram "
            f"({radargram.twtt_ns(0):g} to {radargram.twtt_ns(radargram.n_samples - 1):g} ns)"
        )
    return int(round(row))


def row_at_depth(radargram: Radargram, depth_m: float) -> int:
    """Nearest row of ``radargram`` at depth ``depth_m`` (m below its time zero, with the
    radargram's permittivity)."""
    twtt = 2.0 * depth_m * np.sqrt(radargram.permittivity) / SPEED_OF_LIGHT_M_PER_NS
    return row_at_twtt(radargram, twtt)
