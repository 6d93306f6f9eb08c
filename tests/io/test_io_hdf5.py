"""The native HDF5 radargram format (file and group level)."""

from __future__ import annotations

import dataclasses

import h5py
import numpy as np
import pytest

from alps_app.errors import ALPSFormatError
from alps_app.io.hdf5 import (
    FORMAT_NAME,
    FORMAT_VERSION,
    read_radargram_group,
    read_radargram_h5,
    write_radargram_group,
    write_radargram_h5,
)


def _assert_same(a, b):
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            np.testing.assert_array_equal(x, y)
        else:
            assert x == y, f.name


def test_file_round_trip_keeps_everything(tmp_path, radargram):
    rg = radargram.with_step("bandpass", params={"low_mhz": 250.0, "high_mhz": 550.0})
    rg = dataclasses.replace(
        rg,
        time_zero_sample=12.5,
        distance=np.arange(rg.n_traces, dtype=float) * 5.0,
        sources=("a.DZT", "b.DZT"),
        header={"rh_nsamp": 65, "nested": {"x": [1, 2]}},
    )
    path = tmp_path / "r.h5"
    write_radargram_h5(path, rg)
    back = read_radargram_h5(path)
    _assert_same(rg, back)
    with h5py.File(path) as f:
        assert f.attrs["format"] == FORMAT_NAME
        assert f.attrs["format_version"] == FORMAT_VERSION
        assert f["data"].compression == "gzip" and f["data"].chunks is not None


def test_group_round_trip_inside_another_file(tmp_path, radargram_factory):
    rg = radargram_factory(gps=False)
    path = tmp_path / "session.h5"
    with h5py.File(path, "w") as f:
        f.attrs["format"] = "something-else"
        write_radargram_group(f.create_group("radargram/data"), rg)
    with h5py.File(path) as f:
        back = read_radargram_group(f["radargram/data"])
        with pytest.raises(ALPSFormatError, match="not an alps-radargram"):
            read_radargram_group(f)
    _assert_same(rg, back)


def test_newer_version_and_damage_are_format_errors(tmp_path, radargram):
    path = tmp_path / "r.h5"
    write_radargram_h5(path, radargram)
    with h5py.File(path, "a") as f:
        f.attrs["format_version"] = FORMAT_VERSION + 1
    with pytest.raises(ALPSFormatError, match="newer"):
        read_radargram_h5(path)
    with h5py.File(path, "a") as f:
        f.attrs["format_version"] = FORMAT_VERSION
        del f["lat"]
        f["lat"] = np.zeros(3)
    with pytest.raises(ALPSFormatError, match="damaged"):
        read_radargram_h5(path)


def test_non_finite_amplitudes_are_a_format_error_naming_the_file(tmp_path, radargram):
    # as for MATLAB files: a NaN in a stored radargram is damage, not data to trace or filter
    # written by another program (plain h5py, no seal), so only the content check can catch it
    path = tmp_path / "nan.h5"
    with h5py.File(path, "w") as f:
        write_radargram_group(f, radargram)
        f["data"][3, 2] = np.nan
    with pytest.raises(ALPSFormatError, match="non-finite") as info:
        read_radargram_h5(path)
    assert info.value.path.startswith(str(path))


def test_atomic_writes_get_normal_permissions_and_leave_no_temporary(tmp_path, radargram):
    import os
    import stat

    path = tmp_path / "r.h5"
    write_radargram_h5(path, radargram)
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask
    path.chmod(0o640)
    write_radargram_h5(path, radargram)
    assert stat.S_IMODE(path.stat().st_mode) == 0o640
    assert [p.name for p in tmp_path.iterdir()] == ["r.h5"]
