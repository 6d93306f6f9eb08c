"""The :class:`Radargram`: one GPR profile with its axes, geolocation and processing history.

Conventions (used by every reader, processing step and the picking core):

* ``data`` is float32 with axis order ``[sample, trace]``.
* Sample (row) indices are 0-based **rows of ``data``**. ``first_sample`` records which sample of
  the *full recorded trace* row 0 is: readgssi drops the first sample of every GSSI trace (the
  trace-header word), so a DZT read through readgssi has ``first_sample = 1``; a MATLAB matrix
  keeps every sample (``first_sample = 0``). The original ALPS stored 1-based indices of the full
  trace, so an ALPS index ``k`` is row ``k - 1 - first_sample`` here
  (:meth:`Radargram.row_from_alps_index` and :meth:`Radargram.alps_index_from_row`).
* Two-way travel time of row ``j`` is ``(j - time_zero_sample) * sample_interval_ns`` (ns) and
  depth is ``twtt * c / (2 sqrt(permittivity))`` (m), with ``c`` the speed of light in vacuum.
* Per-trace arrays (``trace_time``, ``lat``, ``lon``, ``elevation``, ``distance``) have length
  ``n_traces`` and hold NaN where a value is unknown.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field, replace
from typing import Any, TypedDict

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.geodesy import along_track_distance_m

SPEED_OF_LIGHT_M_PER_NS = 0.299792458
"""Speed of light in vacuum, m/ns."""

EARTH_RADIUS_M = 6_371_008.8
"""Mean Earth radius (IUGG), m, used by the haversine distance."""

SAMPLE_INTERVAL_RANGE_NS = (1e-4, 1e4)
"""Sample intervals accepted, ns: from 10 THz sampling to 100 kHz (a 1 MHz deep-ice radar
samples at about 10 ns); outside, the value is damage, not a radar."""

PERMITTIVITY_RANGE = (1.0, 100.0)
"""Relative permittivities accepted: vacuum to above water (about 88 at 0 C)."""

MAX_FIRST_SAMPLE = 1_000_000
"""Largest ``first_sample`` accepted (rows dropped before the data; a GSSI trace has at most
32,767 samples)."""


def physical_value(name: str, value: object, low: float, high: float) -> float:
    """``value`` as a float when it is a finite number in ``[low, high]``.

    Raises
    ------
    ALPSParameterError
        Not a number, not finite, or out of range; the message names ``name`` and the range.
    """
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError, OverflowError):
        raise ALPSParameterError(f"{name} must be a number, got {value!r}") from None
    if not (math.isfinite(number) and low <= number <= high):
        raise ALPSParameterError(
            f"{name} must be a finite number in [{low:g}, {high:g}], got {value!r}"
        )
    return number


def haversine_m(
    lat1: np.ndarray, lon1: np.ndarray, lat2: np.ndarray, lon2: np.ndarray
) -> np.ndarray:
    """Great-circle distance (m) between points given in decimal degrees (arrays broadcast)."""
    p1, p2 = np.radians(lat1), np.radians(lat2)
    dphi = p2 - p1
    dlmb = np.radians(np.asarray(lon2) - np.asarray(lon1))
    a = np.sin(dphi / 2) ** 2 + np.cos(p1) * np.cos(p2) * np.sin(dlmb / 2) ** 2
    return 2 * EARTH_RADIUS_M * np.arcsin(np.sqrt(np.clip(a, 0.0, 1.0)))


def twtt_from_rows(
    rows: np.ndarray | float, sample_interval_ns: float, time_zero_sample: float
) -> np.ndarray:
    """Two-way travel time (ns) of 0-based ``rows``: ``(row - time_zero) * dt``."""
    return (np.asarray(rows, dtype=float) - time_zero_sample) * sample_interval_ns


def depth_from_twtt(twtt_ns: np.ndarray | float, permittivity: float) -> np.ndarray:
    """Depth (m) reached at two-way time ``twtt_ns`` (ns): ``twtt c / (2 sqrt(eps_r))``."""
    return np.asarray(twtt_ns, dtype=float) * SPEED_OF_LIGHT_M_PER_NS / np.sqrt(permittivity) / 2.0


def row_from_alps_index(k: np.ndarray | int, first_sample: int) -> np.ndarray:
    """0-based rows of 1-based full-trace sample indices ``k`` (the ALPS layer-file convention)."""
    return np.asarray(k, dtype=np.int64) - 1 - first_sample


def alps_index_from_row(row: np.ndarray | int, first_sample: int) -> np.ndarray:
    """1-based full-trace sample indices (the ALPS layer-file convention) of 0-based ``row``."""
    return np.asarray(row, dtype=np.int64) + 1 + first_sample


@dataclass(frozen=True)
class ProcessingStep:
    """One entry of a radargram's processing history: a step name and its parameters."""

    name: str
    params: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "params": dict(self.params)}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> ProcessingStep:
        return cls(str(d["name"]), dict(d.get("params", {})))


