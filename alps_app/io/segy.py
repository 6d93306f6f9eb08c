"""SEG-Y radargrams through segyio: reading any 2-D SEG-Y line, writing processed radargrams.

SEG-Y (SEG Technical Standards Committee, *SEG-Y rev 1/2 data exchange format*) stores a
3200-byte textual header, a 400-byte binary header, then traces of a 240-byte header and the
samples. The fields used here:

* binary header: ``Samples``, ``Interval`` (sample interval, µs by the standard), ``Format``;
* trace headers: ``SourceX``/``SourceY`` (else ``GroupX``/``GroupY``, else ``CDP_X``/``CDP_Y``)
  scaled by ``SourceGroupScalar`` (negative: divide), in the units ``CoordinateUnits``
  (1 length, 2 seconds of arc, 3 decimal degrees); ``ReceiverGroupElevation`` scaled by
  ``ElevationScalar``; ``YearDataRecorded``, ``DayOfYear``, ``HourOfDay``, ``MinuteOfHour``,
  ``SecondOfMinute`` (UTC).

GPR sample intervals are fractions of a nanosecond, below the 1 µs resolution of the standard
field, so GPR programs write the interval in picoseconds and say so in the textual header. The
reader takes the interval in picoseconds when the textual header mentions ``PICOSECOND``, in
microseconds otherwise. Positions in length units (projected coordinates of an unknown system)
are kept in the header, not as latitude/longitude.

The writer (:func:`write_segy`) stores IEEE float32 samples, the interval in picoseconds (and
exactly, in ns, in the textual header line ``C03``), positions as seconds of arc scaled by
1/1000 (about 3 cm), elevation in cm and the trace time to the second. A trace without a
position has ``CoordinateUnits = 0`` and no coordinates.
"""

from __future__ import annotations

import datetime as dt
import math
import os
import re
from pathlib import Path
from typing import Any

import numpy as np

from alps_app.atomic import atomic_target
from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.radargram import Radargram, TracePositions

COORDINATE_SCALAR = -1000
"""``SourceGroupScalar`` written: coordinates are stored in 1/1000 of their unit."""

ELEVATION_SCALAR = -100
"""``ElevationScalar`` written: elevations are stored in cm."""

_ARCSEC, _DEGREES, _LENGTH = 2, 3, 1


def _scale(values: np.ndarray, scalar: np.ndarray) -> np.ndarray:
    s = scalar.astype(float)
    factor = np.where(s < 0, 1.0 / np.where(s == 0, 1, -s), np.where(s == 0, 1.0, s))
    return values.astype(float) * factor


def _text_header(f: Any) -> str:
    try:
        return f.text[0].decode("ascii", errors="replace")
    except Exception:  # segyio decodes EBCDIC/ASCII itself; an unreadable one is just empty
        return ""


def _interval_ns(path: str | os.PathLike[str], f: Any, text: str) -> float:
    import segyio

    m = re.search(r"SAMPLE INTERVAL NS\s+([0-9.eE+-]+)", text)
    if m:
        try:
            value = float(m.group(1))
        except ValueError:
            value = math.nan
        if 0 < value < 1e9:
            return value
    interval = int(f.bin[segyio.BinField.Interval])
    if interval <= 0:
        interval = int(f.header[0][segyio.TraceField.TRACE_SAMPLE_INTERVAL])
    if interval <= 0:
        raise ALPSFormatError(path, "SEG-Y sample interval is zero in both headers")
    return interval * (1e-3 if "PICOSECOND" in text.upper() else 1e3)


