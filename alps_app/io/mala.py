"""MALA RAMAC / ProEx profiles: ``.rd3`` or ``.rd7`` traces, ``.rad`` header, optional ``.cor`` GPS.

Layout (MALA GeoScience file formats, as written by RAMAC and ProEx):

* ``NAME.rad``: text, one ``KEY:VALUE`` per line. Used: ``SAMPLES`` (samples per trace),
  ``FREQUENCY`` (sampling frequency, MHz, so the sample interval is ``1000 / FREQUENCY`` ns),
  ``LAST TRACE`` (trace count as recorded), ``ANTENNAS`` (antenna name, its leading number
  taken as the centre frequency in MHz), ``TIME INTERVAL`` (s between traces in time mode),
  ``DISTANCE INTERVAL`` (m between traces in distance mode), ``ANTENNA SEPARATION`` (m).
  Every key is kept in the radargram header.
* ``NAME.rd3``: little-endian int16 samples, trace after trace (``SAMPLES`` per trace);
  ``NAME.rd7``: the same with int32 samples (ProEx). The trace count is the file size divided
  by the trace size.
* ``NAME.cor`` (optional): one fix per line, whitespace separated: trace number (1-based),
  date ``YYYY-MM-DD``, time ``HH:MM:SS[.s]`` (UTC), latitude, ``N``/``S``, longitude, ``E``/``W``
  (decimal degrees), altitude, unit ``M``, and a quality figure. Positions and times are
  interpolated linearly between fixes; traces before the first or after the last fix have no
  position (NaN), none is invented.
"""

from __future__ import annotations

import datetime as dt
import os
import re
from pathlib import Path
from typing import Any

import numpy as np

from alps_app.errors import ALPSFormatError
from alps_app.io.gps_track import interpolate_to_traces, make_track
from alps_app.io.radargram import Radargram

DATA_SUFFIXES = {".rd3": np.dtype("<i2"), ".rd7": np.dtype("<i4")}
"""Trace file suffixes and their sample types."""

SUFFIXES = (*DATA_SUFFIXES, ".rad", ".cor")

MAX_SAMPLES = 1 << 20
"""Largest ``SAMPLES`` accepted (a header beyond it is damaged)."""


def _sibling(path: Path, suffix: str) -> Path | None:
    for candidate in (path.with_suffix(suffix), path.with_suffix(suffix.upper())):
        if candidate.is_file():
            return candidate
    return None


def read_rad_header(path: str | os.PathLike[str]) -> dict[str, str]:
    """The ``KEY:VALUE`` fields of a ``.rad`` header (keys upper case, values stripped)."""
    try:
        text = Path(path).read_bytes().decode("latin-1")
    except OSError as exc:
        raise ALPSFormatError(path, f"cannot read MALA header ({exc.strerror})") from exc
    fields = {}
    for line in text.splitlines():
        key, sep, value = line.partition(":")
        if sep and key.strip():
            fields[key.strip().upper()] = value.strip()
    if "SAMPLES" not in fields or "FREQUENCY" not in fields:
        raise ALPSFormatError(path, "not a MALA .rad header (no SAMPLES or FREQUENCY field)")
    return fields


def _number(path: Path, fields: dict[str, str], key: str, low: float, high: float) -> float:
    try:
        value = float(fields[key])
    except (KeyError, ValueError):
        raise ALPSFormatError(path, f"header field {key} is missing or not a number") from None
    if not low < value <= high:
        raise ALPSFormatError(path, f"header field {key} = {value:g} is out of range")
    return value


def _optional(fields: dict[str, str], key: str) -> float | None:
    try:
        value = float(fields.get(key, ""))
    except ValueError:
        return None
    return value if np.isfinite(value) and value > 0 else None


def antenna_frequency_mhz(name: str) -> float | None:
    """Centre frequency (MHz) from a MALA antenna name such as ``500_shielded`` or ``250 MHz``."""
    m = re.match(r"\s*(\d+(?:\.\d+)?)(?![\d.])", name)
    return float(m.group(1)) if m and float(m.group(1)) > 0 else None


