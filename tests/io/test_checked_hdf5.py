"""Sealed HDF5 files: damage anywhere is reported before the HDF5 library parses the file."""

from __future__ import annotations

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