def _positions(f: Any, n: int) -> tuple[TracePositions, dict[str, Any]]:
    import segyio

    tf = segyio.TraceField

    def field(name: Any) -> np.ndarray:
        return np.asarray(f.attributes(name)[:], dtype=float)

    units = field(tf.CoordinateUnits)
    scalar = field(tf.SourceGroupScalar)
    x = y = np.zeros(n)
    for fx, fy in ((tf.SourceX, tf.SourceY), (tf.GroupX, tf.GroupY), (tf.CDP_X, tf.CDP_Y)):
        x, y = field(fx), field(fy)
        if np.any(x != 0) or np.any(y != 0):
            break
    x, y = _scale(x, scalar), _scale(y, scalar)
    out = TracePositions(lat=None, lon=None, elevation=None)
    extra: dict[str, Any] = {}
    angular = (units == _ARCSEC) | (units == _DEGREES)
    if angular.any():
        per_degree = np.where(units == _ARCSEC, 3600.0, 1.0)
        lon, lat = x / per_degree, y / per_degree
        bad = ~angular | (np.abs(lat) > 90) | (np.abs(lon) > 180)
        out["lat"], out["lon"] = np.where(bad, np.nan, lat), np.where(bad, np.nan, lon)
    elif (units == _LENGTH).any():
        extra["projected_x"], extra["projected_y"] = x.tolist(), y.tolist()
    elevation = _scale(field(tf.ReceiverGroupElevation), field(tf.ElevationScalar))
    if np.any(elevation != 0):
        out["elevation"] = np.where(angular | (units == _LENGTH), elevation, np.nan)
    return out, extra


def _times(f: Any) -> np.ndarray | None:
    import segyio

    tf = segyio.TraceField
    parts = [
        np.asarray(f.attributes(k)[:], dtype=np.int64)
        for k in (tf.YearDataRecorded, tf.DayOfYear, tf.HourOfDay, tf.MinuteOfHour)
    ]
    seconds = np.asarray(f.attributes(tf.SecondOfMinute)[:], dtype=float)
    out = np.full(seconds.size, np.nan)
    for i, (year, day, hour, minute) in enumerate(zip(*parts)):
        if 1900 < year < 2200 and 1 <= day <= 366 and hour < 24 and minute < 60:
            start = dt.datetime(int(year), 1, 1, tzinfo=dt.UTC).timestamp()
            out[i] = start + 86400 * (day - 1) + 3600 * hour + 60 * minute + seconds[i]
    return out if np.isfinite(out).any() else None


def read_segy(path: str | os.PathLike[str]) -> Radargram:
    """Read a 2-D SEG-Y line (every trace, in file order) as a radargram.

    Raises
    ------
    ALPSFormatError
        Not a SEG-Y file segyio can read (either byte order), truncated, no traces, a zero
        sample interval, non-finite samples.
    """
    import segyio

    p = Path(path)
    if not p.is_file():
        raise ALPSFormatError(path, "no such file")
    if p.stat().st_size < 3600 + 240:
        raise ALPSFormatError(path, "too short for a SEG-Y file (3600-byte headers and a trace)")
    errors = []
    for endian in ("big", "little"):
        try:
            with segyio.open(p, "r", ignore_geometry=True, endian=endian) as f:
                n = f.tracecount
                if n == 0 or len(f.samples) == 0:
                    raise ALPSFormatError(path, "SEG-Y file without traces or samples")
                if int(f.bin[segyio.BinField.Format]) not in (1, 2, 3, 5, 6, 8, 9, 10, 11, 12, 16):
                    raise ALPSFormatError(path, "unknown SEG-Y sample format")
                text = _text_header(f)
                data = np.asarray(f.trace.raw[:], dtype=np.float32).reshape(n, -1).T
                dt_ns = _interval_ns(path, f, text)
                positions, extra = _positions(f, n)
                times = _times(f)
            break
        except ALPSFormatError:
            raise
        except Exception as exc:  # segyio raises RuntimeError, OSError, ValueError, ...
            errors.append(f"{type(exc).__name__}: {exc}")
    else:
        raise ALPSFormatError(path, f"not a readable SEG-Y file ({errors[0]})")
    if not np.isfinite(data).all():
        raise ALPSFormatError(path, "SEG-Y samples hold non-finite values")
    return Radargram(
        data=data,
        sample_interval_ns=dt_ns,
        trace_time=times,
        sources=(str(path),),
        header={"format": "SEG-Y", "endian": endian, "textual_header": text, **extra},
        **positions,
    )