def _cor_fixes(path: Path, n_traces: int) -> dict[str, np.ndarray]:
    """Per-trace lat, lon, elevation, time interpolated from a ``.cor`` file."""
    rows = []
    try:
        text = path.read_bytes().decode("latin-1")
    except OSError as exc:
        raise ALPSFormatError(path, f"cannot read MALA GPS file ({exc.strerror})") from exc
    for number, line in enumerate(text.splitlines(), start=1):
        f = line.split()
        if not f:
            continue
        try:
            trace = int(f[0])
            when = dt.datetime.fromisoformat(f"{f[1]}T{f[2]}").replace(tzinfo=dt.UTC)
            lat, lon = float(f[3]), float(f[5])
            hemi_lat, hemi_lon = f[4].upper(), f[6].upper()
            alt = float(f[7]) if len(f) > 7 else np.nan
        except (IndexError, ValueError):
            raise ALPSFormatError(path, f"line {number} is not a MALA GPS fix") from None
        if hemi_lat not in "NS" or hemi_lon not in "EW" or not (0 <= lat <= 90 and 0 <= lon <= 180):
            raise ALPSFormatError(path, f"line {number}: position out of range")
        rows.append(
            (
                trace - 1,
                -lat if hemi_lat == "S" else lat,
                -lon if hemi_lon == "W" else lon,
                alt,
                when.timestamp(),
            )
        )
    if not rows:
        raise ALPSFormatError(path, "no GPS fix in the file")
    a = np.array(rows, dtype=float)
    track = make_track(a[:, 0], a[:, 1], a[:, 2], a[:, 3], a[:, 4], has_date=True)
    return interpolate_to_traces(track, n_traces)


def read_mala(path: str | os.PathLike[str]) -> Radargram:
    """Read a MALA profile given any of its ``.rd3``/``.rd7``, ``.rad`` or ``.cor`` files.

    Returns
    -------
    Radargram
        Amplitudes in recorder counts, ``first_sample = 0``, positions from the ``.cor`` file
        when there is one (NaN for traces outside the fixes), the ``.rad`` fields in
        ``header["rad"]``.

    Raises
    ------
    ALPSFormatError
        A missing ``.rad`` or trace file, header fields out of range, a trace file that is not
        a whole number of traces, a malformed ``.cor`` line.
    """
    p = Path(path)
    rad = _sibling(p, ".rad")
    if rad is None:
        raise ALPSFormatError(path, "MALA profile without its .rad header")
    if p.suffix.lower() in DATA_SUFFIXES and p.is_file():
        data_file: Path | None = p
    else:
        data_file = next((f for s in DATA_SUFFIXES if (f := _sibling(p, s)) is not None), None)
    if data_file is None:
        raise ALPSFormatError(path, "MALA profile without its .rd3/.rd7 trace file")
    fields = read_rad_header(rad)
    n_samples = int(_number(rad, fields, "SAMPLES", 0, MAX_SAMPLES))
    frequency = _number(rad, fields, "FREQUENCY", 0, 1e6)
    dtype = DATA_SUFFIXES[data_file.suffix.lower()]
    size = data_file.stat().st_size
    trace_bytes = n_samples * dtype.itemsize
    if size == 0 or size % trace_bytes:
        raise ALPSFormatError(
            data_file,
            f"{size} bytes is not a whole number of {n_samples}-sample traces (truncated?)",
        )
    raw = np.fromfile(data_file, dtype=dtype).reshape(-1, n_samples).T
    n_traces = raw.shape[1]
    header: dict[str, Any] = {"format": "MALA RAMAC/ProEx", "rad": fields}
    last = fields.get("LAST TRACE", "")
    if last.isdigit() and int(last) != n_traces:
        header["note"] = f"LAST TRACE = {last}, the trace file holds {n_traces} traces"
    positions: dict[str, np.ndarray | None] = {"lat": None, "lon": None, "elevation": None}
    times = None
    sources = [str(data_file), str(rad)]
    cor = _sibling(p, ".cor")
    if cor is not None:
        fixes = _cor_fixes(cor, n_traces)
        positions = {k: fixes[k] for k in ("lat", "lon", "elevation")}
        times = fixes["time"]
        sources.append(str(cor))
    antenna = fields.get("ANTENNAS", "")
    interval_s = _optional(fields, "TIME INTERVAL")
    interval_m = _optional(fields, "DISTANCE INTERVAL")
    return Radargram(
        data=raw.astype(np.float32),
        sample_interval_ns=1000.0 / frequency,
        frequency_mhz=antenna_frequency_mhz(antenna),
        antenna=antenna,
        scans_per_s=1.0 / interval_s if interval_s else None,
        scans_per_m=1.0 / interval_m if interval_m else None,
        trace_time=times,
        sources=tuple(sources),
        header=header,
        **positions,
    )
