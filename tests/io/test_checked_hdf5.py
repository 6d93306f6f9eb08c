"""Sealed HDF5 files: damage anywhere is reported before the HDF5 library parses the file.
Unsealed (foreign) files: a file that makes the HDF5 library loop is reported, not entered."""

from __future__ import annotations

import shutil
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

from alps_app.checked_hdf5 import (
    SEAL_MAGIC,
    USERBLOCK_BYTES,
    DamagedFileError,
    create_dataset,
    create_file,
    open_file,
    probe,
    verify,
)
from alps_app.errors import ALPSFormatError
from alps_app.io.hdf5 import read_radargram_h5, write_radargram_h5
from alps_app.io.radargram import Radargram


def _write(path):
    with create_file(path) as f:
        f.attrs["note"] = "a variable-length string lives in the global heap"
        create_dataset(f, "values", np.arange(1000.0))


def test_a_sealed_file_reads_back_with_plain_h5py_and_verifies(tmp_path):
    path = tmp_path / "a.h5"
    _write(path)
    assert path.read_bytes().startswith(SEAL_MAGIC)
    assert verify(path) is True
    with h5py.File(path, "r") as f:  # other programs skip the user block
        np.testing.assert_array_equal(f["values"][:], np.arange(1000.0))
        assert f["values"].fletcher32


@pytest.mark.parametrize("where", ["heap", "data", "end"])
def test_any_flipped_byte_after_the_user_block_is_detected(tmp_path, where):
    path = tmp_path / "a.h5"
    _write(path)
    raw = bytearray(path.read_bytes())
    text = b"a variable-length string"
    pos = {
        "heap": raw.index(text),
        "data": raw.index(np.arange(1000.0)[500:501].tobytes()),
        "end": len(raw) - 1,
    }[where]
    raw[pos] ^= 0x40
    path.write_bytes(bytes(raw))
    with pytest.raises(DamagedFileError, match="checksum mismatch"):
        open_file(path)


def test_a_truncated_sealed_file_is_detected(tmp_path):
    path = tmp_path / "a.h5"
    _write(path)
    path.write_bytes(path.read_bytes()[: USERBLOCK_BYTES + 100])
    with pytest.raises(DamagedFileError):
        verify(path)


def test_a_file_without_seal_is_opened_as_it_is(tmp_path):
    path = tmp_path / "foreign.h5"
    with h5py.File(path, "w") as f:
        f["x"] = [1, 2, 3]
    assert verify(path) is False
    with open_file(path) as f:
        assert list(f["x"][:]) == [1, 2, 3]


def test_a_damaged_radargram_file_is_a_format_error_naming_it(tmp_path):
    path = tmp_path / "r.h5"
    write_radargram_h5(path, Radargram(np.ones((16, 8), np.float32), 0.1))
    raw = bytearray(path.read_bytes())
    raw[-20] ^= 0xFF
    path.write_bytes(bytes(raw))
    with pytest.raises(ALPSFormatError, match="damaged") as info:
        read_radargram_h5(path)
    assert info.value.path == str(path)


DAMAGED_FOREIGN = Path(__file__).parent / "data" / "damaged_foreign.h5"
"""An HDF5 file written by plain h5py with seven flipped bits, on which the HDF5 library loops
forever while reading its attributes (found by flipping random bytes of a small file)."""


def test_walk_of_a_foreign_file_that_loops_the_hdf5_library_is_stopped():
    start = time.perf_counter()
    with pytest.raises(DamagedFileError, match="did not finish"):
        probe(DAMAGED_FOREIGN, timeout_s=2.0)
    assert time.perf_counter() - start < 30.0


def test_a_sound_foreign_file_passes_the_walk(tmp_path):
    path = tmp_path / "foreign.h5"
    with h5py.File(path, "w") as f:
        f.attrs["history"] = np.array(["one", "two"], dtype=h5py.string_dtype())
        f.create_dataset("data", data=np.arange(64.0).reshape(8, 8), compression="gzip")
    probe(path, timeout_s=30.0)


def test_reading_a_looping_foreign_file_is_a_format_error_and_the_reader_returns(tmp_path):
    """End to end through the radargram reader, in a separate interpreter so that a regression
    cannot hang the test run."""
    path = tmp_path / "foreign_radargram.h5"
    shutil.copy(DAMAGED_FOREIGN, path)
    code = (
        "import sys, alps_app.checked_hdf5 as c; c.PROBE_BASE_TIMEOUT_S = 2.0\n"
        "from alps_app.errors import ALPSFormatError\n"
        "from alps_app.io import read_radargram\n"
        "try:\n"
        "    read_radargram(sys.argv[1])\n"
        "except ALPSFormatError as exc:\n"
        "    print(type(exc).__name__, exc)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code, str(path)], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("ALPSFormatError")
    assert str(path) in done.stdout and "did not finish" in done.stdout
