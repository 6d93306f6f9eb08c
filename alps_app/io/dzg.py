"""GSSI ``.DZG`` GPS records: a tolerant reader and a writer.

A DZG file is a sequence of blocks, each a ``$GSSIS,<scan>,<tick>`` sentence (the radar scan
at which the GPS message arrived) followed by NMEA sentences of that fix (``$GPGGA`` and/or
``$GPRMC``, any talker ID). The reader accepts

* complete sentences with checksums (a sentence whose checksum is wrong is skipped; in a
  file whose sentences carry checksums, a sentence without one, typically a line cut short by
  truncation, is skipped too),
* empty fields: no altitude (elevation NaN), no time (time NaN), no position (block skipped),
* the short form of the GreenTrACS files: ``$GSSIS,<scan>,0`` then
  ``$GPGGA,0,<ddmm.mmmm>,N,<dddmm.mmmm>,W`` with no other field and no checksum (a time
  field that is not ``hhmmss[.ss]``, such as ``0``, counts as no time).

Fix-quality flags are not used to reject positions: receivers such as the one of the ImpDAR
test file report quality 0 with a usable position. Latitude takes GGA over RMC when both are
present; RMC supplies the calendar date.
"""

from __future__ import annotations

import datetime as dt
import functools
import math
import os
from array import array
from collections.abc import Iterator
from dataclasses import dataclass
from functools import reduce

import numpy as np

from alps_app.atomic import atomic_target
from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.gps_track import GpsTrack, make_track


def nmea_checksum(body: str) -> str:
    """Two-digit hex XOR checksum of an NMEA sentence body (between ``$`` and ``*``)."""
    return f"{reduce(lambda a, c: a ^ ord(c), body, 0):02X}"


def _split_sentence(line: str, require_checksum: bool) -> list[str] | None:
    """Fields of one NMEA-like sentence, or None when it is damaged."""
    line = line.strip()
    if not line.startswith("$"):
        return None
    body = line[1:]
    if "*" in body:
        body, _, given = body.partition("*")
        if given.strip().upper() != nmea_checksum(body):
            return None
    elif require_checksum:
        return None
    return body.split(",")


def _coordinate(value: str, hemisphere: str, max_degrees: int) -> float:
    """Decimal degrees from an NMEA ``(d)ddmm.mmmm`` field and its hemisphere letter."""
    raw = float(value)
    if not math.isfinite(raw):
        raise ValueError(f"coordinate {value!r} is not a number")
    degrees = math.floor(raw / 100.0)
    minutes = raw - 100.0 * degrees
    out = degrees + minutes / 60.0
    if not (raw >= 0.0 and minutes < 60.0 and out <= max_degrees):
        raise ValueError(f"coordinate {value!r} out of range")
    if hemisphere.upper() in ("S", "W"):
        return -out
    if hemisphere.upper() not in ("N", "E"):
        raise ValueError(f"hemisphere {hemisphere!r}")
    return out


def _time_of_day(value: str) -> float:
    """Seconds since midnight from ``hhmmss[.ss]``; NaN when the field is not such a time."""
    if len(value) < 6 or not value[:6].isdigit():
        return math.nan
    h, m, s = int(value[:2]), int(value[2:4]), float(value[4:])
    if h > 23 or m > 59 or s >= 61:
        return math.nan
    return 3600.0 * h + 60.0 * m + s


@functools.lru_cache(maxsize=1024)
def _date(value: str) -> dt.date | None:
    try:
        return dt.datetime.strptime(value, "%d%m%y").date()
    except ValueError:
        return None


