"""Deterministic synthetic firn radargrams with known layers, for tests, benchmarks and demos.

A synthetic profile imitates raw 400 MHz snow/firn GPR data (thesis section 2.3): a strong
direct coupling wave near the top, antenna ringing that is the same on every trace, continuous
internal reflection horizons that undulate smoothly, slope and change in strength along
track, some of them in tight pairs 10-30 samples apart, hyperbolic diffractions, attenuation
with depth, additive noise and sections of bursty noise. Each reflector is a Ricker wavelet
whose positive main lobe is centred on the reflector's true row, so the sampled maximum (and
the maximum of the Hilbert envelope) lies on the nearest row.

Everything is drawn from ``numpy.random.default_rng(seed)``: the same arguments always give
the same radargram.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, TypedDict, Unpack

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import Radargram

DEFAULT_SAMPLE_INTERVAL_NS = 800.0 / 4096
"""Sample interval of the GreenTrACS 400 MHz records: 800 ns over 4096 samples (thesis 2.3.1)."""

SITE_LAT_LON = (75.6, -36.0)
"""Start of the synthetic GPS track: a site on the Greenland ice sheet, decimal degrees."""

START_TIME_S = 1_494_849_600.0
"""Time of the first synthetic trace, POSIX seconds (2017-05-15 12:00 UTC)."""

_M_PER_DEG_LAT = 111_195.0
"""Metres per degree of latitude on the mean-radius sphere."""

RESOLVABLE_PERIODS = 1.2
"""Minimum separation from the neighbouring layers, in periods of the centre frequency."""

RESOLVABLE_SNR = 5.0
"""Minimum ratio of a layer's median amplitude to the RMS background noise."""

DIFFRACTION_AMPLITUDE = 0.3
"""Apex amplitude of a diffraction hyperbola, relative to a layer's unattenuated amplitude."""

DIRECT_WAVE_AMPLITUDE = 5.0
"""Peak amplitude of the direct coupling wave, relative to a layer's unattenuated amplitude."""


@dataclass(frozen=True)
class FirnLayers:
    """The true internal layers of a synthetic radargram.

    Attributes
    ----------
    rows
        True reflector rows ``[n_layers, n_traces]`` (float: the wavelet centre; the data
        maximum is on the nearest row), in rows of the synthetic ``data``.
    peak_rows
        Integer row of each layer's maximum in the noise-free layered data (before
        diffractions and noise are added): where a perfect maximum picker lands.
    amplitude
        Peak amplitude of each layer's wavelet per trace, after attenuation.
    names
        Layer names, ``"L01"``... from the top.
    resolvable
        Per layer: separated from its neighbours by at least :data:`RESOLVABLE_PERIODS`
        periods of the centre frequency everywhere, and with a median amplitude at least
        :data:`RESOLVABLE_SNR` times the background noise level.
    """

    rows: np.ndarray
    peak_rows: np.ndarray
    amplitude: np.ndarray
    names: tuple[str, ...]
    resolvable: np.ndarray

    @property
    def n_layers(self) -> int:
        return int(self.rows.shape[0])

    def visible_seed(self, k: int, centre: int) -> tuple[int, int]:
        """``(trace, true peak row)`` of layer ``k`` at the trace nearest ``centre`` where its
        amplitude is at least its median: where a user sees the layer and clicks (a seed inside
        a fade to a tenth of the layer's strength would start on noise)."""
        strong = np.flatnonzero(self.amplitude[k] >= np.median(self.amplitude[k]))
        trace = int(strong[np.argmin(np.abs(strong - centre))])
        return trace, int(self.peak_rows[k, trace])

    def select_traces(self, index: slice | np.ndarray) -> FirnLayers:
        """The same layers over a subset of traces (for splitting a transect into files)."""
        return replace(
            self,
            rows=self.rows[:, index],
            peak_rows=self.peak_rows[:, index],
            amplitude=self.amplitude[:, index],
        )


def ricker(t_ns: np.ndarray, frequency_mhz: float) -> np.ndarray:
    """Ricker wavelet of peak frequency ``frequency_mhz``: 1 at ``t = 0``, zero mean.

    ``(1 - 2 a) exp(-a)`` with ``a = (pi f t)^2``, ``t`` in ns and ``f`` in GHz.
    """
    a = (np.pi * frequency_mhz * 1e-3 * np.asarray(t_ns)) ** 2
    return (1.0 - 2.0 * a) * np.exp(-a)


