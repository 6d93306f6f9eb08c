"""NMEA sentences one at a time: checksum, fields, coordinates, time of day and date.

These are the rules of the GPS readers (``.DZG`` of GSSI, ``.GPS`` of pulseEKKO). The DZG
reader applies the same rules to whole columns of sentences at once
(:mod:`alps_app.io.nmea_columns`) and falls back to these for a sentence the column parser
does not take.

Fix-quality flags are not used to reject positions: receivers such as the one of the ImpDAR
test file report quality 0 with a usable position. Latitude takes GGA over RMC when both are
present; RMC supplies the calendar date.
"""

from __future__ import annotations

import datetime as dt
import functools
import math
from dataclasses import dataclass
from functools import reduce


def nmea_checksum(body: str) -> str:
    """Two-digit hex XOR checksum of an NMEA sentence body (between ``$`` and ``*``)."""
    return f"{reduce(lambda a, c: a ^ ord(c), body, 0):02X}"


def split_sentence(line: str, require_checksum: bool) -> list[str] | None:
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


def coordinate(value: str, hemisphere: str, max_degrees: int) -> float:
    """Decimal degrees from an NMEA ``(d)ddmm.mmmm`` field and its hemisphere letter.

    Raises
    ------
    ValueError
        When the field is not a number, its minutes are 60 or more, the degrees exceed
        ``max_degrees``, or the hemisphere is none of N, S, E, W (either case).
    """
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


def time_of_day(value: str) -> float:
    """Seconds since midnight from ``hhmmss[.ss]``; NaN when the field is not such a time."""
    if len(value) < 6 or not value[:6].isdigit():
        return math.nan
    h, m, s = int(value[:2]), int(value[2:4]), float(value[4:])
    if h > 23 or m > 59 or s >= 61:
        return math.nan
    return 3600.0 * h + 60.0 * m + s


@functools.lru_cache(maxsize=1024)
def nmea_date(value: str) -> dt.date | None:
    """The calendar date of an RMC ``ddmmyy`` field, None when it is not a date."""
    try:
        return dt.datetime.strptime(value, "%d%m%y").date()
    except ValueError:
        return None


@dataclass
class Fix:
    """A GPS fix built from the sentences of one record (NaN where they lack a value)."""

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
        lat, lon = coordinate(f[2], f[3], 90), coordinate(f[4], f[5], 180)
        alt = float(f[9]) if len(f) > 9 and f[9] else math.nan
        self.lat, self.lon, self.time = lat, lon, time_of_day(f[1])
        self.elevation = alt if math.isfinite(alt) else math.nan
        self.from_gga = True

    def take_rmc(self, f: list[str]) -> None:
        """Date of an RMC sentence, and its position and time unless a GGA gave them."""
        if len(f) < 10:
            return
        if not self.from_gga and f[3] and f[5]:
            lat, lon = coordinate(f[3], f[4], 90), coordinate(f[5], f[6], 180)
            self.lat, self.lon, self.time = lat, lon, time_of_day(f[1])
        self.date = nmea_date(f[9])