def _textual(rg: Radargram) -> bytes:
    lines = [
        "ALPS RADARGRAM EXPORT (GPR)",
        f"SOURCE {', '.join(Path(s).name for s in rg.sources) or 'MEMORY'}"[:76],
        f"SAMPLE INTERVAL NS {rg.sample_interval_ns:.9g}",
        "SAMPLE INTERVAL UNIT IN BINARY AND TRACE HEADERS: PICOSECONDS (GPR CONVENTION)",
        f"TIME ZERO AT ROW {rg.time_zero_sample:.6g}  PERMITTIVITY {rg.permittivity:g}",
        "COORDINATES: SECONDS OF ARC X=LON Y=LAT, SCALAR -1000; ELEVATION CM",
        "PROCESSING: " + (" > ".join(s.name for s in rg.history) or "NONE"),
        "SEG-Y REV 1",
    ]
    text = "".join(f"C{i + 1:02d} {line[:76]:<76}" for i, line in enumerate(lines))
    text += "".join(f"C{i + 1:02d} {'':<76}" for i in range(len(lines), 40))
    return text.encode("ascii", errors="replace")


def write_segy(path: str | os.PathLike[str], rg: Radargram) -> None:
    """Write ``rg`` as a big-endian SEG-Y rev 1 file (IEEE float32), replacing ``path`` atomically.

    Raises
    ------
    ALPSParameterError
        More than 65535 samples per trace, or a sample interval that does not fit the 16-bit
        header field in picoseconds (above 65.535 ns).
    """
    import segyio

    picoseconds = round(rg.sample_interval_ns * 1000.0)
    if not 0 < picoseconds <= 65535:
        raise ALPSParameterError(
            f"sample interval {rg.sample_interval_ns:g} ns does not fit a SEG-Y header in ps"
        )
    if rg.n_samples > 65535:
        raise ALPSParameterError(f"{rg.n_samples} samples per trace exceed SEG-Y's 65535")
    spec = segyio.spec()
    spec.format = 5
    spec.samples = np.arange(rg.n_samples) * rg.sample_interval_ns * 1e-3
    spec.tracecount = rg.n_traces
    tf = segyio.TraceField
    lat = rg.lat if rg.lat is not None else np.full(rg.n_traces, np.nan)
    lon = rg.lon if rg.lon is not None else np.full(rg.n_traces, np.nan)
    elevation = rg.elevation if rg.elevation is not None else np.full(rg.n_traces, np.nan)
    times = rg.trace_time if rg.trace_time is not None else np.full(rg.n_traces, np.nan)
    with atomic_target(path) as tmp, segyio.create(tmp, spec) as f:
        f.text[0] = _textual(rg)
        f.bin.update({segyio.BinField.Interval: picoseconds, segyio.BinField.Samples: rg.n_samples})
        data = np.ascontiguousarray(rg.data.T, dtype=np.float32)
        for j in range(rg.n_traces):
            h: dict[Any, int] = {
                tf.TRACE_SEQUENCE_LINE: j + 1,
                tf.TRACE_SEQUENCE_FILE: j + 1,
                tf.FieldRecord: j + 1,
                tf.TRACE_SAMPLE_COUNT: rg.n_samples,
                tf.TRACE_SAMPLE_INTERVAL: picoseconds,
                tf.SourceGroupScalar: COORDINATE_SCALAR,
                tf.ElevationScalar: ELEVATION_SCALAR,
            }
            if np.isfinite(lat[j]) and np.isfinite(lon[j]):
                x = round(lon[j] * 3600.0 * -COORDINATE_SCALAR)
                y = round(lat[j] * 3600.0 * -COORDINATE_SCALAR)
                h.update({tf.CoordinateUnits: _ARCSEC, tf.SourceX: x, tf.SourceY: y})
                h.update({tf.GroupX: x, tf.GroupY: y})
            if np.isfinite(elevation[j]):
                h[tf.ReceiverGroupElevation] = round(elevation[j] * -ELEVATION_SCALAR)
            if np.isfinite(times[j]):
                t = dt.datetime.fromtimestamp(float(times[j]), dt.UTC)
                h.update(
                    {
                        tf.YearDataRecorded: t.year,
                        tf.DayOfYear: t.timetuple().tm_yday,
                        tf.HourOfDay: t.hour,
                        tf.MinuteOfHour: t.minute,
                        tf.SecondOfMinute: t.second,
                    }
                )
            f.header[j] = h
            f.trace[j] = data[j]
