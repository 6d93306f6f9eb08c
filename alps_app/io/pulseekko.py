"""Sensors & Software pulseEKKO profiles: ``.HD`` header, ``.DT1`` traces, optional ``.GPS``.

Layout (Sensors & Software, *pulseEKKO PRO / pulseEKKO data file formats*):

* ``NAME.HD``: text. A free first line (the job number), lines of ``KEY = VALUE``. Used:
  ``NUMBER OF TRACES``, ``NUMBER OF PTS/TRC`` (samples per trace), ``TOTAL TIME WINDOW`` (ns;
  the sample interval is the window divided by the samples per trace), ``TIMEZERO AT POINT``
  (1-based sample of time zero, may be fractional), ``NOMINAL FREQUENCY`` (MHz), ``POSITION
  UNITS`` (``m`` or ``ft``), ``STEP SIZE USED``, ``ANTENNA SEPARATION``. The second line
  holding a ``YYYY-MM-DD`` (or ``DD/MM/YYYY``) date is kept as the survey date. Every field is
  kept in the radargram header.
* ``NAME.DT1``: for every trace a 128-byte header of 25 little-endian float32 words and a
  28-byte comment, then the samples (int16, or int32 when word 6, bytes per point, is 4).
  Words used (1-based): 1 trace number, 2 position (in ``POSITION UNITS``), 3 points per trace,
  6 bytes per point, 24 time of day (s after midnight).
* ``NAME.GPS`` (optional): pairs of lines, ``Trace #N at position X`` then the NMEA ``$GPGGA``
  sentence recorded at trace ``N`` (1-based). Positions are interpolated linearly between
  fixes; traces outside them have no position.

A projected ``NAME_GPS.xyz`` file (x, y, z per position, without its projection) is not read:
its coordinates cannot be placed on the globe.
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
from alps_app.io.nmea import Fix, split_sentence
from alps_app.io.radargram import Radargram

TRACE_HEADER_BYTES = 128
"""Size of the header in front of every trace of a ``.DT1`` file."""

FEET_M = 0.3048
MAX_SAMPLES = 1 << 20


def read_hd_header(path: str | os.PathLike[str]) -> dict[str, str]:
    """The ``KEY = VALUE`` fields of a ``.HD`` header (keys upper case), plus ``DATE``."""
    try:
        text = Path(path).read_bytes().decode("latin-1")
    except OSError as exc:
        raise ALPSFormatError(path, f"cannot read pulseEKKO header ({exc.strerror})") from exc
    fields: dict[str, str] = {}
    for line in text.splitlines():
        key, sep, value = line.partition("=")
        if sep and key.strip():
            fields[key.strip().upper()] = value.strip()
        elif "DATE" not in fields and re.fullmatch(r"\s*[\d/-]{8,10}\s*", line):
            fields["DATE"] = line.strip()
    if "NUMBER OF PTS/TRC" not in fields or "TOTAL TIME WINDOW" not in fields:
        raise ALPSFormatError(
            path, "not a pulseEKKO .HD header (no NUMBER OF PTS/TRC or TOTAL TIME WINDOW)"
        )
    return fields


def _number(path: Path, fields: dict[str, str], key: str, low: float, high: float) -> float:
    try:
        value = float(fields[key].split()[0])
    except (KeyError, ValueError, IndexError):
        raise ALPSFormatError(path, f"header field {key} is missing or not a number") from None
    if not low <= value <= high:
        raise ALPSFormatError(path, f"header field {key} = {value:g} is out of range")
    return value


def _survey_midnight(fields: dict[str, str]) -> float | None:
    """POSIX time of midnight UTC of the survey date, None when the header has none."""
    for fmt in ("%Y-%m-%d", "%d/%m/%Y", "%m/%d/%Y"):
        try:
            day = dt.datetime.strptime(fields.get("DATE", ""), fmt)
        except ValueError:
            continue
        return day.replace(tzinfo=dt.UTC).timestamp()
    return None


def _gps(path: Path, n_traces: int) -> dict[str, np.ndarray]:
    """Per-trace lat, lon, elevation, time of day from a ``.GPS`` file."""
    try:
        lines = path.read_bytes().decode("ascii", errors="replace").splitlines()
    except OSError as exc:
        raise ALPSFormatError(path, f"cannot read pulseEKKO GPS file ({exc.strerror})") from exc
    fixes: list[Fix] = []
    trace = None
    for line in lines:
        m = re.match(r"\s*Trace\s*#\s*(\d+)", line, flags=re.IGNORECASE)
        if m:
            trace = int(m.group(1)) - 1
            continue
        fields = split_sentence(line, require_checksum=False)
        if trace is None or not fields or not fields[0].endswith("GGA"):
            continue
        fix = Fix(trace)
        try:
            fix.take_gga(fields)
        except (ValueError, IndexError):
            continue
        if np.isfinite(fix.lat) and np.isfinite(fix.lon):
            fixes.append(fix)
        trace = None
    if not fixes:
        raise ALPSFormatError(path, "no 'Trace #' line followed by a valid $GPGGA position")
    track = make_track(
        np.array([f.scan for f in fixes], dtype=float),
        np.array([f.lat for f in fixes]),
        np.array([f.lon for f in fixes]),
        np.array([f.elevation for f in fixes]),
        np.array([f.time for f in fixes]),
    )
    return interpolate_to_traces(track, n_traces)


def read_pulseekko(path: str | os.PathLike[str]) -> Radargram:
    """Read a pulseEKKO profile given its ``.HD`` or ``.DT1`` file.

    Returns
    -------
    Radargram
        Amplitudes in recorder counts, time zero from ``TIMEZERO AT POINT``, along-track
        distance (m) from the trace positions, GPS from the ``.GPS`` file when there is one;
        the header fields in ``header["hd"]`` and the trace positions in the header units in
        ``header["positions"]``.

    Raises
    ------
    ALPSFormatError
        A missing ``.HD`` or ``.DT1``, header fields out of range, a ``.DT1`` shorter than the
        header says or whose trace headers disagree with it.
    """
    p = Path(path)
    hd, dt1 = sibling_file(p, ".hd"), sibling_file(p, ".dt1")
    if hd is None or dt1 is None:
        raise ALPSFormatError(path, "pulseEKKO profile needs both its .HD and .DT1 files")
    fields = read_hd_header(hd)
    n_samples = int(_number(hd, fields, "NUMBER OF PTS/TRC", 1, MAX_SAMPLES))
    window_ns = _number(hd, fields, "TOTAL TIME WINDOW", 1e-6, 1e9)
    raw = np.fromfile(dt1, dtype=np.uint8)
    if raw.size < TRACE_HEADER_BYTES:
        raise ALPSFormatError(dt1, f"{raw.size} bytes, shorter than one trace header")
    header_words = np.frombuffer(raw[:TRACE_HEADER_BYTES].tobytes(), "<f4")
    bytes_per_point = int(header_words[5]) if header_words[5] in (2.0, 4.0) else 2
    trace_bytes = TRACE_HEADER_BYTES + n_samples * bytes_per_point
    n_traces = raw.size // trace_bytes
    if n_traces == 0 or raw.size % trace_bytes:
        raise ALPSFormatError(
            dt1, f"{raw.size} bytes is not a whole number of {n_samples}-point traces"
        )
    stated = fields.get("NUMBER OF TRACES", "")
    note = None
    if stated.isdigit() and int(stated) != n_traces:
        note = f"NUMBER OF TRACES = {stated}, the .DT1 holds {n_traces} traces"
    records = raw.reshape(n_traces, trace_bytes)
    words = records[:, : 25 * 4].copy().view("<f4")
    stated_points = words[:, 2]
    if np.any((stated_points != 0) & (stated_points != n_samples)):
        raise ALPSFormatError(dt1, "trace headers disagree with NUMBER OF PTS/TRC of the .HD")
    samples = records[:, TRACE_HEADER_BYTES:].copy().view("<i2" if bytes_per_point == 2 else "<i4")
    units = fields.get("POSITION UNITS", "m").strip().lower()
    to_m = FEET_M if units.startswith("f") else 1.0
    positions = words[:, 1].astype(float)
    distance = (positions - positions[0]) * to_m if np.isfinite(positions).all() else None
    zero_point = 1.0
    if "TIMEZERO AT POINT" in fields:
        zero_point = _number(hd, fields, "TIMEZERO AT POINT", 1.0 - n_samples, 2.0 * n_samples)
    midnight = _survey_midnight(fields)
    gps = {}
    sources = [str(dt1), str(hd)]
    gps_file = sibling_file(p, ".gps")
    if gps_file is not None:
        gps = _gps(gps_file, n_traces)
        sources.append(str(gps_file))
    tod = gps.get("time", words[:, 23].astype(float))
    header: dict[str, Any] = {
        "format": "Sensors & Software pulseEKKO",
        "hd": fields,
        "positions": positions.tolist(),
        "position_units": units,
    }
    if note:
        header["note"] = note
    frequency = fields.get("NOMINAL FREQUENCY", "")
    try:
        frequency_mhz: float | None = float(frequency.split()[0])
    except (ValueError, IndexError):
        frequency_mhz = None
    return Radargram(
        data=samples.T.astype(np.float32),
        sample_interval_ns=window_ns / n_samples,
        time_zero_sample=zero_point - 1.0,
        frequency_mhz=frequency_mhz if frequency_mhz and frequency_mhz > 0 else None,
        antenna=f"{frequency} MHz" if frequency_mhz else "",
        trace_time=None if midnight is None else midnight + tod,
        lat=gps.get("lat"),
        lon=gps.get("lon"),
        elevation=gps.get("elevation"),
        distance=distance,
        sources=tuple(sources),
        header=header,
    )
