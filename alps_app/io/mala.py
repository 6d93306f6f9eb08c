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
  (decimal degrees; NMEA ``ddmm.mmmm`` in files whose values exceed 90/180), altitude, unit
  ``M``, and a quality figure. Lines that are not such a fix are skipped (counted in the
  header). Positions and times are interpolated linearly between fixes; traces before the first
  or after the last fix have no position (NaN), none is invented.
"""

from __future__ import annotations

import datetime as dt
import os
import re
from pathlib import Path
from typing import Any

import numpy as np

from alps_app.errors import ALPSFormatError
from alps_app.io.geolocate import sibling_file
from alps_app.io.gps_track import interpolate_to_traces, make_track
from alps_app.io.radargram import Radargram, TracePositions

DATA_SUFFIXES: dict[str, np.dtype[Any]] = {".rd3": np.dtype("<i2"), ".rd7": np.dtype("<i4")}
"""Trace file suffixes and their sample types."""

MAX_SAMPLES = 1 << 20
"""Largest ``SAMPLES`` accepted (a header beyond it is damaged)."""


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


def _cor_time(date: str, time: str) -> float:
    """POSIX time of a ``.cor`` date and UTC time, NaN when they are not a valid time."""
    try:
        return dt.datetime.fromisoformat(f"{date}T{time}").replace(tzinfo=dt.UTC).timestamp()
    except ValueError:
        return np.nan


def _nmea_degrees(value: np.ndarray) -> np.ndarray:
    degrees = np.floor(value / 100.0)
    return degrees + (value - 100.0 * degrees) / 60.0


def _cor_fixes(path: Path, n_traces: int) -> tuple[dict[str, np.ndarray], int]:
    """Per-trace lat, lon, elevation, time interpolated from a ``.cor`` file, and the number
    of lines that are not a fix (skipped).

    Positions are decimal degrees; a file whose latitudes exceed 90 or longitudes 180 holds
    NMEA ``ddmm.mmmm`` values (older recorders) and is converted.
    """
    rows = []
    skipped = 0
    try:
        text = path.read_bytes().decode("latin-1")
    except OSError as exc:
        raise ALPSFormatError(path, f"cannot read MALA GPS file ({exc.strerror})") from exc
    for line in text.splitlines():
        f = line.split()
        if not f:
            continue
        try:
            trace, lat, lon = int(f[0]), float(f[3]), float(f[5])
            hemi_lat, hemi_lon = f[4].upper(), f[6].upper()
            alt = float(f[7]) if len(f) > 7 else np.nan
        except (IndexError, ValueError):
            skipped += 1
            continue
        if (
            trace < 1
            or hemi_lat not in ("N", "S")
            or hemi_lon not in ("E", "W")
            or not (0 <= lat < 9000 and 0 <= lon < 18000)
        ):
            skipped += 1
            continue
        sign_lat, sign_lon = (-1 if hemi_lat == "S" else 1), (-1 if hemi_lon == "W" else 1)
        rows.append((trace - 1, sign_lat, lat, sign_lon, lon, alt, _cor_time(f[1], f[2])))
    if not rows:
        raise ALPSFormatError(path, "no GPS fix in the file")
    a = np.array(rows, dtype=float)
    lats, lons = a[:, 2], a[:, 4]
    if lats.max() > 90 or lons.max() > 180:
        lats, lons = _nmea_degrees(lats), _nmea_degrees(lons)
    ok = (lats <= 90) & (lons <= 180)
    a, lats, lons = a[ok], lats[ok], lons[ok]
    skipped += int((~ok).sum())
    if not len(a):
        raise ALPSFormatError(path, "no GPS fix with a position in range")
    track = make_track(a[:, 0], a[:, 1] * lats, a[:, 3] * lons, a[:, 5], a[:, 6], has_date=True)
    return interpolate_to_traces(track, n_traces), skipped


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
    rad = sibling_file(p, ".rad")
    if rad is None:
        raise ALPSFormatError(path, "MALA profile without its .rad header")
    if p.suffix.lower() in DATA_SUFFIXES and p.is_file():
        data_file: Path | None = p
    else:
        data_file = next((f for s in DATA_SUFFIXES if (f := sibling_file(p, s)) is not None), None)
    if data_file is None:
        raise ALPSFormatError(path, "MALA profile without its .rd3/.rd7 trace file")
    fields = read_rad_header(rad)
    samples = _number(rad, fields, "SAMPLES", 0, MAX_SAMPLES)
    if samples != int(samples):
        raise ALPSFormatError(rad, f"header field SAMPLES = {samples:g} is not a whole number")
    n_samples = int(samples)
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
    positions = TracePositions(lat=None, lon=None, elevation=None)
    times = None
    sources = [str(data_file), str(rad)]
    cor = sibling_file(p, ".cor")
    if cor is not None:
        fixes, skipped = _cor_fixes(cor, n_traces)
        if skipped:
            header["cor_note"] = f"{skipped} line(s) of {cor.name} are not a GPS fix; skipped"
        positions = TracePositions(lat=fixes["lat"], lon=fixes["lon"], elevation=fixes["elevation"])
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