def smooth_undulation(
    rng: np.random.Generator, n_traces: int, wavelengths: tuple[float, float], n_terms: int = 4
) -> np.ndarray:
    """A smooth random curve along track with unit RMS (a sum of random sinusoids).

    Parameters
    ----------
    rng
        Random generator.
    n_traces
        Length of the curve, traces.
    wavelengths
        Range of the sinusoids' wavelengths, traces.
    n_terms
        Number of sinusoids.
    """
    wl = rng.uniform(*wavelengths, size=n_terms)
    phase = rng.uniform(0.0, 2 * np.pi, size=n_terms)
    weight = rng.uniform(0.5, 1.0, size=n_terms)
    x = np.arange(n_traces)[None, :]
    curve = (weight[:, None] * np.sin(2 * np.pi * x / wl[:, None] + phase[:, None])).sum(axis=0)
    rms = float(np.sqrt(np.mean(curve**2)))
    return curve / rms if rms > 0 else curve


def add_wavelets(
    data: np.ndarray,
    rows: np.ndarray,
    amplitude: np.ndarray,
    sample_interval_ns: float,
    frequency_mhz: float,
) -> None:
    """Add, in place, one Ricker wavelet per trace centred on ``rows`` (fractional rows).

    Only the rows within one period of the centre are touched (the wavelet is < 1e-3 of its
    peak beyond); parts falling outside the trace are dropped.
    """
    n_samples, n_traces = data.shape
    half = int(np.ceil(1000.0 / frequency_mhz / sample_interval_ns))
    offsets = np.arange(-half, half + 1)[:, None]
    r = np.floor(rows).astype(np.int64)[None, :] + offsets
    w = amplitude[None, :] * ricker((r - rows[None, :]) * sample_interval_ns, frequency_mhz)
    cols = np.broadcast_to(np.arange(n_traces), r.shape)
    ok = (r >= 0) & (r < n_samples) & (w != 0)
    data[r[ok], cols[ok]] += w[ok].astype(data.dtype)


def peak_rows(data: np.ndarray, rows: np.ndarray, half_window: int = 2) -> np.ndarray:
    """Row of the largest sample within ``half_window`` rows of each (rounded) row.

    Parameters
    ----------
    data
        Radargram ``[sample, trace]``.
    rows
        Rows ``[n_layers, n_traces]`` (float) around which to look.
    """
    n_samples, n_traces = data.shape
    offsets = np.arange(-half_window, half_window + 1)[:, None, None]
    r = np.clip(np.round(rows).astype(np.int64)[None] + offsets, 0, n_samples - 1)
    values = data[r, np.arange(n_traces)[None, None, :]]
    return np.take_along_axis(r, np.argmax(values, axis=0)[None], axis=0)[0]


def layer_rows(
    rng: np.random.Generator,
    n_samples: int,
    n_traces: int,
    n_layers: int,
    n_pairs: int,
    top_row: float,
    bottom_row: float,
) -> np.ndarray:
    """Rows ``[n_layers, n_traces]`` of conformable, non-crossing undulating layers.

    Layers share a common undulation (growing with depth, as accumulation anomalies add up)
    and a regional slope, plus a small undulation of their own. ``n_pairs`` of them are
    tight pairs: a second layer 10-30 rows below another one, nearly parallel to it.
    """
    n_single = n_layers - n_pairs
    spacing = (bottom_row - top_row) / max(n_single, 1)
    base = top_row + spacing * (np.arange(n_single) + 0.5)
    base = base + rng.uniform(-0.15, 0.15, n_single) * spacing
    common = smooth_undulation(rng, n_traces, (300.0, 2500.0))
    slope = rng.uniform(-30.0, 30.0) * np.linspace(-1.0, 1.0, n_traces)
    depth_fraction = (base - top_row) / (bottom_row - top_row)
    own_amp = 0.04 * spacing
    rows = [
        b
        + (4.0 + 10.0 * f) * common
        + f * slope
        + own_amp * smooth_undulation(rng, n_traces, (150.0, 1200.0))
        for b, f in zip(base, depth_fraction)
    ]
    partners = rng.choice(n_single, size=n_pairs, replace=False) if n_pairs else np.zeros(0, int)
    for p in partners:
        gap = rng.uniform(10.0, 30.0) + 1.5 * smooth_undulation(rng, n_traces, (200.0, 800.0))
        rows.append(rows[p] + np.clip(gap, 10.0, 30.0))
    out = np.array(rows)
    out = out[np.argsort(out.mean(axis=1))]
    return np.clip(out, 0.0, n_samples - 1.0)


