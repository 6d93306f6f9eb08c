"""Find and apply the GPS record stored beside a radargram file (``.DZG``, else ``.KML``).

The sidecar has the radargram's stem and a ``.DZG``/``.dzg`` (scan-numbered fixes, see
:mod:`alps_app.io.dzg`) or ``.KML``/``.kml`` suffix (vertices spread uniformly over the traces,
see :func:`alps_app.io.gps_track.spread_over_traces`); :func:`geolocate_traces` gives the order
of preference. Without a usable record, positions are NaN and a :class:`UserWarning` says so;
consumers then use the trace number as along-track axis.
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from alps_app.errors import ALPSFormatError
from alps_app.io.dzg import read_dzg
from alps_app.io.gps_track import GpsTrack, interpolate_to_traces, spread_over_traces
from alps_app.io.kml import read_kml_track

STACKED_SCAN_RATIO = 1.5
"""A DZG whose last scan number exceeds this many times the trace count describes the
acquisition before stacking, not the traces of the file."""


def sibling_file(path: str | os.PathLike[str], suffix: str) -> Path | None:
    """The file next to ``path`` with the same stem and ``suffix`` in any letter case."""
    p = Path(path)
    if not p.parent.is_dir():
        return None
    matches = sorted(
        c
        for c in p.parent.iterdir()
        if c.stem == p.stem and c.suffix.lower() == suffix.lower() and c.is_file()
    )
    return matches[0] if matches else None


@dataclass(frozen=True)
class TraceGeolocation:
    """Per-trace positions and times from a GPS sidecar file (NaN where unknown)."""

    lat: np.ndarray
    lon: np.ndarray
    elevation: np.ndarray
    time: np.ndarray
    time_has_date: bool
    source: Path | None


def _warn(message: str) -> None:
    warnings.warn(message, UserWarning, stacklevel=4)


def _dzg_track(dzg: Path, n_traces: int, has_kml: bool) -> GpsTrack | None:
    """The DZG fixes at trace indices, or None when the KML should be used instead."""
    try:
        track = read_dzg(dzg)
    except ALPSFormatError as exc:
        _warn(f"{exc}; GPS record ignored")
        return None
    except Exception as exc:  # damaged GPS never makes the radargram unreadable
        _warn(f"{dzg}: unreadable GPS record ({type(exc).__name__}: {exc}); GPS record ignored")
        return None
    last = float(track.index[-1])
    if last <= STACKED_SCAN_RATIO * n_traces:
        return track
    if has_kml:
        return None
    _warn(
        f"{dzg}: scan numbers run to {last:g} for {n_traces} traces (a record of the "
        "acquisition before stacking?); scan numbers rescaled onto the traces"
    )
    index = track.index * (n_traces - 1) / last
    return GpsTrack(index, track.lat, track.lon, track.elevation, track.time, track.has_date)


def _kml_track(kml: Path, n_traces: int) -> GpsTrack | None:
    try:
        return spread_over_traces(read_kml_track(kml), n_traces)
    except ALPSFormatError as exc:
        _warn(f"{exc}; GPS record ignored")
        return None
    except Exception as exc:  # damaged GPS never makes the radargram unreadable
        _warn(f"{kml}: unreadable GPS record ({type(exc).__name__}: {exc}); GPS record ignored")
        return None


def geolocate_traces(path: str | os.PathLike[str], n_traces: int) -> TraceGeolocation:
    """Positions of the ``n_traces`` traces of the radargram file ``path`` from its sidecar.

    Order of preference: the DZG; the KML when the DZG is missing, malformed, or numbers
    scans beyond :data:`STACKED_SCAN_RATIO` times the trace count (then it describes the
    acquisition before stacking and the per-trace KML is the better record); the DZG with its
    scan numbers rescaled onto the traces when there is no KML. A malformed sidecar is skipped
    with a warning, so damaged GPS never makes the radargram unreadable.
    """
    p = Path(path)
    dzg, kml = sibling_file(p, ".dzg"), sibling_file(p, ".kml")
    track, source = None, None
    if dzg is not None:
        track, source = _dzg_track(dzg, n_traces, kml is not None), dzg
    if track is None and kml is not None:
        track, source = _kml_track(kml, n_traces), kml
    if track is None:
        _warn(
            f"{path}: no usable .DZG or .KML GPS file; positions are unknown and the "
            "along-track axis is the trace number"
        )
        nan = np.full(n_traces, np.nan)
        return TraceGeolocation(nan, nan.copy(), nan.copy(), nan.copy(), False, None)
    per_trace = interpolate_to_traces(track, n_traces)
    return TraceGeolocation(
        per_trace["lat"],
        per_trace["lon"],
        per_trace["elevation"],
        per_trace["time"],
        track.has_date,
        source,
    )