@dataclass
class _Fix:
    scan: int
    lat: float = math.nan
    lon: float = math.nan
    elevation: float = math.nan
    time: float = math.nan
    date: dt.date | None = None
    from_gga: bool = False

    def take_gga(self, f: list[str]) -> None:
        """Position, time and altitude of a GGA sentence (all or nothing)."""
        if len(f) < 6 or not f[2] or not f[4]:
            return
        lat, lon = _coordinate(f[2], f[3], 90), _coordinate(f[4], f[5], 180)
        alt = float(f[9]) if len(f) > 9 and f[9] else math.nan
        self.lat, self.lon, self.time = lat, lon, _time_of_day(f[1])
        self.elevation = alt if math.isfinite(alt) else math.nan
        self.from_gga = True

    def take_rmc(self, f: list[str]) -> None:
        """Date of an RMC sentence, and its position and time unless a GGA gave them."""
        if len(f) < 10:
            return
        if not self.from_gga and f[3] and f[5]:
            lat, lon = _coordinate(f[3], f[4], 90), _coordinate(f[5], f[6], 180)
            self.lat, self.lon, self.time = lat, lon, _time_of_day(f[1])
        self.date = _date(f[9])


MAX_SCAN = 2**31 - 1
"""Largest scan number of a ``$GSSIS`` block (a block with a larger one is skipped)."""

CHUNK_BYTES = 1 << 20
"""Bytes of a DZG file parsed at a time (the memory of a read is this plus the fixes)."""

_HEX = np.full(256, 255, dtype=np.uint8)
_HEX[np.frombuffer(b"0123456789ABCDEFabcdef", np.uint8)] = [*range(16), *range(10, 16)]
_SPACE = np.zeros(256, dtype=bool)
_SPACE[np.frombuffer(b" \t\n\r\x0b\x0c", np.uint8)] = True


def _sentences(chunk: bytes, require_checksum: bool) -> list[str]:
    """Bodies (between ``$`` and ``*``) of the sound sentences of the chunk's lines, in order.

    The checksums of the lines that start with ``$`` and end without blanks (all the lines of
    a receiver) are checked at once with numpy: the XOR of a body is the XOR of two entries of
    the running XOR of the chunk's bytes. Other lines go through :func:`_split_sentence`.
    """
    a = np.frombuffer(chunk, dtype=np.uint8)
    breaks = np.flatnonzero((a == 10) | (a == 13))
    starts = np.concatenate(([0], breaks + 1))
    ends = np.concatenate((breaks, [a.size]))
    keep = ends > starts
    starts, ends = starts[keep], ends[keep]
    first, last = a[starts], a[ends - 1]
    plain = (first == ord("$")) & ~_SPACE[last]
    odd = _SPACE[first] | ((first == ord("$")) & _SPACE[last])
    stars = np.concatenate((np.flatnonzero(a == ord("*")), [a.size]))
    star = stars[np.searchsorted(stars, starts)]
    starred = plain & (star < ends)
    running = np.bitwise_xor.accumulate(a)
    s = star[starred]
    given = _HEX[a[np.minimum(s + 1, a.size - 1)]].astype(np.int16) * 16
    given += _HEX[a[np.minimum(s + 2, a.size - 1)]]
    sound = plain.copy()
    sound[starred] = (ends[starred] == s + 3) & (given == running[s - 1] ^ running[starts[starred]])
    body_end = np.where(starred, star, ends)
    bodies = []
    for begin, stop, ok, checked, other in zip(
        starts.tolist(), body_end.tolist(), sound.tolist(), starred.tolist(), odd.tolist()
    ):
        if other:
            line = chunk[begin:stop].decode("ascii", errors="replace")
            gssis = line.lstrip().startswith("$GSSIS")
            fields = _split_sentence(line, require_checksum and not gssis)
            if fields:
                bodies.append(",".join(fields))
            continue
        if not ok:
            continue
        body = chunk[begin + 1 : stop]
        if require_checksum and not checked and not body.startswith(b"GSSIS"):
            continue  # a line cut short in a file whose sentences carry checksums
        bodies.append(body.decode("ascii", errors="replace"))
    return bodies


