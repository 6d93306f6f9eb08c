"""NMEA sentences as columns: the fields of thousands of lines of a GPS record parsed at once.

A piece of a text file is held as a byte array. Its lines, their checksums and the spans of
their comma-separated fields are found with numpy, and the numeric fields are converted as
columns, eight bytes at a time: the bytes of a field are loaded as one 64-bit word and its
digits checked and combined with a few integer operations on the word. Each converter gives
the values with ``ok``, False where the field is not in the plain form it converts (digits
and at most one point: up to 8 digits before it, 8 after, 15 in all); the sentence is then
read with the sentence-by-sentence rules of :mod:`alps_app.io.nmea` instead, so both paths
give the same result on every input.

A decimal of at most 15 digits is converted exactly as Python's ``float`` does: its digits
form an integer below 2**53 and its power of ten is exact, so their quotient is the correctly
rounded value.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from alps_app.io.nmea import split_sentence

NO_DATE = np.iinfo(np.int64).min
"""Day number standing for "no date"."""

_U = np.uint64
_ALL = _U(0xFFFFFFFFFFFFFFFF)
_ZEROS = _U(0x3030303030303030)
_HIGH_NIBBLES = _U(0xF0F0F0F0F0F0F0F0)
_SIXES = _U(0x0606060606060606)
_DOTS = _U(0x2E2E2E2E2E2E2E2E)
_ONES = _U(0x0101010101010101)
_HIGH_BITS = _U(0x8080808080808080)
_POW10 = np.array([float(10**k) for k in range(16)])
_POW10_INT = np.array([10**k for k in range(17)], dtype=np.uint64)
_PAD = 16
_HEX = np.full(256, 255, dtype=np.uint8)
_HEX[np.frombuffer(b"0123456789ABCDEFabcdef", np.uint8)] = [*range(16), *range(10, 16)]
_SPACE = np.zeros(256, dtype=bool)
_SPACE[np.frombuffer(b" \t\n\r\x0b\x0c", np.uint8)] = True


def _low_bytes(n: np.ndarray) -> np.ndarray:
    """Masks of the ``n`` (0 to 8) low-order bytes of a word."""
    return ~(_ALL << (_U(8) * n.astype(np.uint64)))


def _digits(word: np.ndarray) -> np.ndarray:
    """Where all 8 bytes of a word are ASCII digits."""
    return ((word & _HIGH_NIBBLES) == _ZEROS) & (((word + _SIXES) & _HIGH_NIBBLES) == _ZEROS)


def _value(word: np.ndarray) -> np.ndarray:
    """The number written by 8 ASCII digits (first byte the most significant)."""
    x = word - _ZEROS
    x = x * _U(10) + (x >> _U(8))
    low = (x & _U(0x000000FF000000FF)) * _U(100 + (1000000 << 32))
    high = ((x >> _U(16)) & _U(0x000000FF000000FF)) * _U(1 + (10000 << 32))
    return (low + high) >> _U(32)


class Text:
    """A piece of a text file as bytes, read as bytes or as 64-bit words at any position.

    ``breaks``, ``stars`` and ``commas`` are the positions of the line breaks (CR or LF) and
    of the ``*`` and ``,`` bytes.
    """

    def __init__(self, chunk: bytes) -> None:
        self.chunk = chunk
        self.bytes = a = np.frombuffer(chunk, dtype=np.uint8)
        padded = np.zeros(-(-(a.size + 3 * _PAD) // 8) * 8, np.uint8)
        padded[_PAD : _PAD + a.size] = a
        self._padded = padded
        self._words = padded.view("<u8")
        self._at_every_byte = np.ndarray(
            (padded.size - 7,), dtype="<u8", buffer=padded, strides=(1,)
        )  # the (unaligned) word starting at each byte
        self._xor: np.ndarray | None = None
        special = np.flatnonzero((a == 10) | (a == 13) | (a == 42) | (a == 44))
        comma = a[special] == 44
        self.commas = special[comma]
        other = special[~comma]
        star = a[other] == 42
        self.breaks, self.stars = other[~star], other[star]

    def byte(self, at: np.ndarray) -> np.ndarray:
        """The bytes at positions ``at`` (zero outside the piece, up to 8 bytes before it)."""
        return self._padded[at + _PAD]

    def word(self, at: np.ndarray) -> np.ndarray:
        """The 8 bytes from each position ``at`` as little-endian words (first byte lowest)."""
        return self._at_every_byte[at + _PAD]

    def xor_before(self, at: np.ndarray) -> np.ndarray:
        """XOR of all bytes before each position ``at``."""
        if self._xor is None:
            self._xor = np.bitwise_xor.accumulate(self._words)
        words = self._xor
        p = (at + _PAD).astype(np.uint64)
        q = p >> _U(3)
        x = np.where(q > 0, words[np.maximum(q, _U(1)) - _U(1)], _U(0))
        x ^= self._words[q] & _low_bytes(p & _U(7))
        x ^= x >> _U(32)
        x ^= x >> _U(16)
        x ^= x >> _U(8)
        return x & _U(0xFF)

    def decode(self, begin: int, end: int) -> str:
        return self.chunk[begin:end].decode("ascii", errors="replace")


@dataclass
class Sentences:
    """The sentences of a piece of text that pass the checksum rules.

    ``number``, ``begin`` and ``end`` are those of the plain lines (``$`` first, no blank
    last): the line's index in the piece and the span of its body (between ``$`` and ``*`` or
    the line end). ``odd`` holds the line index and fields of the other sound lines (leading
    or trailing blanks), split by :func:`alps_app.io.nmea.split_sentence`. ``n_lines`` counts
    all lines.
    """

    number: np.ndarray
    begin: np.ndarray
    end: np.ndarray
    odd: list[tuple[int, list[str]]]
    n_lines: int


def sentences(text: Text, require_checksum: bool) -> Sentences:
    """The sound sentences of ``text``.

    A sentence whose checksum is wrong is dropped; with ``require_checksum`` (a file whose
    sentences carry checksums) a sentence without one is dropped too, except a ``$GSSIS``
    line (GSSIS writes those without). The checksum of a body is the XOR of the running XOR of
    the bytes at its two ends, so all are checked at once.
    """
    a, breaks = text.bytes, text.breaks
    starts = np.concatenate(([0], breaks + 1))
    ends = np.concatenate((breaks, [a.size]))
    keep = ends > starts
    starts, ends = starts[keep], ends[keep]
    first, last = text.byte(starts), text.byte(ends - 1)
    plain = (first == ord("$")) & ~_SPACE[last]
    odd = _SPACE[first] | ((first == ord("$")) & _SPACE[last])
    stars = np.concatenate((text.stars, [a.size]))
    star = stars[np.searchsorted(stars, starts)]
    starred = plain & (star < ends)
    s, begin = star[starred], starts[starred] + 1
    high, low = _HEX[text.byte(s + 1)], _HEX[text.byte(s + 2)]
    given = high.astype(np.uint64) * _U(16) + low
    xor = text.xor_before(s) ^ text.xor_before(begin)
    sound = plain.copy()
    sound[starred] = (ends[starred] == s + 3) & (high < 16) & (low < 16) & (given == xor)
    body_end = np.where(starred, star, ends)
    if require_checksum:
        gssis = (body_end - starts > 5) & ((text.word(starts + 1) & _FIVE_BYTES) == _GSSIS)
        sound &= starred | gssis
    number = np.flatnonzero(sound)
    odd_fields = []
    for i in np.flatnonzero(odd).tolist():
        line = text.decode(int(starts[i]), int(body_end[i]))
        checked = require_checksum and not line.lstrip().startswith("$GSSIS")
        fields = split_sentence(line, checked)
        if fields:
            odd_fields.append((i, fields))
    return Sentences(number, starts[number] + 1, body_end[number], odd_fields, starts.size)


def tag(name: bytes) -> np.uint64:
    """A name of up to 8 bytes as the word :meth:`Text.word` loads where it is written."""
    return _U(int.from_bytes(name, "little"))


_GSSIS = tag(b"GSSIS")
_FIVE_BYTES = tag(b"\xff" * 5)


class Fields:
    """The spans of the comma-separated fields of sentence bodies ``[begin, end)``."""

    def __init__(self, text: Text, begin: np.ndarray, end: np.ndarray) -> None:
        self.begin, self.end = begin, end
        self.first = np.searchsorted(text.commas, begin)
        self.count = np.searchsorted(text.commas, end) - self.first + 1
        self._commas = np.concatenate((text.commas, [text.bytes.size]))

    def of(self, rows: np.ndarray) -> Fields:
        """The fields of the sentences ``rows``."""
        out = object.__new__(Fields)
        out.begin, out.end = self.begin[rows], self.end[rows]
        out.first, out.count, out._commas = self.first[rows], self.count[rows], self._commas
        return out

    def span(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Start and end of field ``k`` of each sentence (empty where absent)."""
        last = self._commas.size - 1
        after = self._commas[np.minimum(self.first + k - 1, last)] + 1
        start = self.begin if k == 0 else after
        stop = np.where(
            self.count - 1 > k, self._commas[np.minimum(self.first + k, last)], self.end
        )
        present = self.count > k
        return np.where(present, start, self.begin), np.where(present, stop, self.begin)


