"""Time-zero correction: put two-way time zero at the snow surface (thesis section 2.3.2).

The first energy a surface-coupled antenna records is the direct coupling wave, which travels
the transmitter-receiver separation through air. The snow surface is therefore placed a fixed
antenna offset *before* the rise of that wave (0.53 ns for the 16 cm separation of the 400 MHz
antenna in the thesis, i.e. 0.16 m / c).
"""

from __future__ import annotations

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import Radargram
from alps_app.processing._validate import non_negative, number, positive


def first_break_row(data: np.ndarray, threshold: float = 0.2) -> int:
    """Row where the direct coupling wave rises, from the mean trace amplitude.

    Every trace is centred on its mean (removing the DC offset of raw 16-bit data), the
    absolute amplitudes are averaged over traces, and the first row whose mean amplitude
    reaches ``threshold`` times the largest one is returned. The direct wave is the strongest
    and the most coherent arrival in raw data, so it dominates this mean.

    Parameters
    ----------
    data
        Radargram ``[sample, trace]``.
    threshold
        Fraction (0 < threshold <= 1) of the peak mean amplitude that defines the rise.
    """
    centred = data - np.mean(data, axis=0, keepdims=True)
    level = np.mean(np.abs(centred), axis=1)
    peak = float(level.max()) if level.size else 0.0
    if not peak > 0:
        raise ALPSParameterError("cannot detect the first break of an all-constant radargram")
    return int(np.argmax(level >= threshold * peak))


def time_zero(
    rg: Radargram,
    sample: float | None = None,
    offset_ns: float = 0.0,
    threshold: float = 0.2,
) -> Radargram:
    """Set time zero at the surface and remove the rows recorded before it.

    The surface row is ``rise - offset_ns / sample_interval_ns`` where ``rise`` is ``sample``
    when given, else the detected rise of the direct coupling wave (:func:`first_break_row`).
    The rows above ``floor(surface)`` are cropped; ``time_zero_sample`` becomes the fractional
    remainder (in ``[0, 1)``) and ``first_sample`` grows by the number of rows removed, so
    indices of the full recorded trace stay valid.

    Parameters
    ----------
    rg
        Radargram, usually raw data.
    sample
        Row of the direct-wave rise (in the rows of ``rg.data``); detected when None.
    offset_ns
        Antenna offset, ns: time zero lies this much before the rise (thesis: 0.53 ns).
    threshold
        Fraction of the peak mean amplitude used by the detector (ignored with ``sample``).

    Returns
    -------
    Radargram
        Cropped radargram with time zero at the snow surface.
    """
    offset_ns = non_negative("offset_ns", offset_ns)
    params: dict[str, float] = {"offset_ns": offset_ns}
    if sample is None:
        threshold = positive("threshold", threshold)
        if threshold > 1:
            raise ALPSParameterError(f"threshold must be <= 1, got {threshold}")
        rise = float(first_break_row(rg.data, threshold))
        params["threshold"] = threshold
        params["derived_rise_row"] = rise
    else:
        rise = number("sample", sample)
        params["sample"] = rise
    surface = rise - offset_ns / rg.sample_interval_ns
    if not 0 <= surface < rg.n_samples:
        raise ALPSParameterError(
            f"time zero at row {surface:.2f} lies outside the {rg.n_samples} recorded rows"
        )
    crop = int(np.floor(surface))
    return rg.with_step(
        "time_zero",
        rg.data[crop:],
        params=params,
        time_zero_sample=surface - crop,
        first_sample=rg.first_sample + crop,
    )
