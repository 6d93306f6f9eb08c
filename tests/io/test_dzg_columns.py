"""The DZG reader's column path against the per-sentence rules it stands in for.

Each column converter is compared with the Python rule it replaces (``float``,
``datetime.strptime``, :mod:`alps_app.io.nmea`), and whole pieces of damaged records are
turned into records both by the columns and with every sentence sent through the per-sentence
rules: the two must agree exactly, whatever the damage.
"""

from __future__ import annotations

import functools
import math
from unittest import mock

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from alps_app.io import dzg_records
from alps_app.io.dzg import dzg_text
from alps_app.io.nmea import nmea_checksum, nmea_date, time_of_day
from alps_app.io.nmea_columns import NO_DATE, Text, dates, decimals, times_of_day
from tests.conftest import SHARED
from tests.fuzz.samples import NASTY_NUMBERS, flip_bytes, replace_numbers, seeds
from tests.io.test_io_gps import _tolerant_record

CASES = settings(
    derandomize=True,
    database=None,
    deadline=None,
    max_examples=150,
    suppress_health_check=list(HealthCheck),
)

PLAIN = st.from_regex(r"\A[0-9]{0,9}(\.[0-9]{0,9})?\Z")
FIELD = st.one_of(
    PLAIN,
    st.from_regex(r"\A[-+]?[0-9.]{0,17}\Z"),
    st.text(alphabet="0123456789.+-eE _naif", max_size=12),
    st.sampled_from(NASTY_NUMBERS),
)


def _columns(values: list[str]) -> tuple[Text, np.ndarray, np.ndarray]:
    """The fields as one comma-separated piece of text, with their spans."""
    text = ",".join(values).encode("ascii", errors="replace")
    lengths = np.array([len(v.encode("ascii", errors="replace")) for v in values], dtype=np.int64)
    start = np.concatenate(([0], np.cumsum(lengths + 1)[:-1]))
    return Text(text), start, start + lengths


def _python_float(value: str, signed: bool) -> float | None:
    try:
        if not signed and value[:1] in "+-" and value:
            return None
        return float(value)
    except ValueError:
        return None


@CASES
@given(values=st.lists(FIELD, min_size=1, max_size=20), signed=st.booleans())
def test_decimal_columns_are_pythons_float(values, signed):
    text, start, stop = _columns(values)
    got, ok = decimals(text, start, stop, signed=signed)
    for value, x, converted in zip(values, got, ok, strict=True):
        expected = _python_float(value, signed)
        if converted:
            assert expected is not None and x == expected, value
            assert math.copysign(1, x) == math.copysign(1, expected), value
    plain = [v for v in values if v.strip(".") and len(v) <= 12 and v.count(".") <= 1]
    plain = [v for v in plain if all(c in "0123456789." for c in v)]
    plain = [v for v in plain if len(v.partition(".")[0]) <= 8 and len(v.partition(".")[2]) <= 8]
    assert all(ok[values.index(v)] for v in plain)


@CASES
@given(values=st.lists(st.one_of(st.from_regex(r"\A[0-9]{6}\Z"), FIELD), min_size=1))
def test_date_columns_are_strptime(values):
    text, start, stop = _columns(values)
    days, ok = dates(text, start, stop)
    for value, day, converted in zip(values, days, ok, strict=True):
        if converted:
            date = nmea_date(value)
            assert day == (NO_DATE if date is None else dzg_records.day_number(date)), value


@pytest.mark.parametrize("year", ["00", "68", "69", "99", "24", "23"])
def test_every_day_of_a_year_is_read_like_strptime(year):
    values = [f"{d:02d}{m:02d}{year}" for m in range(0, 14) for d in range(0, 33)]
    text, start, stop = _columns(values)
    days, ok = dates(text, start, stop)
    assert ok.all()
    expected = [dzg_records.day_number(nmea_date(v)) for v in values]
    np.testing.assert_array_equal(days, expected)


@CASES
@given(
    values=st.lists(
        st.one_of(st.from_regex(r"\A[0-9]{6}(\.[0-9]{0,4})?\Z"), FIELD, st.just("0")),
        min_size=1,
    )
)
def test_time_columns_are_the_time_of_day_rule(values):
    text, start, stop = _columns(values)
    got, ok = times_of_day(text, start, stop)
    for value, x, converted in zip(values, got, ok, strict=True):
        if converted:
            assert np.array_equal(x, time_of_day(value), equal_nan=True), value