class GpsTrack(TypedDict):
    """Per-trace positions and times of a synthetic profile (:func:`gps_track`)."""

    lat: np.ndarray
    lon: np.ndarray
    elevation: np.ndarray
    trace_time: np.ndarray


def gps_track(
    rng: np.random.Generator, n_traces: int, scans_per_s: float, speed_m_per_s: float = 4.6
) -> GpsTrack:
    """A snowmobile-like GPS track: variable speed around ``speed_m_per_s``, slowly turning.

    Returns per-trace ``lat``, ``lon`` (decimal degrees), ``elevation`` (m) and
    ``trace_time`` (POSIX s). The speed varies smoothly between about 45 % and 155 % of the
    mean (thesis section 2.3.1: GreenTrACS snowmobiles at about 4.6 m/s).
    """
    speed = speed_m_per_s * (1.0 + 0.3 * smooth_undulation(rng, n_traces, (200.0, 1500.0)))
    speed = np.clip(speed, 0.45 * speed_m_per_s, 1.55 * speed_m_per_s)
    step = speed / scans_per_s
    bearing = np.radians(225.0) + 0.3 * smooth_undulation(rng, n_traces, (1500.0, 6000.0))
    north = np.concatenate([[0.0], np.cumsum(step[1:] * np.cos(bearing[1:]))])
    east = np.concatenate([[0.0], np.cumsum(step[1:] * np.sin(bearing[1:]))])
    lat0, lon0 = SITE_LAT_LON
    lat = lat0 + north / _M_PER_DEG_LAT
    lon = lon0 + east / (_M_PER_DEG_LAT * np.cos(np.radians(lat)))
    elevation = 2700.0 + 15.0 * smooth_undulation(rng, n_traces, (1000.0, 4000.0))
    trace_time = START_TIME_S + np.arange(n_traces) / scans_per_s
    return GpsTrack(lat=lat, lon=lon, elevation=elevation, trace_time=trace_time)


def _resolvable(
    rows: np.ndarray, amplitude: np.ndarray, noise_level: float, period_rows: float
) -> np.ndarray:
    gaps = np.diff(rows, axis=0)
    min_gap = np.full(rows.shape[0], np.inf)
    if gaps.size:
        g = gaps.min(axis=1)
        min_gap[:-1] = np.minimum(min_gap[:-1], g)
        min_gap[1:] = np.minimum(min_gap[1:], g)
    separated = min_gap >= RESOLVABLE_PERIODS * period_rows
    strong = np.median(amplitude, axis=1) >= RESOLVABLE_SNR * noise_level
    return separated & strong


def _diffractions(
    rng: np.random.Generator,
    data: np.ndarray,
    n: int,
    top_row: float,
    amplitude: float,
    sample_interval_ns: float,
    frequency_mhz: float,
) -> None:
    """Add ``n`` hyperbolic diffractions (point scatterers) in place."""
    n_samples, n_traces = data.shape
    x = np.arange(n_traces, dtype=float)
    for _ in range(n):
        apex_row = rng.uniform(top_row + 50.0, 0.8 * n_samples)
        apex_trace = rng.uniform(0.0, n_traces)
        rows_per_trace = rng.uniform(3.0, 10.0)
        depth = apex_row - top_row
        rows = top_row + np.sqrt(depth**2 + (rows_per_trace * (x - apex_trace)) ** 2)
        amp = amplitude * depth / (rows - top_row)
        amp = np.where(np.abs(x - apex_trace) <= 60.0, amp, 0.0)
        add_wavelets(data, rows, amp, sample_interval_ns, frequency_mhz)