def _right_aligned(text: Text, end: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Words holding the ``n`` (0 to 8) bytes before ``end`` as their high bytes, '0' before."""
    keep = ~_low_bytes(8 - n)
    return (text.word(end - 8) & keep) | (_ZEROS & ~keep)


def _left_aligned(text: Text, start: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Words holding the ``n`` (0 to 8) bytes from ``start`` as their low bytes, '0' after."""
    keep = _low_bytes(n)
    return (text.word(start) & keep) | (_ZEROS & ~keep)


def integers(text: Text, start: np.ndarray, stop: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unsigned integer fields of 1 to 12 digits: ``(value, ok)``."""
    n = stop - start
    ok = (n >= 1) & (n <= 12)
    n = np.clip(n, 0, 12)
    low = _right_aligned(text, stop, np.minimum(n, 8))
    high = _right_aligned(text, stop - 8, np.maximum(n - 8, 0))
    ok &= _digits(low) & _digits(high)
    return (_value(high) * _U(10**8) + _value(low)).astype(np.int64), ok


def _first_dot(text: Text, start: np.ndarray, stop: np.ndarray) -> np.ndarray:
    """Position of the first ``.`` in each field, or its end when there is none in the first
    nine bytes (a field with a point later has over 8 digits before it)."""
    word = text.word(start)
    x = word ^ _DOTS
    found = (x - _ONES) & ~x & _HIGH_BITS  # the lowest set bit marks the first '.' byte
    lowest = found & (~found + _U(1))
    at = (np.frexp(lowest.astype(np.float64))[1] - 8) // 8
    n = stop - start
    at = np.where(
        (found != 0) & (at < n), at, np.where((n > 8) & (text.byte(start + 8) == 46), 8, n)
    )
    return start + at


def decimals(
    text: Text, start: np.ndarray, stop: np.ndarray, *, signed: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """Decimal fields (``ddd.ddd``, with a leading ``+``/``-`` when ``signed``): ``(value, ok)``."""
    negative = np.zeros(start.shape, bool)
    if signed:
        lead = text.byte(start)
        negative = (lead == ord("-")) & (stop > start)
        start = start + (negative | ((lead == ord("+")) & (stop > start)))
    point = _first_dot(text, start, stop)
    n_int = point - start
    n_frac = np.maximum(stop - point - 1, 0)
    ok = (n_int >= 0) & (n_int <= 8) & (n_frac <= 8) & (n_int + n_frac >= 1)
    ok &= n_int + n_frac <= 15
    n_int, n_frac = np.clip(n_int, 0, 8), np.clip(n_frac, 0, 8)
    whole = _right_aligned(text, point, n_int)
    fraction = _left_aligned(text, point + 1, n_frac)
    ok &= _digits(whole) & _digits(fraction)
    mantissa = _value(whole) * _POW10_INT[n_frac] + _value(fraction) // _POW10_INT[8 - n_frac]
    value = mantissa.astype(np.float64) / _POW10[n_frac]
    return np.where(negative, -value, value), ok


def coordinates(
    text: Text,
    value: tuple[np.ndarray, np.ndarray],
    hemisphere: tuple[np.ndarray, np.ndarray],
    max_degrees: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Decimal degrees of ``(d)ddmm.mmmm`` fields: ``(degrees, valid, ok)``.

    ``valid`` is the column form of :func:`alps_app.io.nmea.coordinate` not raising (minutes
    below 60, at most ``max_degrees``, hemisphere one of N, S, E, W in either case).
    """
    raw, ok = decimals(text, *value)
    degrees = np.floor(raw / 100.0)
    minutes = raw - 100.0 * degrees
    out = degrees + minutes / 60.0
    letter = text.byte(hemisphere[0]) | 0x20
    single = hemisphere[1] - hemisphere[0] == 1
    south = single & ((letter == ord("s")) | (letter == ord("w")))
    north = single & ((letter == ord("n")) | (letter == ord("e")))
    valid = (minutes < 60.0) & (out <= max_degrees) & (south | north)
    return np.where(south, -out, out), valid, ok


def _pairs(word: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The two-digit numbers of bytes 0-1, 2-3 and 4-5 of words of digits."""
    x = (word - _ZEROS).astype(np.int64)
    d = [(x >> (8 * i)) & 0xFF for i in range(6)]
    return d[0] * 10 + d[1], d[2] * 10 + d[3], d[4] * 10 + d[5]


def times_of_day(text: Text, start: np.ndarray, stop: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Seconds since midnight of ``hhmmss[.ss]`` fields (NaN where not such a time): ``(s, ok)``."""
    word = _left_aligned(text, start, np.full(start.shape, 6))
    timed = (stop - start >= 6) & _digits(word)
    hours, minutes, _ = _pairs(word)
    seconds, ok = decimals(text, start + 4, np.maximum(stop, start + 4))
    value = 3600.0 * hours + 60.0 * minutes + seconds
    good = timed & (hours <= 23) & (minutes <= 59) & (seconds < 61)
    return np.where(good, value, np.nan), ok | ~timed


def dates(text: Text, start: np.ndarray, stop: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Days since 1970-01-01 of ``ddmmyy`` fields (:data:`NO_DATE` where empty or impossible).

    ``ok`` holds for six digits or an empty field; years 69-99 are 1969-1999 and 00-68 are
    2000-2068, as ``datetime.strptime`` reads ``%y``.
    """
    word = _left_aligned(text, start, np.full(start.shape, 6))
    n = stop - start
    six = (n == 6) & _digits(word)
    day, month, yy = _pairs(word)
    good = six & (day >= 1) & (day <= 31) & (month >= 1) & (month <= 12)
    year = np.where(yy <= 68, 2000 + yy, 1900 + yy)
    first = ((year - 1970) * 12 + np.where(good, month, 1) - 1).astype("datetime64[M]")
    days = first.astype("datetime64[D]") + (np.where(good, day, 1) - 1)
    good &= days < (first + 1).astype("datetime64[D]")
    return np.where(good, days.astype(np.int64), NO_DATE), six | (n == 0)