TOKENS = [
    *NASTY_NUMBERS,
    *("n", "s", "e", "w", "X", "NN", "\xff", "+5", "-0", ".", "5.", ".5", " 12", "1_0"),
    *("000000", "290223", "290224", "10203", " 10203", "235960", "000061", "9000.0001"),
    *("18000.0", "12345678901234567", "1234567890.12345", "*", "$", "GNGGA", "GSSIS"),
]
SENTENCES = [
    "GPRMC,120004.00,A,7330.1200,N,04945.0000,W,0.0,0.0,140617,,,A",
    "GPRMC,120004.00,A,,N,04945.0000,W,0.0,0.0,311299,,,A",
    "GPRMC,120004.00,A,7330.1200,X,04945.0000,W,0.0,0.0,290224,,,A",
    "GPGGA,120005.5,7330.1200,S,04945.0000,E,1,08,1.0,-12.5,M,0.0,M,,",
    "GPGGA,0,7319.1596,N,04953.5352,W",
    "GSSIS,77,-1",
    "GSSIS,,",
]


@functools.cache
def _seed_records() -> list[bytes]:
    n = np.arange(40)
    written = dzg_text(3 * n, 75.6 - 1e-4 * n, -36.0 + 3e-3 * n, 2400 - 1.5 * n, 1.497e9 + 0.37 * n)
    out = [seeds()["rg.DZG"], written.encode(), _tolerant_record().encode()]
    out += [p.read_bytes()[:20_000] for p in sorted((SHARED / "data").glob("*/*.DZG"))]
    return out


MUTATION = st.tuples(
    st.integers(0, 8), st.integers(0, 10_000), st.integers(0, 10_000), st.sampled_from(TOKENS)
)


def _mutate(data: bytes, mutations: list[tuple[int, int, int, str]]) -> bytes:
    lines = data.split(b"\n")
    for op, i, j, token in mutations:
        i %= len(lines)
        line, tok = lines[i], token.encode("latin-1")
        fields = line.split(b",")
        if op == 0:
            fields[j % len(fields)] = tok
            lines[i] = b",".join(fields)
        elif op == 1:
            lines.insert(i, line)
        elif op == 2 and len(lines) > 1:
            del lines[i]
        elif op == 3:
            lines[i] = line[: j % (len(line) + 1)]
        elif op == 4:
            body = SENTENCES[j % len(SENTENCES)]
            checked = f"${body}*{nmea_checksum(body)}" if j % 2 else f"${body}"
            lines.insert(i, checked.encode())
        elif op == 5:
            lines[i] = b" " * (j % 2) + line + b" \t\r"[: j % 4]
        elif op == 6:
            lines[i] = line.lower() if j % 3 == 0 else line.replace(b"*", b"")
        elif op == 7 and line:
            k = j % len(line)
            lines[i] = line[:k] + tok + line[k + 1 :]
        elif op == 8:
            fields[j % len(fields)] += tok
            lines[i] = b",".join(fields)
    return b"\n".join(lines)


def _per_sentence_only(text, fields, rows, number, out):
    return rows


def _both_paths(chunk: bytes, require_checksum: bool, dates_needed: bool) -> None:
    by_columns = dzg_records.records(chunk, require_checksum, dates_needed)
    with (
        mock.patch.object(dzg_records, "_gssis_columns", _per_sentence_only),
        mock.patch.object(dzg_records, "_gga_columns", _per_sentence_only),
        mock.patch.object(dzg_records, "_rmc_columns", _per_sentence_only),
    ):
        by_sentence = dzg_records.records(chunk, require_checksum, dates_needed)
    assert by_columns.dtype == by_sentence.dtype and by_columns.shape == by_sentence.shape
    for name in by_columns.dtype.names:
        a, b = by_columns[name], by_sentence[name]
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), name
        if a.dtype.kind == "f":
            assert np.array_equal(np.signbit(a), np.signbit(b)), name


@CASES
@given(
    seed=st.integers(0, 10),
    family=st.sampled_from(["flips", "numbers", "lines"]),
    flips=st.lists(st.tuples(st.integers(0, 1 << 20), st.integers(1, 255)), max_size=8),
    numbers=st.lists(st.tuples(st.integers(0, 400), st.integers(0, 50)), min_size=1, max_size=5),
    mutations=st.lists(MUTATION, min_size=1, max_size=6),
    newline=st.sampled_from([b"\n", b"\r\n", b"\r"]),
    require_checksum=st.booleans(),
    dates_needed=st.booleans(),
)
def test_columns_and_per_sentence_rules_give_the_same_records(
    seed, family, flips, numbers, mutations, newline, require_checksum, dates_needed
):
    records = _seed_records()
    data = records[seed % len(records)]
    if family == "flips":
        data = flip_bytes(data, flips, 1.0)
    elif family == "numbers":
        data = replace_numbers(data, numbers)
    else:
        data = _mutate(data.replace(b"\r\n", b"\n"), mutations).replace(b"\n", newline)
    _both_paths(data, require_checksum, dates_needed)


def test_the_real_records_take_the_column_path(shared_data):
    # the GreenTrACS short form and the ImpDAR receiver are read without the slow path
    for path in sorted(shared_data.glob("*/*.DZG")):
        with mock.patch.object(dzg_records, "sentence_record", side_effect=AssertionError):
            dzg_records.records(path.read_bytes(), b"*" in path.read_bytes())
        _both_paths(path.read_bytes(), b"*" in path.read_bytes(), True)
