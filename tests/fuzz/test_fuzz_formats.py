"""The readers of other systems' formats on mutated files, in the fuzz worker process: a typed
error or a result, never a traceback, a hang, a crash or a changed input.

The valid profiles are those of tests/io/radar_format_files.py; tests/io/test_fuzz_formats.py
adds hand-picked out-of-range header fields and the HDF5 formats (BSI, gprMax, MATLAB v7.3)
in-process, whose reads are bounded by the HDF5 probe's child process.
"""

from __future__ import annotations

import functools
import tempfile
from pathlib import Path

import scipy.io
from hypothesis import given
from hypothesis import strategies as st

from tests.fuzz.harness import FUZZ, files
from tests.fuzz.samples import flip_bytes, replace_numbers
from tests.io import radar_format_files as formats

FLIPS = st.lists(st.tuples(st.integers(0, 1 << 16), st.integers(1, 255)), max_size=6)
KEEP = st.sampled_from([1.0, 1.0, 1.0, 0.9, 0.5, 0.1, 0.0])
NUMBERS = st.lists(st.tuples(st.integers(0, 400), st.integers(0, 50)), min_size=1, max_size=4)


@functools.cache
def profiles() -> dict[str, bytes]:
    """File name -> content of one valid profile of every format."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        formats.write_mala(folder)
        formats.write_pulseekko(folder)
        formats.write_impdar(folder / "imp.mat")
        scipy.io.savemat(folder / "cresis.mat", formats.cresis_variables())
        return {p.name: p.read_bytes() for p in folder.iterdir()}


def _read(worker, target: str, **replaced: bytes) -> None:
    """Read ``target`` of the profile whose files are those of ``profiles`` with ``replaced``."""
    stem = Path(target).stem
    base = {n: c for n, c in profiles().items() if Path(n).stem == stem}
    worker.run(
        {
            "kind": "read",
            "reader": "radargram",
            "target": target,
            "files": files(**{**base, **replaced}),
        }
    )


@FUZZ
@given(flips=FLIPS, keep=KEEP, numbers=NUMBERS)
def test_mala(worker, flips, keep, numbers):
    data = profiles()
    _read(worker, "prof.rd3", **{"prof.rd3": flip_bytes(data["prof.rd3"], flips, keep)})
    _read(worker, "prof.rd3", **{"prof.rad": replace_numbers(data["prof.rad"], numbers)})
    _read(worker, "prof.rd3", **{"prof.cor": replace_numbers(data["prof.cor"], numbers)})


@FUZZ
@given(flips=FLIPS, keep=KEEP, numbers=NUMBERS)
def test_pulseekko(worker, flips, keep, numbers):
    data = profiles()
    _read(worker, "line.DT1", **{"line.DT1": flip_bytes(data["line.DT1"], flips, keep)})
    _read(worker, "line.HD", **{"line.HD": replace_numbers(data["line.HD"], numbers)})
    _read(worker, "line.HD", **{"line.GPS": replace_numbers(data["line.GPS"], numbers)})


@FUZZ
@given(flips=FLIPS, keep=KEEP)
def test_matlab_impdar_and_cresis(worker, flips, keep):
    data = profiles()
    _read(worker, "imp.mat", **{"imp.mat": flip_bytes(data["imp.mat"], flips, keep)})
    _read(worker, "cresis.mat", **{"cresis.mat": flip_bytes(data["cresis.mat"], flips, keep)})
