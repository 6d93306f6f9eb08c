"""Damaged files of every reader of other systems' formats: typed errors only, never a hang.

Each case starts from a valid profile written in the system's layout (radar_format_files.py),
damages one of its files (truncation, flipped bytes, or a header field set out of range) and
reads it. The reader must return a valid :class:`Radargram` or raise
:class:`ALPSFormatError` / :class:`ALPSParameterError` with a message; any other exception
fails. The cases are fixed (seeded), so a red run reproduces exactly. HDF5 files get fewer
cases: each read of a foreign HDF5 file first walks it in a child process, which bounds the
time a damaged file can take (alps_app.checked_hdf5).
"""

from __future__ import annotations

import re
import struct
import warnings
from collections.abc import Callable
from pathlib import Path

import h5py
import numpy as np
import pytest
import scipy.io
import segyio

from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io import read_radargram
from alps_app.io.radargram import Radargram
from tests.io import radar_format_files as files

SEED = 20261216


def _write_segy(folder: Path) -> Path:
    from alps_app.io.segy import write_segy

    rg = Radargram(
        files.amplitudes(),
        0.5,
        lat=np.linspace(70, 70.01, files.N_TRACES),
        lon=np.linspace(-40, -40.01, files.N_TRACES),
    )
    write_segy(folder / "line.sgy", rg)
    return folder / "line.sgy"


def _write_cresis_v5(folder: Path) -> Path:
    scipy.io.savemat(folder / "echogram.mat", files.cresis_variables())
    return folder / "echogram.mat"


PROFILES: dict[str, tuple[Callable[[Path], Path], tuple[str, ...]]] = {
    # name: (writer returning the file to read, the files of the profile to damage)
    "mala": (lambda d: files.write_mala(d), ("prof.rd3", "prof.rad", "prof.cor")),
    "pulseekko": (lambda d: files.write_pulseekko(d), ("line.DT1", "line.HD", "line.GPS")),
    "segy": (_write_segy, ("line.sgy",)),
    "impdar": (lambda d: files.write_impdar(d / "imp.mat"), ("imp.mat",)),
    "cresis_v5": (_write_cresis_v5, ("echogram.mat",)),
    "cresis_v73": (
        lambda d: files.write_mat73(d / "echogram73.mat", files.cresis_variables()),
        ("echogram73.mat",),
    ),
    "bsi": (lambda d: files.write_bsi(d / "survey.h5"), ("survey.h5",)),
    "gprmax": (lambda d: files.write_gprmax(d / "model.h5"), ("model.h5",)),
}
HDF5_PROFILES = {"cresis_v73", "bsi", "gprmax"}


