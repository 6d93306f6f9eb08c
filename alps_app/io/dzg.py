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

The sentence rules are those of :mod:`alps_app.io.nmea`; the file is read in pieces whose
sentences are turned into records as columns (:mod:`alps_app.io.dzg_records`), and the records
of each block into its fix here.
"""

from __future__ import annotations

import datetime as dt
import math
import os
from collections.abc import Iterator

import numpy as np

from alps_app.atomic import atomic_target
from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.dzg_records import (
    BAD_GSSIS,
    BAD_POSITION,
    GGA,
    GSSIS,
    NO_POSITION,
    POSITION,
    RECORD,
    RMC,
    records,
)
from alps_app.io.gps_track import GpsTrack, make_track
from alps_app.io.nmea_columns import NO_DATE

CHUNK_BYTES = 1 << 20
"""Bytes of a DZG file parsed at a time (the memory of a read is about ten times this plus the
fixes)."""

BLOCK = np.dtype(
    [
        ("valid", "?"),
        ("scan", "f8"),
        ("lat", "f8"),
        ("lon", "f8"),
        ("elevation", "f8"),
        ("time", "f8"),
        ("day", "i8"),
        ("from_gga", "?"),
    ]
)
"""The fix of a ``$GSSIS`` block: invalid when its scan number is not usable; the position is
that of the last GGA sentence, else of the last RMC one with a position; ``day`` (days since
1970-01-01) that of the last RMC sentence that set one."""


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


def _edges(rows: np.ndarray, block: np.ndarray, n_blocks: int, last: bool) -> np.ndarray:
    """Per block, the last (or first) of the record indices ``rows`` in it; -1 where none."""
    out = np.full(n_blocks, -1)
    if rows.size:
        b = block[rows]
        change = b[1:] != b[:-1]
        edge = np.concatenate((change, [True])) if last else np.concatenate(([True], change))
        out[b[edge]] = rows[edge]
    return out


def blocks(rec: np.ndarray) -> np.ndarray:
    """The fixes (:data:`BLOCK`) of the ``$GSSIS`` blocks of records in file order.

    The records before the first ``$GSSIS`` belong to no block. In a block, a GGA sentence
    sets the position, an RMC sentence sets it only before the block's first GGA, and gives
    the date unless it came before that GGA with a damaged position (as :class:`Fix` reads a
    block sentence by sentence).
    """
    kind = rec["kind"]
    opens = (kind == GSSIS) | (kind == BAD_GSSIS)
    block = np.cumsum(opens) - 1
    starts = np.flatnonzero(opens)
    n = starts.size
    out = np.zeros(n, BLOCK)
    if n == 0:
        return out
    inside = block >= 0
    gga = np.flatnonzero(inside & (kind == GGA))
    rmc = np.flatnonzero(inside & (kind == RMC))
    first_gga = _edges(gga, block, n, last=False)[block[rmc]]
    position = rec["position"][rmc]
    dated = ((first_gga >= 0) & (rmc > first_gga)) | (position != BAD_POSITION)
    last_gga = _edges(gga, block, n, last=True)
    source = np.where(last_gga >= 0, last_gga, _edges(rmc[position == POSITION], block, n, True))
    date = _edges(rmc[dated], block, n, last=True)
    out["valid"] = kind[starts] == GSSIS
    out["scan"] = rec["scan"][starts]
    for name in ("lat", "lon", "time"):
        out[name] = np.where(source >= 0, rec[name][source], np.nan)
    out["elevation"] = np.where(last_gga >= 0, rec["elevation"][last_gga], np.nan)
    out["day"] = np.where(date >= 0, rec["day"][date], NO_DATE)
    out["from_gga"] = last_gga >= 0
    return out


def open_block(fix: np.ndarray) -> np.ndarray:
    """Records that rebuild the state of a block (:data:`BLOCK`) left open at the end of a piece.

    The records of the next piece then act on it as they would have on the whole block.
    """
    if not fix["valid"]:
        return np.zeros(0, RECORD)
    out = np.zeros(3, RECORD)
    out["kind"] = [GSSIS, GGA, RMC]
    out["scan"][0] = fix["scan"]
    for name in ("lat", "lon", "time", "elevation"):
        out[name][1:] = fix[name]
    out["day"] = NO_DATE
    out["day"][2] = fix["day"]
    has_position = bool(np.isfinite(fix["lat"]))
    out["position"][2] = NO_POSITION if fix["from_gga"] or not has_position else POSITION
    keep = [True, bool(fix["from_gga"]), has_position or fix["day"] != NO_DATE]
    return out[keep]


class _Fixes:
    """The fixes of a DZG file as columns, filled block by block."""

    NAMES = ("scan", "lat", "lon", "elevation", "time")

    def __init__(self) -> None:
        self.columns: dict[str, list[np.ndarray]] = {name: [] for name in self.NAMES}
        self.count = 0
        self.first_date: tuple[int, dt.date] | None = None

    def add(self, fixes: np.ndarray) -> None:
        fixes = fixes[fixes["valid"] & np.isfinite(fixes["lat"]) & np.isfinite(fixes["lon"])]
        if self.first_date is None:
            dated = np.flatnonzero((fixes["day"] != NO_DATE) & np.isfinite(fixes["time"]))
            if dated.size:
                day = int(fixes["day"][dated[0]])
                self.first_date = (
                    self.count + int(dated[0]),
                    dt.date(1970, 1, 1) + dt.timedelta(day),
                )
        for name in self.NAMES:
            self.columns[name].append(np.ascontiguousarray(fixes[name]))
        self.count += fixes.size

    def column(self, name: str) -> np.ndarray:
        """The whole column ``name`` (taken once: its pieces are freed)."""
        return np.concatenate(self.columns.pop(name))

    def absolute_times(self) -> tuple[np.ndarray, bool]:
        """Fix times as POSIX seconds when a date is known, else unwrapped seconds of day."""
        tod = self.column("time")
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

    The file is parsed in pieces of :data:`CHUNK_BYTES`, each as columns, so a long record
    (3 million lines, a day of 10 Hz GPS) is read in a few times the time of iterating over its
    lines, and the memory it takes grows with its fixes (40 bytes each), not its lines.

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
        tail = np.zeros(0, RECORD)
        for chunk in _chunks(path):
            empty = empty and not chunk.strip()
            piece = records(chunk, require_checksum, dates=fixes.first_date is None)
            found = blocks(np.concatenate((tail, piece)))
            if found.size:
                fixes.add(found[:-1])
                tail = open_block(found[-1])
        fixes.add(blocks(tail))
    except OSError as exc:
        raise ALPSFormatError(path, f"cannot read GPS file ({exc.strerror})") from exc
    if empty:
        raise ALPSFormatError(path, "empty GPS file")
    if not fixes.count:
        raise ALPSFormatError(path, "no $GSSIS block with a valid $GPGGA/$GPRMC position")
    times, has_date = fixes.absolute_times()
    return make_track(
        fixes.column("scan"),
        fixes.column("lat"),
        fixes.column("lon"),
        fixes.column("elevation"),
        times,
        has_date=has_date,
    )


_ROLL_MINUTES = 59.9999995
"""Least minutes written as 60 with 6 decimals (``round(m, 6) >= 60``): the degree rolls over."""
if round(_ROLL_MINUTES, 6) < 60.0:
    _ROLL_MINUTES = float(np.nextafter(_ROLL_MINUTES, np.inf))

_HEX_PAIRS = np.array([f"{i:02X}" for i in range(256)], dtype=object)
_FIRST_S, _LAST_S = -62135596800, 253402300799
"""POSIX seconds of 0001-01-01T00:00:00 and 9999-12-31T23:59:59 UTC (the times a date holds)."""

ROWS_AT_ONCE = 1 << 16
"""Fixes formatted at a time by the writer."""


def _degrees_minutes(value: np.ndarray) -> tuple[list[int], list[float]]:
    """Whole degrees and minutes of ``|value|``, minutes that print as 60 rolled into a degree."""
    a = np.abs(value)
    degrees = np.trunc(a)
    minutes = (a - degrees) * 60.0
    roll = minutes >= _ROLL_MINUTES
    return (degrees + roll).astype(np.int64).tolist(), np.where(roll, 0.0, minutes).tolist()


def _joined(template: str, *columns: list) -> str:
    """``template % row`` for the rows of ``columns``, concatenated (one ``%`` operation)."""
    n, width = len(columns[0]), len(columns)
    flat: list = [None] * (n * width)
    for i, column in enumerate(columns):
        flat[i::width] = column
    return template * n % tuple(flat)


def _format(template: str, *columns: list) -> list[str]:
    """``template % row`` for the rows of ``columns``."""
    return _joined(template + "\0", *columns).split("\0")[:-1]


def _checksums(bodies: list[str]) -> list[str]:
    """NMEA checksums (two hex digits) of sentence bodies, computed at once."""
    if not bodies:
        return []
    text = np.frombuffer(("\n".join(bodies) + "\n").encode("ascii"), np.uint8)
    starts = np.concatenate(([0], np.flatnonzero(text == 10)[:-1] + 1))
    return _HEX_PAIRS[np.bitwise_xor.reduceat(text, starts) ^ 10].tolist()


def _utc_fields(times: np.ndarray) -> tuple[list[str], list[str]]:
    """``hhmmss.ss`` and ``ddmmyy`` of POSIX seconds, rounded as ``datetime.fromtimestamp``.

    The time is rounded half-even to the microsecond and the hundredths truncated from it.
    """
    fraction, whole = np.modf(times)
    micro = np.rint(fraction * 1e6)
    whole = whole + (micro >= 1e6) - (micro < 0)
    micro = np.where(micro >= 1e6, micro - 1e6, np.where(micro < 0, micro + 1e6, micro))
    seconds = whole.astype(np.int64)
    days = np.floor_divide(seconds, 86400)
    of_day = seconds - 86400 * days
    day = days.astype("datetime64[D]")
    year = day.astype("datetime64[Y]")
    month = day.astype("datetime64[M]")
    hms = _format(
        "%02d%02d%02d.%02d",
        (of_day // 3600).tolist(),
        (of_day // 60 % 60).tolist(),
        (of_day % 60).tolist(),
        (micro.astype(np.int64) // 10000).tolist(),
    )
    ddmmyy = _format(
        "%02d%02d%02d",
        ((day - month).astype(np.int64) + 1).tolist(),
        ((month - year.astype("datetime64[M]")).astype(np.int64) + 1).tolist(),
        ((year.astype(np.int64) + 1970) % 100).tolist(),
    )
    return hms, ddmmyy


def _pieces(
    scans: np.ndarray, lat: np.ndarray, lon: np.ndarray, elevation: np.ndarray, t: np.ndarray
) -> Iterator[str]:
    """The text of :func:`dzg_text` in pieces of :data:`ROWS_AT_ONCE` fixes."""
    for begin in range(0, scans.size, ROWS_AT_ONCE):
        rows = slice(begin, begin + ROWS_AT_ONCE)
        la, lo, alt, when = lat[rows], lon[rows], elevation[rows], t[rows]
        n = la.size
        lat_deg, lat_min = _degrees_minutes(la)
        lon_deg, lon_min = _degrees_minutes(lo)
        ns = np.where(la >= 0, "N", "S").tolist()
        ew = np.where(lo >= 0, "E", "W").tolist()
        altitude = [""] * n
        has_alt = np.flatnonzero(np.isfinite(alt))
        for i, text in zip(has_alt.tolist(), _format("%.3f", alt[has_alt].tolist())):
            altitude[i] = text
        hms, rmc = [""] * n, [""] * n
        timed = np.flatnonzero(np.isfinite(when))
        clock, date = _utc_fields(when[timed])
        for i, text in zip(timed.tolist(), clock):
            hms[i] = text
        position = (lat_deg, lat_min, ns, lon_deg, lon_min, ew)
        gga = _format(
            "GPGGA,%s,%02d%09.6f,%s,%03d%09.6f,%s,1,08,1.0,%s,M,0.0,M,,",
            hms,
            *position,
            altitude,
        )
        if timed.size:
            picked = [[column[i] for i in timed.tolist()] for column in position]
            bodies = _format(
                "GPRMC,%s,A,%02d%09.6f,%s,%03d%09.6f,%s,0.0,0.0,%s,,,A", clock, *picked, date
            )
            sentences = _format("$%s*%s\r\n", bodies, _checksums(bodies))
            for i, text in zip(timed.tolist(), sentences):
                rmc[i] = text
        yield _joined(
            "$GSSIS,%d,-1\r\n$%s*%s\r\n%s",
            [int(s) for s in scans[rows].tolist()],
            gga,
            _checksums(gga),
            rmc,
        )


def _columns(
    scans: np.ndarray,
    lat: np.ndarray,
    lon: np.ndarray,
    elevation: np.ndarray | None,
    times: np.ndarray | None,
) -> tuple[np.ndarray, ...]:
    """The fixes to write (finite positions), checked."""
    scans = np.asarray(scans)
    lat = np.asarray(lat, dtype=float)
    lon = np.asarray(lon, dtype=float)
    n = scans.size
    elevation = np.full(n, np.nan) if elevation is None else np.asarray(elevation, dtype=float)
    t = np.full(n, np.nan) if times is None else np.asarray(times, dtype=float)
    if not (lat.shape == lon.shape == elevation.shape == t.shape == (n,)):
        raise ALPSParameterError("scans, lat, lon, elevation and times must have the same length")
    keep = np.isfinite(lat) & np.isfinite(lon)
    scans, lat, lon, elevation, t = scans[keep], lat[keep], lon[keep], elevation[keep], t[keep]
    if not np.all(np.isfinite(scans.astype(float))):
        raise ALPSParameterError("DZG scan numbers must be finite")
    if np.any(np.abs(lat) > 90.0) or np.any(np.abs(lon) > 180.0):
        raise ALPSParameterError(
            "DZG latitudes must lie in [-90, 90] and longitudes in [-180, 180]"
        )
    finite = t[np.isfinite(t)]
    if np.any((finite < _FIRST_S) | (finite >= _LAST_S)):
        raise ALPSParameterError("DZG fix times must lie within years 1 to 9999")
    return scans, lat, lon, elevation, t


def write_dzg(
    path: str | os.PathLike[str],
    scans: np.ndarray,
    lat: np.ndarray,
    lon: np.ndarray,
    elevation: np.ndarray | None = None,
    times: np.ndarray | None = None,
) -> None:
    """Write a GSSI ``.DZG`` file (replaced atomically); see :func:`dzg_text` for the content."""
    columns = _columns(scans, lat, lon, elevation, times)
    with atomic_target(path) as tmp, open(tmp, "w", encoding="ascii", newline="") as fh:
        for piece in _pieces(*columns):
            fh.write(piece)
        if not columns[0].size:
            fh.write("\r\n")


def dzg_text(
    scans: np.ndarray,
    lat: np.ndarray,
    lon: np.ndarray,
    elevation: np.ndarray | None = None,
    times: np.ndarray | None = None,
) -> str:
    """The text of a GSSI ``.DZG`` file: one ``$GSSIS`` + ``$GPGGA`` (+ ``$GPRMC``) block per fix.

    The fixes are formatted as columns, :data:`ROWS_AT_ONCE` at a time.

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

    Raises
    ------
    ALPSParameterError
        When the columns differ in length, a scan number is not finite, a coordinate is out
        of range or a time lies outside years 1 to 9999.
    """
    columns = _columns(scans, lat, lon, elevation, times)
    return "".join(_pieces(*columns)) or "\r\n"
