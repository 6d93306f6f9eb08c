"""The sentences of a piece of a GSSI ``.DZG`` file as records: what each one tells its block.

A record is a ``$GSSIS`` sentence (the radar scan a block of GPS sentences belongs to) or a
GGA or RMC sentence with an effect on its block; other and damaged sentences give none.
Sentences in the plain form are converted as columns (:mod:`alps_app.io.nmea_columns`), the
others one at a time with the rules of :mod:`alps_app.io.nmea`, so the records do not depend
on which path a sentence took.
"""

from __future__ import annotations

import datetime as dt
import math

import numpy as np

from alps_app.io.nmea import Fix, nmea_date
from alps_app.io.nmea_columns import (
    NO_DATE,
    Fields,
    Sentences,
    Text,
    coordinates,
    dates,
    decimals,
    integers,
    sentences,
    tag,
    times_of_day,
)

MAX_SCAN = 2**31 - 1
"""Largest scan number of a ``$GSSIS`` block (a block with a larger one is skipped)."""

GSSIS, BAD_GSSIS, GGA, RMC = 0, 1, 2, 3
"""Record kinds: a block with a usable scan number, one without (its sentences are skipped),
a GGA position, an RMC sentence."""

NO_POSITION, POSITION, BAD_POSITION = 0, 1, 2
"""What the position fields of an RMC record hold: nothing, a position, a damaged one (a
damaged RMC sentence gives its block no date either, unless a GGA came before it)."""

RECORD = np.dtype(
    [
        ("kind", "i1"),
        ("scan", "f8"),
        ("lat", "f8"),
        ("lon", "f8"),
        ("time", "f8"),
        ("elevation", "f8"),
        ("position", "i1"),
        ("day", "i8"),
    ]
)
"""A record: scan of a GSSIS; degrees, seconds of day and metres of a GGA or RMC position;
RMC date as days since 1970-01-01 (:data:`~alps_app.io.nmea_columns.NO_DATE` when none)."""

_EPOCH = dt.date(1970, 1, 1)


def day_number(date: dt.date | None) -> int:
    """Days since 1970-01-01 of ``date``; :data:`NO_DATE` for None."""
    return NO_DATE if date is None else (date - _EPOCH).days


def sentence_record(f: list[str]) -> tuple[float | int, ...] | None:
    """The record of one sentence's fields by the rules of :class:`~alps_app.io.nmea.Fix`."""
    nan = math.nan
    kind, fix = f[0], Fix(0)
    if kind == "GSSIS":
        try:
            scan = int(f[1]) if len(f[1]) <= 12 else -1
        except (ValueError, IndexError):
            scan = -1
        if 0 <= scan <= MAX_SCAN:
            return GSSIS, float(scan), nan, nan, nan, nan, NO_POSITION, NO_DATE
        return BAD_GSSIS, nan, nan, nan, nan, nan, NO_POSITION, NO_DATE
    if kind.endswith("GGA"):
        try:
            fix.take_gga(f)
        except (ValueError, IndexError):
            return None
        if not fix.from_gga:
            return None
        return GGA, nan, fix.lat, fix.lon, fix.time, fix.elevation, NO_POSITION, NO_DATE
    if kind.endswith("RMC") and len(f) >= 10:
        try:
            fix.take_rmc(f)
            position = POSITION if math.isfinite(fix.lat) else NO_POSITION
        except (ValueError, IndexError):
            position = BAD_POSITION
        day = day_number(nmea_date(f[9]))
        return RMC, nan, fix.lat, fix.lon, fix.time, nan, position, day
    return None


def records(chunk: bytes, require_checksum: bool, dates: bool = True) -> np.ndarray:
    """The records (:data:`RECORD`) of the sound sentences of ``chunk``, in line order.

    Without ``dates`` (the file's first date is known) an RMC sentence inside a block of the
    piece that has a GGA position is not read: it can change neither the fix nor the date.
    """
    text = Text(chunk)
    found = sentences(text, require_checksum)
    out = np.zeros(found.n_lines, RECORD)
    out["kind"] = -1
    for name in ("scan", "lat", "lon", "time", "elevation"):
        out[name] = np.nan
    out["day"] = NO_DATE
    fields = Fields(text, found.begin, found.end)
    start, stop = fields.span(0)
    n = stop - start
    gssis = (n == 5) & ((text.word(start) & tag(b"\xff" * 5)) == tag(b"GSSIS"))
    ending = text.word(stop - 3) & tag(b"\xff" * 3)
    gga = (n >= 3) & (ending == tag(b"GGA"))
    rmc = np.flatnonzero((n >= 3) & (ending == tag(b"RMC")))
    left = [
        _gssis_columns(text, fields, np.flatnonzero(gssis), found.number, out),
        _gga_columns(text, fields, np.flatnonzero(gga), found.number, out),
    ]
    _per_sentence(text, found, np.concatenate(left), out)
    for line, f in found.odd:
        record = sentence_record(f)
        if record is not None:
            out[line] = record
    if not dates:
        rmc = rmc[~_closed_with_gga(out["kind"], found.number[rmc])]
    _per_sentence(text, found, _rmc_columns(text, fields, rmc, found.number, out), out)
    return out[out["kind"] >= 0]


