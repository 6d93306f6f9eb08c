"""Damaged input of every reader: truncated, bit-flipped, empty or misnamed files.

Every reader must either return a valid object or raise :class:`ALPSFormatError` naming the
file; no numpy, scipy, h5py or readgssi exception may escape.
"""

from __future__ import annotations

import tempfile
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from alps_app.errors import ALPSFormatError
from alps_app.io import read_gps, read_radargram, write_dzg, write_dzt
from alps_app.io.alps_layers import AlpsLayerFile, read_alps_layers, write_alps_layers
from alps_app.io.hdf5 import write_radargram_h5
from alps_app.io.matlab import write_mat_radargram

KML = (
    '<?xml version="1.0"?><kml xmlns="http://www.opengis.net/kml/2.2"><Placemark><LineString>'
    "<coordinates>-49.5,73.25,0 -49.4,73.3,0 -49.3,73.35,0</coordinates>"
    "</LineString></Placemark></kml>"
)


def _layers() -> AlpsLayerFile:
    return AlpsLayerFile(
        final_layers=np.array([[10, 11, 0, 12], [30, 31, 32, 33]]),
        latlon=np.column_stack([np.linspace(73, 74, 4), np.linspace(-50, -49, 4)]),
        vsp_p=np.array([[200, 400], [20, 20], [4, 4]]),
        co_p=np.array([[0.0, 1.0], [0.5, 0.0], [1.0, 0.0]]),
        filename_radargram="GPR.DZT",
    )


@pytest.fixture(scope="module")
def good_files(
    tmp_path_factory,
) -> dict[str, tuple[bytes, str, Callable]]:
    """Valid file content per format: (bytes, suffix, reader)."""
    from tests.io.conftest import make_radargram

    folder = tmp_path_factory.mktemp("good")
    rg = make_radargram(n_samples=32, n_traces=6)
    write_dzt(folder / "a.DZT", rg, gps=False)
    write_dzg(folder / "a.DZG", np.arange(6), rg.lat, rg.lon, rg.elevation, rg.trace_time)
    write_mat_radargram(folder / "a.mat", rg)
    write_radargram_h5(folder / "a.h5", rg)
    write_alps_layers(folder / "a_layers.mat", _layers())
    (folder / "a.kml").write_text(KML)
    return {
        "dzt": ((folder / "a.DZT").read_bytes(), ".DZT", read_radargram),
        "dzg": ((folder / "a.DZG").read_bytes(), ".DZG", read_gps),
        "kml": ((folder / "a.kml").read_bytes(), ".kml", read_gps),
        "mat": ((folder / "a.mat").read_bytes(), ".mat", read_radargram),
        "h5": ((folder / "a.h5").read_bytes(), ".h5", read_radargram),
        "layers": ((folder / "a_layers.mat").read_bytes(), ".mat", read_alps_layers),
    }


FORMATS = ["dzt", "dzg", "kml", "mat", "h5", "layers"]


def _read_or_format_error(content: bytes, suffix: str, reader: Callable) -> object | None:
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / f"damaged{suffix}"
        path.write_bytes(content)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                return reader(path)
        except ALPSFormatError as exc:
            assert exc.path.startswith(str(path))
            assert exc.reason
            return None


SETTINGS = settings(
    max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


@pytest.mark.parametrize("fmt", FORMATS)
def test_good_files_read(good_files, fmt):
    assert _read_or_format_error(*good_files[fmt]) is not None


@pytest.mark.parametrize("fmt", FORMATS)
@SETTINGS
@given(fraction=st.floats(0.0, 0.999))
def test_truncated_files(good_files, fmt, fraction):
    content, suffix, reader = good_files[fmt]
    _read_or_format_error(content[: int(fraction * len(content))], suffix, reader)


@pytest.mark.parametrize("fmt", FORMATS)
@SETTINGS
@given(data=st.data())
def test_flipped_bytes(good_files, fmt, data):
    content, suffix, reader = good_files[fmt]
    raw = bytearray(content)
    for pos in data.draw(st.lists(st.integers(0, len(raw) - 1), min_size=1, max_size=8)):
        raw[pos] ^= data.draw(st.integers(1, 255))
    _read_or_format_error(bytes(raw), suffix, reader)


@pytest.mark.parametrize("fmt", FORMATS)
def test_empty_files(good_files, fmt):
    _, suffix, reader = good_files[fmt]
    assert _read_or_format_error(b"", suffix, reader) is None


@pytest.mark.parametrize(
    ("fmt", "suffix"),
    [("dzt", ".mat"), ("dzg", ".kml"), ("kml", ".DZG")],
)
def test_content_under_the_wrong_extension(good_files, fmt, suffix):
    content, _, _ = good_files[fmt]
    reader = read_gps if suffix in (".kml", ".DZG") else read_radargram
    assert _read_or_format_error(content, suffix, reader) is None


@pytest.mark.parametrize(("fmt", "suffix"), [("mat", ".h5"), ("h5", ".DZT"), ("h5", ".mat")])
def test_signed_content_is_read_whatever_the_extension(good_files, fmt, suffix):
    """MATLAB and HDF5 files carry a signature: content decides, not the suffix."""
    content, good_suffix, reader = good_files[fmt]
    misnamed = _read_or_format_error(content, suffix, reader)
    original = _read_or_format_error(content, good_suffix, reader)
    assert misnamed is not None
    np.testing.assert_array_equal(misnamed.data, original.data)


@pytest.mark.parametrize("suffix", [".txt", ".sgy", ""])
def test_unknown_extension(good_files, suffix):
    content, _, _ = good_files["dzt"]
    assert _read_or_format_error(content, suffix, read_radargram) is None
    assert _read_or_format_error(content, suffix, read_gps) is None


def test_dzt_truncated_inside_a_scan_always_fails(good_files):
    content, suffix, reader = good_files["dzt"]
    scan_bytes = 33 * 2
    for cut in range(1024 + 1, len(content), 97):
        if (cut - 1024) % scan_bytes:
            assert _read_or_format_error(content[:cut], suffix, reader) is None


def test_missing_file():
    with pytest.raises(ALPSFormatError, match="no such file"):
        read_radargram("definitely-not-here.DZT")
