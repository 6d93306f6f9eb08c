"""Every reader and schema on mutated files: a typed error or a result, never a traceback, a
hang, a crash or a changed input."""

from __future__ import annotations

import struct

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.fuzz.harness import FUZZ, files
from tests.fuzz.samples import flip_bytes, replace_numbers, seeds

FLIPS = st.lists(st.tuples(st.integers(0, 1 << 20), st.integers(1, 255)), max_size=6)
KEEP = st.sampled_from([1.0, 1.0, 1.0, 0.9, 0.5, 0.1, 0.0])
NUMBERS = st.lists(st.tuples(st.integers(0, 400), st.integers(0, 50)), min_size=1, max_size=4)


def _read(
    worker, reader: str, target: str, content: bytes, must_read: bool = False, **others: bytes
) -> None:
    worker.run(
        {
            "kind": "read",
            "reader": reader,
            "target": target,
            "files": files(**others, **{target: content}),
            "must_read": must_read,
        }
    )


@FUZZ
@given(flips=FLIPS, keep=KEEP)
def test_dzt_with_flipped_bytes(worker, flips, keep):
    data = seeds()
    _read(
        worker,
        "radargram",
        "rg.DZT",
        flip_bytes(data["rg.DZT"], flips, keep),
        **{"rg.DZG": data["rg.DZG"]},
    )


HEADER_FLOATS = (10, 14, 18, 22, 54, 58, 62)
"""Offsets of the float fields of a DZT header: rates, marks, position, epsr, top, depth."""

FLOAT32 = st.one_of(
    st.sampled_from([0.0, -0.0, -1.0, 1e-45, 3.4e38, float("nan"), float("inf"), -float("inf")]),
    st.floats(width=32, allow_nan=True, allow_infinity=True),
)


@settings(FUZZ, max_examples=10)
@given(
    floats=st.lists(st.tuples(st.sampled_from(HEADER_FLOATS), FLOAT32), max_size=4),
    antenna=st.binary(min_size=14, max_size=14),
    dates=st.binary(min_size=8, max_size=8),
    system=st.integers(0, 255),
)
def test_dzt_header_fields_that_do_not_place_the_samples_never_make_the_file_unreadable(
    worker, floats, antenna, dates, system
):
    raw = bytearray(seeds()["rg.DZT"])
    for offset, value in floats:
        struct.pack_into("<f", raw, offset, value)
    raw[98:112], raw[32:40], raw[113] = antenna, dates, system
    for reader in ("radargram", "radargram header"):
        _read(worker, reader, "rg.DZT", bytes(raw), True, **{"rg.DZG": seeds()["rg.DZG"]})


@settings(FUZZ, max_examples=10)
@given(flips=FLIPS, keep=KEEP, newline=st.sampled_from([b"\r\n", b"\n", b"\r", b" \r\n\t"]))
def test_dzg_with_flipped_bytes_and_any_line_ends(worker, flips, keep, newline):
    dzg = flip_bytes(seeds()["rg.DZG"].replace(b"\r\n", newline), flips, keep)
    _read(worker, "gps", "rg.DZG", dzg)
    _read(worker, "radargram header", "rg.DZT", seeds()["rg.DZT"], True, **{"rg.DZG": dzg})


@FUZZ
@given(numbers=NUMBERS)
def test_dzg_and_kml_with_absurd_numbers_never_block_the_radargram(worker, numbers):
    data = seeds()
    dzg = replace_numbers(data["rg.DZG"], numbers)
    _read(worker, "radargram", "rg.DZT", data["rg.DZT"], **{"rg.DZG": dzg})
    _read(worker, "gps", "rg.DZG", dzg)
    _read(worker, "gps", "rg.kml", replace_numbers(data["rg.kml"], numbers))


@FUZZ
@given(flips=FLIPS, keep=KEEP)
def test_mat_radargram_with_flipped_bytes(worker, flips, keep):
    _read(worker, "radargram", "rg.mat", flip_bytes(seeds()["rg.mat"], flips, keep))


@FUZZ
@given(flips=FLIPS, keep=KEEP)
def test_sealed_hdf5_radargram_and_session_with_flipped_bytes(worker, flips, keep):
    data = seeds()
    _read(worker, "radargram", "rg.h5", flip_bytes(data["rg.h5"], flips, keep))
    _read(worker, "session", "session.h5", flip_bytes(data["session.h5"], flips, keep))


@settings(FUZZ, max_examples=5)
@given(flips=FLIPS, keep=KEEP)
def test_foreign_hdf5_with_flipped_bytes(worker, flips, keep):
    _read(worker, "radargram", "foreign.h5", flip_bytes(seeds()["foreign.h5"], flips, keep))


@FUZZ
@given(
    numbers=NUMBERS,
    flips=st.lists(st.tuples(st.integers(0, 1 << 16), st.integers(1, 255)), max_size=2),
)
def test_text_schemas_with_absurd_numbers(worker, numbers, flips):
    data = seeds()
    for name, reader in (
        ("recipe.toml", "recipe"),
        ("terrain.toml", "terrain"),
        ("rover.toml", "rover"),
        ("scenario.toml", "scenario"),
        ("bank.json", "bank"),
        ("log.csv", "log"),
    ):
        content = flip_bytes(replace_numbers(data[name], numbers), flips, 1.0)
        _read(worker, reader, name, content)
