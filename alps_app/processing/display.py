"""What the screen shows of a radargram: a display-only transform and its contrast.

Raw GPR data are hard to look at: a GSSI file carries a DC offset of tens of thousands of
counts, the direct coupling wave is a thousand times stronger than the reflections below it,
and deep reflections fade with spreading and absorption. The transform here changes only the
*picture*: it removes the DC offset (or dewows), optionally applies a display gain (time power
or AGC) and chooses the contrast from robust statistics of the data *below the direct wave*.
The data the tracer sees are never touched; a user who wants the processed data processes
(:mod:`alps_app.processing.recipe`).

The GUI view and ``alps-cli quicklook`` both draw :func:`display_image` with
:func:`display_levels`, so a quicklook looks like the window.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields, replace
from typing import Any

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import Radargram
from alps_app.processing._validate import number, positive
from alps_app.processing.filters import dewow
from alps_app.processing.gain import agc

BACKGROUNDS = {
    "none": "as recorded",
    "dc": "remove DC offset",
    "dewow": "dewow (running mean)",
}
"""Background removal of the display: key -> label."""

GAINS = {"none": "no gain", "tpow": "time power", "agc": "AGC"}
"""Display gain: key -> label."""

CONTRASTS = {"sigma": "standard deviations", "percentile": "percentile"}
"""How the contrast is given: clip at k robust standard deviations, or at a percentile."""

DIRECT_WAVE_PERIODS = 3.0
"""Periods of the antenna centre frequency taken as the direct wave after the surface."""

FALLBACK_PERIOD_NS = 5.0
"""Period assumed (ns) when the file does not record its antenna frequency."""

STATISTICS_SAMPLES = 2_000_000
"""At most this many amplitudes enter the contrast statistics (traces are subsampled)."""


@dataclass(frozen=True)
class DisplayTransform:
    """The display chain of one file (remembered per file by the GUI).

    Attributes
    ----------
    background
        ``"none"``, ``"dc"`` (subtract each trace's median) or ``"dewow"`` (subtract the
        running mean over ``dewow_ns``).
    dewow_ns
        Dewow window, ns (0: three periods of the antenna centre frequency).
    gain
        ``"none"``, ``"tpow"`` (multiply by ``t ** tpow_exponent``, t in ns below the surface)
        or ``"agc"`` (divide by the RMS over ``agc_ns``).
    tpow_exponent
        Exponent of the time-power gain.
    agc_ns
        AGC window, ns.
    contrast
        ``"sigma"``: black/white at median -/+ ``clip`` robust standard deviations
        (1.4826 x the median absolute deviation); ``"percentile"``: at the ``100 - clip`` and
        ``clip`` percentiles. Both are taken over the data below the direct wave.
    clip
        k (standard deviations, > 0) or a percentile (50 < p <= 100).
    """

    background: str = "dc"
    dewow_ns: float = 0.0
    gain: str = "agc"
    tpow_exponent: float = 1.0
    agc_ns: float = 50.0
    contrast: str = "sigma"
    clip: float = 2.5

    def __post_init__(self) -> None:
        for key, allowed in (
            ("background", BACKGROUNDS),
            ("gain", GAINS),
            ("contrast", CONTRASTS),
        ):
            if getattr(self, key) not in allowed:
                raise ALPSParameterError(
                    f"display {key} must be one of {', '.join(allowed)}, got {getattr(self, key)!r}"
                )
        number("dewow_ns", self.dewow_ns)
        number("tpow_exponent", self.tpow_exponent)
        positive("agc_ns", self.agc_ns)
        clip = positive("clip", self.clip)
        if self.contrast == "percentile" and not 50 < clip <= 100:
            raise ALPSParameterError(f"a percentile clip lies in (50, 100], got {clip:g}")

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, mapping: dict[str, Any]) -> DisplayTransform:
        """Rebuild from :meth:`to_dict` (unknown keys are ignored; missing ones default)."""
        known = {f.name for f in fields(cls)}
        return cls(**{k: v for k, v in mapping.items() if k in known})

    def with_clip(self, clip: float) -> DisplayTransform:
        return replace(self, clip=float(clip))


def contrast_label(transform: DisplayTransform) -> str:
    """Readable contrast, e.g. ``"±2.5 σ"`` or ``"0.5-99.5 %"``."""
    if transform.contrast == "sigma":
        return f"±{transform.clip:.3g} σ"
    return f"{100 - transform.clip:.3g}-{transform.clip:.3g} %"


def antenna_period_ns(rg: Radargram) -> float:
    """One period of the antenna centre frequency, ns (:data:`FALLBACK_PERIOD_NS` if unknown)."""
    f = rg.frequency_mhz
    return 1000.0 / f if f and f > 0 else FALLBACK_PERIOD_NS


def direct_wave_end_rows(rg: Radargram, surface: np.ndarray) -> np.ndarray:
    """First row below the direct wave in every trace: surface + :data:`DIRECT_WAVE_PERIODS`
    antenna periods."""
    rows = DIRECT_WAVE_PERIODS * antenna_period_ns(rg) / rg.sample_interval_ns
    return np.ceil(np.asarray(surface, dtype=float) + rows)


def display_image(rg: Radargram, transform: DisplayTransform, surface: np.ndarray) -> np.ndarray:
    """The amplitudes drawn on screen (float32 ``[sample, trace]``); ``rg`` is not changed.

    Parameters
    ----------
    rg
        Radargram as the tracer sees it (raw or processed).
    transform
        Display chain.
    surface
        Surface row of every trace (:func:`alps_app.processing.surface.surface_rows`), from
        which the time-power gain counts time.
    """
    data = rg.data
    if transform.background == "dc":
        data = data - np.median(data, axis=0, keepdims=True)
    elif transform.background == "dewow":
        window = transform.dewow_ns or DIRECT_WAVE_PERIODS * antenna_period_ns(rg)
        data = dewow(rg, window_ns=window).data
    if transform.gain == "tpow":
        t = (np.arange(rg.n_samples, dtype=np.float32)[:, None] - surface[None, :]).astype(
            np.float32
        ) * np.float32(rg.sample_interval_ns)
        data = data * np.power(np.clip(t, 0.0, None), np.float32(transform.tpow_exponent))
    elif transform.gain == "agc":
        data = agc(replace(rg, data=data, history=()), window_ns=transform.agc_ns).data
    return np.asarray(data, dtype=np.float32)


def below_direct_wave(image: np.ndarray, end_rows: np.ndarray) -> np.ndarray:
    """Amplitudes of ``image`` below the direct wave (rows >= ``end_rows`` of their trace),
    from at most :data:`STATISTICS_SAMPLES` values (evenly subsampled traces)."""
    n_rows, n_traces = image.shape
    step = max(1, int(np.ceil(image.size / STATISTICS_SAMPLES)))
    cols = np.arange(0, n_traces, step)
    block = image[:, cols]
    mask = np.arange(n_rows)[:, None] >= np.asarray(end_rows)[cols][None, :]
    values = block[mask]
    return values[np.isfinite(values)]


def display_levels(
    image: np.ndarray, rg: Radargram, transform: DisplayTransform, surface: np.ndarray
) -> tuple[float, float]:
    """Amplitudes drawn as the two ends of the colour map, from the data below the direct wave.

    Falls back to the whole image when nothing lies below the direct wave, and to (0, 1) for
    a constant image.
    """
    values = below_direct_wave(image, direct_wave_end_rows(rg, surface))
    if values.size < 2 or np.ptp(values) == 0:
        values = image[np.isfinite(image)].ravel()
    if values.size == 0 or np.ptp(values) == 0:
        return 0.0, 1.0
    if transform.contrast == "sigma":
        centre = float(np.median(values))
        sigma = 1.4826 * float(np.median(np.abs(values - centre)))
        if not sigma > 0:
            sigma = float(np.std(values))
        return centre - transform.clip * sigma, centre + transform.clip * sigma
    lo, hi = np.percentile(values, [100.0 - transform.clip, transform.clip])
    if hi <= lo:
        return float(values.min()), float(values.max())
    return float(lo), float(hi)


def grey_levels(image: np.ndarray, levels: tuple[float, float]) -> np.ndarray:
    """``image`` as 8-bit grey (0 at ``levels[0]``, 255 at ``levels[1]``), as the view maps it."""
    lo, hi = levels
    scaled = (np.asarray(image, dtype=np.float64) - lo) * (255.0 / (hi - lo))
    return np.clip(np.nan_to_num(scaled, nan=0.0), 0, 255).astype(np.uint8)