def _read_typed(path: Path, **kwargs) -> Radargram | None:
    """Read ``path``: a Radargram, or None after a typed error that says something."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            rg = read_radargram(path, **kwargs)
    except ALPSFormatError as exc:
        assert exc.reason and str(path.parent) in exc.path
        return None
    except ALPSParameterError as exc:
        assert str(exc)
        return None
    assert isinstance(rg, Radargram) and rg.data.dtype == np.float32
    assert np.isfinite(rg.data).all() and rg.sample_interval_ns > 0
    return rg


def _cases(name: str) -> list[tuple[str, str, float]]:
    """(file, kind, parameter) for truncation and byte flips, fewer for HDF5 files."""
    _, targets = PROFILES[name]
    n_cut, n_flip = (4, 5) if name in HDF5_PROFILES else (8, 16)
    cases = []
    for target in targets:
        cases += [(target, "cut", f) for f in np.linspace(0.0, 0.97, n_cut)]
        cases += [(target, "flip", float(k)) for k in range(n_flip)]
    return cases


@pytest.mark.parametrize("name", list(PROFILES))
def test_valid_profiles_read(tmp_path, name):
    writer, _ = PROFILES[name]
    assert _read_typed(writer(tmp_path)) is not None


@pytest.mark.parametrize("name", list(PROFILES))
def test_truncated_and_flipped(tmp_path, name):
    writer, _ = PROFILES[name]
    rng = np.random.default_rng([SEED, len(name)])
    for i, (target, kind, value) in enumerate(_cases(name)):
        folder = tmp_path / f"case{i}"
        folder.mkdir()
        path = writer(folder)
        damaged = folder / target
        raw = bytearray(damaged.read_bytes())
        if kind == "cut":
            raw = raw[: int(value * len(raw))]
        else:
            for pos in rng.integers(0, len(raw), size=rng.integers(1, 9)):
                raw[pos] ^= int(rng.integers(1, 256))
        damaged.write_bytes(bytes(raw))
        _read_typed(path)


def _edit_text(path: Path, key: str, value: str) -> None:
    text = path.read_text(encoding="latin-1")
    new, n = re.subn(rf"^({re.escape(key)}\s*[:=]).*$", rf"\g<1> {value}", text, flags=re.M)
    assert n == 1, key
    path.write_text(new, encoding="latin-1")


TEXT_FIELDS = [
    ("mala", "prof.rad", "SAMPLES", ["0", "0.5", "-3", "99999999", "1e400", "x", "23", "25"]),
    ("mala", "prof.rad", "FREQUENCY", ["0", "-500", "nan", "inf", "1e300"]),
    ("pulseekko", "line.HD", "NUMBER OF PTS/TRC", ["0", "-1", "4000000000", "x", "23"]),
    ("pulseekko", "line.HD", "TOTAL TIME WINDOW", ["0", "-100", "nan", "1e400"]),
    ("pulseekko", "line.HD", "TIMEZERO AT POINT", ["-1e12", "nan", "1e300"]),
    ("pulseekko", "line.HD", "NUMBER OF TRACES", ["0", "-5", "1000000"]),
]


@pytest.mark.parametrize(
    ("name", "target", "key", "values"), TEXT_FIELDS, ids=[f"{r[0]}-{r[2]}" for r in TEXT_FIELDS]
)
def test_text_header_fields_out_of_range(tmp_path, name, target, key, values):
    writer, _ = PROFILES[name]
    for i, value in enumerate(values):
        folder = tmp_path / f"v{i}"
        folder.mkdir()
        path = writer(folder)
        _edit_text(folder / target, key, value)
        _read_typed(path)


def test_mala_cor_fields_out_of_range(tmp_path):
    for i, line in enumerate(
        [
            "2 2020-01-02 10:00:00 95.0 N 40.0 W 1 M 1",
            "2 2020-13-45 10:00:00 70 N 40 W 1 M 1",
            "x y",
            "2 2020-01-02 10:00:00 70.0 Q 40.0 W 1 M 1",
            "-9 2020-01-02 10:00:00 70 N 40 W",
        ]
    ):
        folder = tmp_path / f"v{i}"
        folder.mkdir()
        path = files.write_mala(folder)
        (folder / "prof.cor").write_text(line + "\n")
        _read_typed(path)


@pytest.mark.parametrize(
    "change",
    [
        {"dt": np.array([[-1e-9]])},
        {"dt": np.array([[np.nan]])},
        {"snum": np.array([[5]])},
        {"lat": np.full((1, files.N_TRACES), 500.0)},
        {"data": np.full((files.N_SAMPLES, files.N_TRACES), np.inf)},
        {"travel_time": np.full((files.N_SAMPLES, 1), np.nan)},
    ],
    ids=["dt<0", "dt-nan", "snum", "lat", "data-inf", "travel-nan"],
)
def test_impdar_fields_out_of_range(tmp_path, change):
    variables = files.impdar_variables()
    variables.update(change)
    scipy.io.savemat(tmp_path / "imp.mat", variables)
    _read_typed(tmp_path / "imp.mat")


@pytest.mark.parametrize(
    "change",
    [
        {"Time": np.full((files.N_SAMPLES, 1), np.nan)},
        {"Time": np.zeros((files.N_SAMPLES, 1))},
        {"Time": np.arange(3.0)[:, None]},
        {"Latitude": np.zeros((1, 3))},
        {"Data": np.zeros((0, 0))},
    ],
    ids=["time-nan", "time-flat", "time-short", "lat-short", "data-empty"],
)
def test_cresis_fields_out_of_range(tmp_path, change):
    variables = files.cresis_variables()
    variables.update(change)
    scipy.io.savemat(tmp_path / "echogram.mat", variables)
    _read_typed(tmp_path / "echogram.mat")


@pytest.mark.parametrize("rate", ["0", "-250000000.0", "nan", "", "1e400"])
def test_bsi_sample_rate_out_of_range(tmp_path, rate):
    path = files.write_bsi(tmp_path / "survey.h5")
    with h5py.File(path, "r+") as f:
        for name in ("line_0", "line_1"):
            for m in range(3):
                attrs = f[f"{name}/location_{m}/datacapture_0/echogram_0"].attrs
                xml = attrs["Digitizer-MetaData_xml"]
                xml = xml.decode() if isinstance(xml, bytes) else xml
                xml = re.sub(r"250000000\.0", rate, xml)
                attrs["Digitizer-MetaData_xml"] = re.sub(r"-4\.0E-8", "1e999", xml)
    _read_typed(path)


@pytest.mark.parametrize("dt", [0.0, -1e-12, np.nan, 5.0])
def test_gprmax_time_step_out_of_range(tmp_path, dt):
    path = files.write_gprmax(tmp_path / "model.h5")
    with h5py.File(path, "r+") as f:
        f.attrs["dt"] = dt
        f["rxs/rx1/Ex"] = np.zeros((2, 2, 2))
    _read_typed(path)
    _read_typed(path, component="Ex")


@pytest.mark.parametrize(
    ("field", "value"),
    [
        (segyio.BinField.Samples, 0),
        (segyio.BinField.Samples, 65535),
        (segyio.BinField.Interval, 0),
        (segyio.BinField.Format, 99),
        (segyio.BinField.Format, 3),
    ],
    ids=["samples0", "samples-max", "interval0", "format99", "format-int16"],
)
def test_segy_binary_header_out_of_range(tmp_path, field, value):
    path = _write_segy(tmp_path)
    with segyio.open(path, "r+", ignore_geometry=True) as f:
        f.bin.update({field: value})
        if field == segyio.BinField.Interval:
            f.text[0] = b" " * 3200  # no exact interval in the textual header either
            for j in range(f.tracecount):
                f.header[j] = {segyio.TraceField.TRACE_SAMPLE_INTERVAL: 0}
    _read_typed(path)


def test_segy_trace_coordinates_out_of_range(tmp_path):
    path = _write_segy(tmp_path)
    with segyio.open(path, "r+", ignore_geometry=True) as f:
        f.header[1] = {segyio.TraceField.SourceY: 2**31 - 1, segyio.TraceField.YearDataRecorded: 9}
        f.header[2] = {segyio.TraceField.SourceGroupScalar: 0, segyio.TraceField.DayOfYear: 999}
    rg = _read_typed(path)
    assert rg is not None and np.isnan(rg.lat[1]) and np.isfinite(rg.lat[0])


def test_unknown_mat_data_type_is_damage_not_a_crash(tmp_path):
    """A flipped type byte that made scipy crash the process (found by the cases above)."""
    path = files.write_impdar(tmp_path / "imp.mat")
    raw = bytearray(path.read_bytes())
    name = raw.index(b"long")  # the variable 'long': name sub-element, then its miDOUBLE data
    tag = name + 4
    assert raw[tag : tag + 8] == struct.pack("<II", 9, 8 * files.N_TRACES)
    raw[tag] = 145
    path.write_bytes(bytes(raw))
    with pytest.raises(ALPSFormatError, match="damaged MATLAB file.*unknown data type 145"):
        read_radargram(path)
