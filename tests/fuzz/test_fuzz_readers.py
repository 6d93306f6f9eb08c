"""Every reader and schema on mutated files: a typed error or a result, never a traceback, a
hang, a crash or a changed input."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.fuzz.harness import FUZZ, files
from tests.fuzz.samples import flip_bytes, replace_numbers, seeds

FLIPS = st.lists(st.tuples(st.integers(0, 1 << 20), st.integers(1, 255)), max_size=6)
KEEP = st.sampled_from([1.0, 1.0, 1.0, 0.9, 0.5, 0.1, 0.0])
NUMBERS = st.lists(st.tuples(st.integers(0, 400), st.integers(0, 50)), min_size=1, max_size=4)


def _read(worker, reader: str, target: str, content: bytes, **others: bytes) -> None:
    worker.run(
        {
            "kind": "read",
            "reader": reader,
            "target": target,
            "files": files(**others, **{target: content}),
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