def _chunks(path: str | os.PathLike[str]) -> Iterator[bytes]:
    """The file in pieces of about :data:`CHUNK_BYTES` that end at a line break."""
    rest = b""
    with open(path, "rb") as fh:
        while block := fh.read(CHUNK_BYTES):
            block = rest + block
            cut = max(block.rfind(b"\n"), block.rfind(b"\r")) + 1
            rest = block[cut:]
            if cut:
                yield block[:cut]
    if rest:
        yield rest


class _Fixes:
    """The fixes of a DZG file as columns, filled block by block.

    Only the first date is kept (the later ones follow from the unwrapped clock), so an RMC
    sentence after a GGA is not parsed once a date is known.
    """

    def __init__(self) -> None:
        self.scan, self.lat, self.lon = array("d"), array("d"), array("d")
        self.elevation, self.time = array("d"), array("d")
        self.first_date: tuple[int, dt.date] | None = None
        self.current: _Fix | None = None

    def flush(self) -> None:
        fix, self.current = self.current, None
        if fix is None or not (math.isfinite(fix.lat) and math.isfinite(fix.lon)):
            return
        if self.first_date is None and fix.date is not None and math.isfinite(fix.time):
            self.first_date = (len(self.scan), fix.date)
        self.scan.append(fix.scan)
        self.lat.append(fix.lat)
        self.lon.append(fix.lon)
        self.elevation.append(fix.elevation)
        self.time.append(fix.time)

    def take(self, body: str) -> None:
        fields = body.split(",")
        kind, current = fields[0], self.current
        try:
            if kind == "GSSIS":
                self.flush()
                if len(fields[1]) > 12 or not 0 <= int(fields[1]) <= MAX_SCAN:
                    raise ValueError(f"scan number {fields[1][:20]!r} out of range")
                self.current = _Fix(int(fields[1]))
            elif current is None:
                return
            elif kind.endswith("GGA"):
                current.take_gga(fields)
            elif kind.endswith("RMC") and not (current.from_gga and self.first_date):
                current.take_rmc(fields)
        except (ValueError, IndexError):
            if kind == "GSSIS":
                self.current = None

    def absolute_times(self) -> tuple[np.ndarray, bool]:
        """Fix times as POSIX seconds when a date is known, else unwrapped seconds of day."""
        tod = np.array(self.time)
        ok = np.isfinite(tod)
        if ok.sum() > 1:
            steps = np.diff(tod[ok])
            tod[ok] = tod[ok] + 86400.0 * np.concatenate([[0], np.cumsum(steps < -43200.0)])
        if self.first_date is None:
            return tod, False
        i0, d0 = self.first_date
        midnight = dt.datetime(d0.year, d0.month, d0.day, tzinfo=dt.UTC).timestamp()
        day0 = midnight - 86400.0 * math.floor(tod[i0] / 86400.0)
        return tod + day0, True


def read_dzg(path: str | os.PathLike[str]) -> GpsTrack:
    """Read the GPS fixes of a GSSI ``.DZG`` file.

    The file is parsed in pieces of :data:`CHUNK_BYTES`, so a long record (3 million lines,
    a day of 10 Hz GPS) is read in a few seconds and the memory it takes is that of the fixes
    (40 bytes each), not of its lines.

    Parameters
    ----------
    path
        The DZG file.

    Returns
    -------
    GpsTrack
        One fix per ``$GSSIS`` block with a usable position, indexed by scan number, with
        elevation (m) and time (s) NaN where the record lacks them.

    Raises
    ------
    ALPSFormatError
        When the file cannot be read or holds no usable position.
    """
    try:
        require_checksum = any(b"*" in chunk for chunk in _chunks(path))
        fixes = _Fixes()
        empty = True
        for chunk in _chunks(path):
            empty = empty and not chunk.strip()
            for body in _sentences(chunk, require_checksum):
                fixes.take(body)
        fixes.flush()
    except OSError as exc:
        raise ALPSFormatError(path, f"cannot read GPS file ({exc.strerror})") from exc
    if empty:
        raise ALPSFormatError(path, "empty GPS file")
    if not fixes.scan:
        raise ALPSFormatError(path, "no $GSSIS block with a valid $GPGGA/$GPRMC position")
    times, has_date = fixes.absolute_times()
    return make_track(
        np.array(fixes.scan),
        np.array(fixes.lat),
        np.array(fixes.lon),
        np.array(fixes.elevation),
        times,
        has_date=has_date,
    )