def _per_sentence(text: Text, found: Sentences, rows: np.ndarray, out: np.ndarray) -> None:
    """Fill the records of the plain sentences ``rows`` by the per-sentence rules."""
    for i in rows.tolist():
        record = sentence_record(text.decode(int(found.begin[i]), int(found.end[i])).split(","))
        if record is not None:
            out[found.number[i]] = record


def _closed_with_gga(kind: np.ndarray, lines: np.ndarray) -> np.ndarray:
    """Whether each line lies in a block that starts and ends in the piece and has a GGA."""
    block = np.cumsum((kind == GSSIS) | (kind == BAD_GSSIS))
    if block.size == 0:
        return np.zeros(lines.shape, bool)
    has_gga = np.zeros(block[-1] + 1, bool)
    has_gga[block[kind == GGA]] = True
    b = block[lines]
    return has_gga[b] & (b > 0) & (b < block[-1])


def _gssis_columns(
    text: Text, fields: Fields, rows: np.ndarray, number: np.ndarray, out: np.ndarray
) -> np.ndarray:
    """Fill the records of the ``$GSSIS`` rows; return the rows left to the per-sentence rules."""
    these = fields.of(rows)
    start, stop = these.span(1)
    scan, ok = integers(text, start, stop)
    n = stop - start
    absent = (these.count < 2) | (n == 0) | (n > 12)
    good = ok & ~absent & (scan <= MAX_SCAN)
    done = ok | absent
    at = number[rows[done]]
    out["kind"][at] = np.where(good[done], GSSIS, BAD_GSSIS)
    out["scan"][at] = np.where(good[done], scan[done], np.nan)
    return rows[~done]


def _gga_columns(
    text: Text, fields: Fields, rows: np.ndarray, number: np.ndarray, out: np.ndarray
) -> np.ndarray:
    """Fill the records of the GGA rows (see :meth:`Fix.take_gga`); return the rows left over."""
    rows = rows[fields.count[rows] >= 6]
    these = fields.of(rows)
    span = {k: these.span(k) for k in (1, 2, 3, 4, 5, 9)}
    filled = (span[2][1] > span[2][0]) & (span[4][1] > span[4][0])
    lat, lat_valid, lat_ok = coordinates(text, span[2], span[3], 90)
    lon, lon_valid, lon_ok = coordinates(text, span[4], span[5], 180)
    time, time_ok = times_of_day(text, *span[1])
    has_alt = (these.count > 9) & (span[9][1] > span[9][0])
    alt, alt_ok = decimals(text, *span[9], signed=True)
    ok = lat_ok & lon_ok & time_ok & (alt_ok | ~has_alt)
    take = filled & ok & lat_valid & lon_valid
    at = number[rows[take]]
    out["kind"][at] = GGA
    out["lat"][at], out["lon"][at], out["time"][at] = lat[take], lon[take], time[take]
    out["elevation"][at] = np.where(has_alt, alt, np.nan)[take]
    return rows[filled & ~ok]


def _rmc_columns(
    text: Text, fields: Fields, rows: np.ndarray, number: np.ndarray, out: np.ndarray
) -> np.ndarray:
    """Fill the records of the RMC rows (see :meth:`Fix.take_rmc`); return the rows left over."""
    rows = rows[fields.count[rows] >= 10]
    span = {k: fields.of(rows).span(k) for k in (1, 3, 4, 5, 6, 9)}
    day, day_ok = dates(text, *span[9])
    filled = (span[3][1] > span[3][0]) & (span[5][1] > span[5][0])
    lat, lat_valid, lat_ok = coordinates(text, span[3], span[4], 90)
    lon, lon_valid, lon_ok = coordinates(text, span[5], span[6], 180)
    time, time_ok = times_of_day(text, *span[1])
    ok = day_ok & (~filled | (lat_ok & lon_ok & time_ok))
    good = filled & lat_valid & lon_valid
    at = number[rows[ok]]
    out["kind"][at] = RMC
    out["position"][at] = np.where(filled, np.where(good, POSITION, BAD_POSITION), NO_POSITION)[ok]
    out["lat"][at] = np.where(good, lat, np.nan)[ok]
    out["lon"][at] = np.where(good, lon, np.nan)[ok]
    out["time"][at] = np.where(good, time, np.nan)[ok]
    out["elevation"][at] = np.nan
    out["day"][at] = day[ok]
    return rows[~ok]