def _noise(
    rng: np.random.Generator, shape: tuple[int, int], level: float, n_bursts: int
) -> np.ndarray:
    """Gaussian noise of RMS ``level`` with ``n_bursts`` sections of 4-8 times stronger noise."""
    n_traces = shape[1]
    scale = np.full(n_traces, level, dtype=np.float32)
    for _ in range(n_bursts):
        width = int(rng.integers(10, max(11, n_traces // 20)))
        start = int(rng.integers(0, max(1, n_traces - width)))
        scale[start : start + width] *= rng.uniform(4.0, 8.0)
    return rng.standard_normal(shape, dtype=np.float32) * scale[None, :]


class FirnOptions(TypedDict, total=False):
    """The keyword options of :func:`synthetic_firn`, for the functions that pass them on."""

    layers: int
    pairs: int
    noise: float
    bursts: int
    diffractions: int
    attenuation_db: float
    direct_row: float
    frequency_mhz: float
    sample_interval_ns: float
    gps: bool
    scans_per_s: float


def synthetic_firn(
    n_samples: int = 2048,
    n_traces: int = 1000,
    *,
    seed: int,
    layers: int = 12,
    pairs: int = 2,
    noise: float = 0.02,
    bursts: int = 2,
    diffractions: int = 3,
    attenuation_db: float = 20.0,
    direct_row: float = 40.0,
    frequency_mhz: float = 400.0,
    sample_interval_ns: float = DEFAULT_SAMPLE_INTERVAL_NS,
    gps: bool = True,
    scans_per_s: float = 1.5,
) -> tuple[Radargram, FirnLayers]:
    """A synthetic raw firn radargram and its true layers.

    Parameters
    ----------
    n_samples, n_traces
        Shape of the radargram.
    seed
        Seed of the random generator (the output depends on nothing else).
    layers
        Number of internal layers, tight pairs included.
    pairs
        Number of tight layer pairs (10-30 rows apart) among ``layers``.
    noise
        RMS of the background noise relative to a layer's unattenuated amplitude (1).
    bursts
        Number of along-track sections with 4-8 times stronger noise.
    diffractions
        Number of hyperbolic diffractions.
    attenuation_db
        Two-way attenuation of the layer amplitudes from the surface to the last row, dB.
    direct_row
        Row of the direct coupling wave's centre.
    frequency_mhz
        Centre (Ricker peak) frequency, MHz.
    sample_interval_ns
        Sample interval, ns (default: 800 ns over 4096 samples).
    gps
        Give the traces a GPS track (:func:`gps_track`) or leave them without positions.
    scans_per_s
        Trace rate, traces per second (sets the along-track spacing with the speed).

    Returns
    -------
    radargram, layers
        The raw radargram (``time_zero_sample = 0``, no processing history) and its layers.
    """
    if layers < 1 or not 0 <= pairs <= layers // 2:
        raise ALPSParameterError(
            f"need layers >= 1 and 0 <= pairs <= layers/2, got {layers}, {pairs}"
        )
    period_rows = 1000.0 / frequency_mhz / sample_interval_ns
    top_row = direct_row + 6 * period_rows
    bottom_row = n_samples - 8 * period_rows
    if bottom_row - top_row < 8 * period_rows:
        raise ALPSParameterError(f"{n_samples} samples are too few for a layered firn profile")
    rng = np.random.default_rng(seed)
    rows = layer_rows(rng, n_samples, n_traces, layers, pairs, top_row, bottom_row)
    strength = rng.uniform(0.3, 1.0, size=(layers, 1))
    variation = np.exp(
        0.25 * np.array([smooth_undulation(rng, n_traces, (100.0, 800.0)) for _ in range(layers)])
    )
    attenuation = 10.0 ** (-attenuation_db / 20.0 * (rows - direct_row) / (n_samples - direct_row))
    amplitude = strength * variation * attenuation
    data, peaks = _render(
        rng,
        rows,
        amplitude,
        n_samples,
        direct_row,
        top_row,
        sample_interval_ns,
        frequency_mhz,
        diffractions,
        noise,
        bursts,
    )
    truth = FirnLayers(
        rows=rows,
        peak_rows=peaks,
        amplitude=amplitude,
        names=tuple(f"L{i + 1:02d}" for i in range(layers)),
        resolvable=_resolvable(rows, amplitude, noise, period_rows),
    )
    rg = Radargram(
        data=data,
        sample_interval_ns=sample_interval_ns,
        frequency_mhz=frequency_mhz,
        antenna="synthetic",
        scans_per_s=scans_per_s,
    )
    if gps:
        rg = replace(rg, **gps_track(rng, n_traces, scans_per_s))
    return rg, truth


def _direct_wave(
    data: np.ndarray, direct_row: float, sample_interval_ns: float, frequency_mhz: float
) -> None:
    """Add the direct coupling wave and antenna ringing, identical on every trace, in place."""
    n_samples, n_traces = data.shape
    t = (np.arange(n_samples) - direct_row) * sample_interval_ns
    f_ghz = frequency_mhz * 1e-3
    trace = DIRECT_WAVE_AMPLITUDE * ricker(t, frequency_mhz)
    ring = 0.5 * np.sin(2 * np.pi * f_ghz * 0.8 * t) * np.exp(-t / 3.0) * (t > 1.0 / f_ghz)
    data += (trace + ring).astype(np.float32)[:, None]


def synthetic_radargram(
    n_samples: int = 2048, n_traces: int = 1000, *, seed: int, **options: Unpack[FirnOptions]
) -> tuple[Radargram, np.ndarray]:
    """A synthetic raw firn radargram and its true layer rows ``[n_layers, n_traces]``.

    Shorthand for :func:`synthetic_firn` returning only ``layers.rows``; ``options`` are the
    keyword options of :func:`synthetic_firn`.
    """
    rg, truth = synthetic_firn(n_samples, n_traces, seed=seed, **options)
    return rg, truth.rows


def synthetic_transect(
    n_files: int = 3,
    n_samples: int = 2048,
    traces_per_file: int = 1000,
    *,
    seed: int,
    **options: Unpack[FirnOptions],
) -> tuple[list[Radargram], list[FirnLayers]]:
    """Consecutive radargram files of one transect, with layers continuous across files.

    One long profile of ``n_files * traces_per_file`` traces is generated by
    :func:`synthetic_firn` and cut into files, so every layer, the GPS track and the trace
    times run on from the last trace of a file to the first trace of the next.

    Returns
    -------
    radargrams, layers
        One radargram and its layers per file.
    """
    rg, truth = synthetic_firn(n_samples, n_files * traces_per_file, seed=seed, **options)
    files, truths = [], []
    for i in range(n_files):
        part = slice(i * traces_per_file, (i + 1) * traces_per_file)
        # Radargram fields by name: the data and every per-trace attribute.
        changes: dict[str, Any] = {"data": np.ascontiguousarray(rg.data[:, part])}
        changes.update(rg.select_traces(part))
        files.append(replace(rg, **changes))
        truths.append(truth.select_traces(part))
    return files, truths


CLOSE_GAP_ROWS = (10.0, 17.0)
"""Range of the separation (rows) of adjacent layers within a close group of
:func:`synthetic_close_firn`."""

GROUP_GAP_ROWS = (24.0, 40.0)
"""Range of the separation (rows) between close groups of :func:`synthetic_close_firn`."""


def _steep_profile(rng: np.random.Generator, n_traces: int, n_steps: int) -> np.ndarray:
    """Common layer shape: a smooth undulation plus ``n_steps`` steep ramps (tanh steps of
    25-60 rows over 40-80 traces, at most 1.5 rows per trace)."""
    x = np.arange(n_traces, dtype=float)
    shape = 6.0 * smooth_undulation(rng, n_traces, (300.0, 1500.0))
    for _ in range(n_steps):
        centre = rng.uniform(0.1, 0.9) * n_traces
        height = rng.choice([-1.0, 1.0]) * rng.uniform(25.0, 60.0)
        width = rng.uniform(40.0, 80.0)
        shape += 0.5 * height * np.tanh((x - centre) / (0.5 * width))
    return shape


def _fading(rng: np.random.Generator, n_traces: int, n_fades: int) -> np.ndarray:
    """Along-track amplitude factor with ``n_fades`` dips to 10-30 % over 40-150 traces."""
    x = np.arange(n_traces, dtype=float)
    factor = np.ones(n_traces)
    for _ in range(n_fades):
        centre = rng.uniform(0.0, n_traces)
        width = rng.uniform(40.0, 150.0)
        depth = 1.0 - rng.uniform(0.1, 0.3)
        factor *= 1.0 - depth * np.exp(-0.5 * ((x - centre) / (0.3 * width)) ** 2)
    return factor


def synthetic_close_firn(
    n_samples: int = 1024,
    n_traces: int = 2000,
    *,
    seed: int,
    noise: float = 0.03,
    bursts: int = 3,
    steep_sections: int = 3,
    fades_per_layer: float = 1.0,
    diffractions: int = 2,
    frequency_mhz: float = 400.0,
    sample_interval_ns: float = DEFAULT_SAMPLE_INTERVAL_NS,
) -> tuple[Radargram, FirnLayers]:
    """A hard synthetic raw firn radargram: groups of close layers, fading, noise bursts and
    steep sections.

    The internal layers come in groups of 2-4 whose adjacent members are
    :data:`CLOSE_GAP_ROWS` (10-17 rows, 0.8-1.3 periods of 400 MHz at the GreenTrACS sample
    interval) apart, the groups :data:`GROUP_GAP_ROWS` apart. All layers share one shape (a
    smooth undulation plus ``steep_sections`` ramps of up to about 1.5 rows per trace), so they
    are nearly conformal and never cross; each gap breathes by about 10 % along track. Every
    layer fades ``fades_per_layer`` times on average to 10-30 % of its strength over 40-150
    traces; ``bursts`` sections carry 4-8 times stronger noise. Attenuation, the direct wave
    and diffractions are as in :func:`synthetic_firn`.

    A layer is ``resolvable`` when its median amplitude is at least :data:`RESOLVABLE_SNR`
    times the background noise (all layers are at least 10 rows from their neighbours, where a
    400 MHz Ricker still has a separate maximum).

    Returns
    -------
    radargram, layers
        The raw radargram (no GPS) and its layers.
    """
    period_rows = 1000.0 / frequency_mhz / sample_interval_ns
    direct_row = 40.0
    top_row = direct_row + 6 * period_rows + 30.0
    bottom_row = n_samples - 8 * period_rows - 30.0
    if bottom_row - top_row < 4 * GROUP_GAP_ROWS[1]:
        raise ALPSParameterError(f"{n_samples} samples are too few for close layer groups")
    rng = np.random.default_rng(seed)
    gaps: list[float] = []
    depth = 0.0
    while True:
        group = int(rng.integers(2, 5))
        step = [rng.uniform(*GROUP_GAP_ROWS)] if gaps else [0.0]
        step += list(rng.uniform(*CLOSE_GAP_ROWS, size=group - 1))
        if depth + sum(step) > bottom_row - top_row:
            break
        gaps += step
        depth += sum(step)
    n_layers = len(gaps)
    breathing = np.array(
        [1.0 + 0.1 * smooth_undulation(rng, n_traces, (200.0, 1000.0)) for _ in range(n_layers)]
    )
    gap_rows = np.array(gaps)[:, None] * breathing
    close = np.array(gaps)[:, None] <= CLOSE_GAP_ROWS[1]
    gap_rows = np.where(close, np.clip(gap_rows, *CLOSE_GAP_ROWS), gap_rows)
    gap_rows[0] = 0.0
    rows = top_row + np.cumsum(gap_rows, axis=0) + _steep_profile(rng, n_traces, steep_sections)
    rows = np.clip(rows, 0.0, n_samples - 1.0)
    strength = rng.uniform(0.4, 1.0, size=(n_layers, 1))
    fades = rng.poisson(fades_per_layer, size=n_layers)
    amplitude = strength * np.array([_fading(rng, n_traces, int(k)) for k in fades])
    amplitude *= 10.0 ** (-1.0 * (rows - direct_row) / (n_samples - direct_row))
    data, peaks = _render(
        rng,
        rows,
        amplitude,
        n_samples,
        direct_row,
        top_row,
        sample_interval_ns,
        frequency_mhz,
        diffractions,
        noise,
        bursts,
    )
    truth = FirnLayers(
        rows=rows,
        peak_rows=peaks,
        amplitude=amplitude,
        names=tuple(f"L{i + 1:02d}" for i in range(n_layers)),
        resolvable=np.median(amplitude, axis=1) >= RESOLVABLE_SNR * noise,
    )
    rg = Radargram(
        data=data,
        sample_interval_ns=sample_interval_ns,
        frequency_mhz=frequency_mhz,
        antenna="synthetic",
        scans_per_s=1.5,
    )
    return rg, truth


def _render(
    rng: np.random.Generator,
    rows: np.ndarray,
    amplitude: np.ndarray,
    n_samples: int,
    direct_row: float,
    top_row: float,
    sample_interval_ns: float,
    frequency_mhz: float,
    diffractions: int,
    noise: float,
    bursts: int,
) -> tuple[np.ndarray, np.ndarray]:
    """The radargram ``[sample, trace]`` of layers at ``rows`` with ``amplitude`` (both
    ``[layer, trace]``), the direct wave, diffractions and noise; and the rows of the layers'
    peaks before noise. Draws from ``rng`` in a fixed order (the sample data depend on it)."""
    data = np.zeros((n_samples, rows.shape[1]), dtype=np.float32)
    for r, a in zip(rows, amplitude):
        add_wavelets(data, r, a, sample_interval_ns, frequency_mhz)
    _direct_wave(data, direct_row, sample_interval_ns, frequency_mhz)
    peaks = peak_rows(data, rows)
    _diffractions(
        rng, data, diffractions, top_row, DIFFRACTION_AMPLITUDE, sample_interval_ns, frequency_mhz
    )
    data += _noise(rng, data.shape, noise, bursts)
    return data, peaks