def _nmea_coordinate(value: float, width: int, pos: str, neg: str) -> tuple[str, str]:
    a = abs(value)
    degrees = int(a)
    minutes = (a - degrees) * 60.0
    if round(minutes, 6) >= 60.0:
        degrees, minutes = degrees + 1, 0.0
    return f"{degrees:0{width}d}{minutes:09.6f}", pos if value >= 0 else neg


def _sentence(body: str) -> str:
    return f"${body}*{nmea_checksum(body)}"


def write_dzg(
    path: str | os.PathLike[str],
    scans: np.ndarray,
    lat: np.ndarray,
    lon: np.ndarray,
    elevation: np.ndarray | None = None,
    times: np.ndarray | None = None,
) -> None:
    """Write a GSSI ``.DZG`` file (replaced atomically); see :func:`dzg_text` for the content."""
    text = dzg_text(scans, lat, lon, elevation, times)
    with atomic_target(path) as tmp:
        tmp.write_text(text, encoding="ascii")


def dzg_text(
    scans: np.ndarray,
    lat: np.ndarray,
    lon: np.ndarray,
    elevation: np.ndarray | None = None,
    times: np.ndarray | None = None,
) -> str:
    """The text of a GSSI ``.DZG`` file: one ``$GSSIS`` + ``$GPGGA`` (+ ``$GPRMC``) block per fix.

    Parameters
    ----------
    scans
        0-based scan (trace) number of each fix.
    lat, lon
        Decimal degrees; fixes with a NaN coordinate are not written.
    elevation
        Metres above mean sea level (empty GGA altitude field where NaN or when None).
    times
        POSIX seconds (UTC). When given, each block also carries an ``$GPRMC`` sentence with
        the date; otherwise the time fields are left empty. The GSSI tick field of ``$GSSIS``
        is not recorded and is written as ``-1``.
    """
    scans = np.asarray(scans)
    lat = np.asarray(lat, dtype=float)
    lon = np.asarray(lon, dtype=float)
    n = scans.size
    elevation = np.full(n, np.nan) if elevation is None else np.asarray(elevation, dtype=float)
    t = np.full(n, np.nan) if times is None else np.asarray(times, dtype=float)
    if not (lat.shape == lon.shape == elevation.shape == t.shape == (n,)):
        raise ALPSParameterError("scans, lat, lon, elevation and times must have the same length")
    lines: list[str] = []
    for i in range(n):
        if not (np.isfinite(lat[i]) and np.isfinite(lon[i])):
            continue
        la, ns = _nmea_coordinate(lat[i], 2, "N", "S")
        lo, ew = _nmea_coordinate(lon[i], 3, "E", "W")
        alt = f"{elevation[i]:.3f}" if np.isfinite(elevation[i]) else ""
        hms, ddmmyy = "", ""
        if np.isfinite(t[i]):
            stamp = dt.datetime.fromtimestamp(float(t[i]), tz=dt.UTC)
            hms = f"{stamp:%H%M%S}.{stamp.microsecond // 10000:02d}"
            ddmmyy = f"{stamp:%d%m%y}"
        lines.append(f"$GSSIS,{int(scans[i])},-1")
        lines.append(_sentence(f"GPGGA,{hms},{la},{ns},{lo},{ew},1,08,1.0,{alt},M,0.0,M,,"))
        if ddmmyy:
            lines.append(_sentence(f"GPRMC,{hms},A,{la},{ns},{lo},{ew},0.0,0.0,{ddmmyy},,,A"))
    return "\r\n".join(lines) + "\r\n"