class TracePositions(TypedDict):
    """The per-trace positions a reader found: decimal degrees and metres (None: not in the
    file), passed on as ``Radargram(..., **positions)``."""

    lat: np.ndarray | None
    lon: np.ndarray | None
    elevation: np.ndarray | None


_PER_TRACE = ("trace_time", "lat", "lon", "elevation", "distance", "source_trace")

RECORDED_SURFACE_KEY = "surface_row"
"""Header key under which a reader offers the surface row per trace that the file recorded
(a list, None where unknown), such as the CReSIS ``Surface``."""


def recorded_surface_rows(rg: Radargram) -> np.ndarray | None:
    """The surface row of every trace as recorded in the file (NaN where unknown).

    None when the file recorded none, or once processing has been applied (a processed
    radargram's rows no longer match the file's).
    """
    rows = rg.header.get(RECORDED_SURFACE_KEY)
    if rg.history or not isinstance(rows, list) or len(rows) != rg.n_traces:
        return None
    return np.array([np.nan if r is None else float(r) for r in rows])


@dataclass
class Radargram:
    """A GPR profile: amplitudes ``[sample, trace]`` plus everything needed to place them.

    Attributes
    ----------
    data
        float32 amplitudes, shape ``(n_samples, n_traces)``.
    sample_interval_ns
        Time between two samples, ns.
    time_zero_sample
        Row (may be fractional) at which two-way time is zero (the snow surface after time-zero
        correction).
    permittivity
        Relative permittivity used to turn two-way time into depth (2.0 for firn by default).
    first_sample
        Index in the full recorded trace of row 0 (1 for DZT read through readgssi).
    frequency_mhz, antenna
        Antenna centre frequency (MHz) and name, when known.
    scans_per_m, scans_per_s
        Acquisition rates (0 or None when not recorded).
    trace_time
        Per-trace acquisition time, POSIX seconds (UTC).
    lat, lon, elevation
        Per-trace position, decimal degrees and metres.
    distance
        Per-trace along-track distance (m). When None it is the geodesic distance along the
        GPS track (:func:`alps_app.geodesy.along_track_distance_m`).
    sources
        Paths of the file(s) the profile was read from.
    history
        Ordered processing steps applied since reading.
    header
        Raw header fields of the source format (for DZT the readgssi header, JSON-safe values).
    channel
        Channel read from a multi-channel file.
    source_trace
        Position of each trace among the traces it was processed from (mean index of the
        input traces averaged into it), set before processing so layers can follow the traces
        through stacking, distance normalisation and cropping; None when not tracked (not
        saved in files).
    """

    data: np.ndarray
    sample_interval_ns: float
    time_zero_sample: float = 0.0
    permittivity: float = 2.0
    first_sample: int = 0
    frequency_mhz: float | None = None
    antenna: str = ""
    scans_per_m: float | None = None
    scans_per_s: float | None = None
    trace_time: np.ndarray | None = None
    lat: np.ndarray | None = None
    lon: np.ndarray | None = None
    elevation: np.ndarray | None = None
    distance: np.ndarray | None = None
    sources: tuple[str, ...] = ()
    history: tuple[ProcessingStep, ...] = ()
    header: dict[str, Any] = field(default_factory=dict)
    channel: int = 0
    source_trace: np.ndarray | None = None

    def __post_init__(self) -> None:
        self.data = np.asarray(self.data, dtype=np.float32)
        if self.data.ndim != 2:
            raise ALPSParameterError(
                f"radargram data must be 2-D [sample, trace], got {self.data.shape}"
            )
        if not (self.sample_interval_ns > 0):
            raise ALPSParameterError(
                f"sample interval must be > 0 ns, got {self.sample_interval_ns}"
            )
        if not (self.permittivity >= 1.0):
            raise ALPSParameterError(f"relative permittivity must be >= 1, got {self.permittivity}")
        physical_value("sample_interval_ns", self.sample_interval_ns, *SAMPLE_INTERVAL_RANGE_NS)
        physical_value("permittivity", self.permittivity, *PERMITTIVITY_RANGE)
        physical_value("first_sample", self.first_sample, 0, MAX_FIRST_SAMPLE)
        physical_value("time_zero_sample", self.time_zero_sample, -1e7, 1e7)
        for name in _PER_TRACE:
            v = getattr(self, name)
            if v is None:
                continue
            v = np.asarray(v, dtype=float)
            if v.shape != (self.n_traces,):
                raise ALPSParameterError(
                    f"{name} must have one value per trace ({self.n_traces}), got shape {v.shape}"
                )
            setattr(self, name, v)
        self.sources = tuple(str(s) for s in self.sources)
        self.history = tuple(self.history)

    # --- shape and axes -------------------------------------------------------------------
    @property
    def n_samples(self) -> int:
        return int(self.data.shape[0])

    @property
    def n_traces(self) -> int:
        return int(self.data.shape[1])

    @property
    def range_ns(self) -> float:
        """Length of the recorded time window, ns."""
        return self.n_samples * self.sample_interval_ns

    @property
    def velocity_m_per_ns(self) -> float:
        """Wave speed in the medium, m/ns."""
        return SPEED_OF_LIGHT_M_PER_NS / np.sqrt(self.permittivity)

    def twtt_ns(self, rows: np.ndarray | float | None = None) -> np.ndarray:
        """Two-way travel time (ns) of the given rows (all rows when None)."""
        r = np.arange(self.n_samples, dtype=float) if rows is None else rows
        return twtt_from_rows(r, self.sample_interval_ns, self.time_zero_sample)

    def depth_m(self, rows: np.ndarray | float | None = None) -> np.ndarray:
        """Depth (m) of the given rows below the time-zero surface (all rows when None)."""
        return depth_from_twtt(self.twtt_ns(rows), self.permittivity)

    @property
    def has_gps(self) -> bool:
        return self.lat is not None and self.lon is not None and bool(np.isfinite(self.lat).any())

    @property
    def gps_fraction(self) -> float:
        """Fraction of traces with a finite position."""
        if self.lat is None or self.lon is None or self.n_traces == 0:
            return 0.0
        return float(np.mean(np.isfinite(self.lat) & np.isfinite(self.lon)))

    def distance_m(self) -> np.ndarray:
        """Along-track distance per trace (m): stored, else geodesic from GPS, else NaN."""
        if self.distance is not None:
            return self.distance
        if self.lat is not None and self.lon is not None and self.has_gps:
            return along_track_distance_m(self.lat, self.lon)
        return np.full(self.n_traces, np.nan)

    @property
    def length_m(self) -> float:
        """Along-track length of the profile (m), NaN without positions."""
        d = self.distance_m()
        return float(np.nanmax(d) - np.nanmin(d)) if np.isfinite(d).any() else float("nan")

    # --- ALPS index convention ----------------------------------------------------------
    def row_from_alps_index(self, k: np.ndarray | int) -> np.ndarray:
        """Convert 1-based full-trace sample indices (ALPS layer files) to 0-based rows."""
        return row_from_alps_index(k, self.first_sample)

    def alps_index_from_row(self, row: np.ndarray | int) -> np.ndarray:
        """Convert 0-based rows to 1-based full-trace sample indices (ALPS layer files)."""
        return alps_index_from_row(row, self.first_sample)

    # --- derivation helpers used by processing steps ----------------------------------------
    def with_step(self, name: str, data: np.ndarray | None = None, **changes: Any) -> Radargram:
        """Return a copy with new ``data`` and attribute ``changes``, recording a history step.

        ``changes`` may contain a ``params`` dict for the history entry; all other keys replace
        attributes of the radargram.
        """
        params = changes.pop("params", {})
        new = replace(
            self,
            data=self.data if data is None else data,
            history=(*self.history, ProcessingStep(name, dict(params))),
            header=copy.deepcopy(self.header),
            **changes,
        )
        return new

    def select_traces(self, index: np.ndarray | slice) -> dict[str, np.ndarray | None]:
        """Per-trace attributes restricted to ``index``, as keyword arguments for ``with_step``."""
        out: dict[str, np.ndarray | None] = {}
        for name in _PER_TRACE:
            v = getattr(self, name)
            out[name] = None if v is None else v[index]
        return out

    def __repr__(self) -> str:
        src = ", ".join(self.sources) or "memory"
        return (
            f"Radargram({self.n_samples} samples x {self.n_traces} traces, "
            f"dt={self.sample_interval_ns:g} ns, eps_r={self.permittivity:g}, "
            f"gps={self.gps_fraction:.0%}, steps={len(self.history)}, source={src})"
        )
