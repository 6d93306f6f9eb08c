"""Filters along the time axis: zero-phase Butterworth band-pass and dewow."""

from __future__ import annotations

import numpy as np
from scipy import ndimage, signal

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import Radargram
from alps_app.processing._validate import positive, positive_int

_TRACE_BLOCK = 1024
"""Traces filtered at a time, to bound the float64 work arrays of scipy."""


def sampling_frequency_mhz(rg: Radargram) -> float:
    """Sampling frequency of the traces, MHz (1000 / sample interval in ns)."""
    return 1000.0 / rg.sample_interval_ns


def butterworth_bandpass_sos(
    low_mhz: float, high_mhz: float, fs_mhz: float, order: int = 4
) -> np.ndarray:
    """Second-order sections of a Butterworth band-pass with -3 dB corners at the given MHz."""
    low_mhz, high_mhz = positive("low_mhz", low_mhz), positive("high_mhz", high_mhz)
    order = positive_int("order", order)
    if not low_mhz < high_mhz < fs_mhz / 2:
        raise ALPSParameterError(
            f"band-pass needs 0 < low_mhz < high_mhz < Nyquist ({fs_mhz / 2:g} MHz), "
            f"got {low_mhz:g}-{high_mhz:g} MHz"
        )
    return signal.butter(order, [low_mhz, high_mhz], btype="bandpass", fs=fs_mhz, output="sos")


BAND_FRACTIONS = (0.625, 1.375)
"""Default pass band as fractions of the antenna centre frequency: the thesis' 250-550 MHz on
400 MHz data (section 2.3.2)."""

NYQUIST_MARGIN = 0.9
"""The automatic band's upper corner stays below this fraction of the Nyquist frequency."""


def antenna_text(rg: Radargram) -> str:
    """The antenna as a message names it: name and centre frequency, when known."""
    name = f"antenna {rg.antenna}" if rg.antenna else "antenna"
    freq = f"{rg.frequency_mhz:g} MHz" if rg.frequency_mhz else "unknown centre frequency"
    return f"{name} ({freq})"


ASSUMED_FREQUENCY_MHZ = 400.0
"""Centre frequency assumed for a file that does not record its antenna's (the thesis' 400 MHz
antenna, so its 250-550 MHz band)."""


def default_band_mhz(rg: Radargram) -> tuple[float, float]:
    """Pass band (MHz) for ``rg``'s antenna: :data:`BAND_FRACTIONS` of its centre frequency
    (:data:`ASSUMED_FREQUENCY_MHZ` when unknown), the upper corner capped at
    :data:`NYQUIST_MARGIN` of the Nyquist frequency.

    Raises
    ------
    ALPSParameterError
        When no band fits below the Nyquist frequency.
    """
    nyquist = sampling_frequency_mhz(rg) / 2
    centre = rg.frequency_mhz if rg.frequency_mhz and rg.frequency_mhz > 0 else None
    low, high = ((centre or ASSUMED_FREQUENCY_MHZ) * f for f in BAND_FRACTIONS)
    high = min(high, NYQUIST_MARGIN * nyquist)
    if not low < high:
        raise ALPSParameterError(
            f"no pass band fits {antenna_text(rg)}: its band starts at {low:g} MHz, above "
            f"{NYQUIST_MARGIN:g} x the Nyquist frequency ({nyquist:g} MHz at "
            f"{rg.sample_interval_ns:g} ns per sample)"
        )
    return float(low), float(high)


def bandpass(
    rg: Radargram,
    low_mhz: float | None = None,
    high_mhz: float | None = None,
    order: int = 4,
) -> Radargram:
    """Zero-phase IIR Butterworth band-pass along the sample axis (thesis section 2.3.2).

    The filter runs forward and backward (``scipy.signal.sosfiltfilt``), so it introduces no
    time shift and its amplitude response is the square of the Butterworth response: 1 in the
    pass band, 0.5 (-6 dB) at the corner frequencies. The thesis uses 250-550 MHz on 400 MHz
    data; without corners the band follows the file's antenna (:func:`default_band_mhz`), so
    one recipe fits 200, 400 and 900 MHz files. A band that does not fit the file is refused
    with its antenna and Nyquist frequency named.

    Parameters
    ----------
    rg
        Radargram.
    low_mhz, high_mhz
        Corner frequencies of the pass band, MHz (both None: from the antenna).
    order
        Butterworth order of each pass.
    """
    fs = sampling_frequency_mhz(rg)
    params: dict[str, float | int] = {"order": int(order)}
    if low_mhz is None and high_mhz is None:
        low, high = default_band_mhz(rg)
        params.update(derived_low_mhz=low, derived_high_mhz=high)
    elif low_mhz is None or high_mhz is None:
        raise ALPSParameterError("give both low_mhz and high_mhz, or neither (antenna band)")
    else:
        low, high = float(low_mhz), float(high_mhz)
        params.update(low_mhz=low, high_mhz=high)
        if not high < fs / 2:
            raise ALPSParameterError(
                f"the band {low:g}-{high:g} MHz does not fit this file: {antenna_text(rg)}, "
                f"Nyquist frequency {fs / 2:g} MHz ({rg.sample_interval_ns:g} ns per sample); "
                "leave low_mhz/high_mhz out to use the antenna's band"
            )
    sos = butterworth_bandpass_sos(low, high, fs, order)
    padding = 3 * (2 * sos.shape[0] + 1)
    if rg.n_samples <= padding:
        raise ALPSParameterError(
            f"the band-pass needs traces longer than {padding} samples, got {rg.n_samples}"
        )
    out = np.empty_like(rg.data)
    for t0 in range(0, rg.n_traces, _TRACE_BLOCK):
        block = rg.data[:, t0 : t0 + _TRACE_BLOCK]
        out[:, t0 : t0 + _TRACE_BLOCK] = signal.sosfiltfilt(sos, block, axis=0)
    return rg.with_step("bandpass", out, params=params)


def window_rows(rg: Radargram, window_ns: float) -> int:
    """Number of rows spanned by a time window of ``window_ns`` ns, from 1 to the trace length.

    A window longer than the trace is cut to the trace (a longer running mean only repeats
    the edge values).
    """
    window_ns = positive("window_ns", window_ns)
    return int(np.clip(round(window_ns / rg.sample_interval_ns), 1, rg.n_samples))


def dewow(rg: Radargram, window_ns: float = 5.0) -> Radargram:
    """Remove the low-frequency "wow" of each trace: subtract its running mean in time.

    Parameters
    ----------
    rg
        Radargram.
    window_ns
        Length of the running mean, ns (a few periods of the antenna's centre frequency;
        5 ns is two periods at 400 MHz). Near the ends of a trace the mean is taken over the
        rows available (edge value repeated).
    """
    size = window_rows(rg, window_ns)
    trend = ndimage.uniform_filter1d(rg.data, size, axis=0, mode="nearest")
    return rg.with_step("dewow", rg.data - trend, params={"window_ns": float(window_ns)})
