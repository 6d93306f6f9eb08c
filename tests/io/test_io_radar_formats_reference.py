"""Every real file of ``../shared/data/radar_formats`` against the reference values of its README.

The README table was filled with ImpDAR 1.2.1, an independent reader. It is parsed here, so a
file added to the folder with a README row is tested too. Two documented differences from
ImpDAR are checked explicitly instead of being hidden by a tolerance:

* gprMax: ImpDAR drops the rows before the direct wave (where the mean |trace| first reaches
  half its maximum); ALPS keeps the whole simulation, so its sample count is larger by exactly
  that many rows.
* positions: ImpDAR extrapolates GPS beyond the first and last fix; ALPS leaves such traces
  without a position. Where ALPS positions every trace the ranges must agree to 1e-6 degrees,
  otherwise the ALPS range must lie inside ImpDAR's.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from alps_app.errors import ALPSFormatError
from alps_app.io.formats import read_radargram_and_format
from tests.conftest import SHARED

FOLDER = SHARED / "data" / "radar_formats"
DEG_TOL = 1e-6


@dataclass(frozen=True)
class Reference:
    file: str
    n_lines: int
    n_samples: int
    n_traces: int
    dt_ns: float
    lat: tuple[float, float] | None
    lon: tuple[float, float] | None


def _range(cell: str) -> tuple[float, float] | None:
    cell = cell.strip()
    if cell in ("-", ""):
        return None
    lo, _, hi = cell.partition("..")
    return float(lo), float(hi or lo)


def _references() -> list[Reference]:
    readme = FOLDER / "README.md"
    if not readme.is_file():
        return []
    out = []
    for line in readme.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 6 or not cells[0].startswith("`"):
            continue
        size = re.search(r"(?:(\d+) lines, each )?(\d+) x (\d+)", cells[2])
        if size is None:
            continue
        out.append(
            Reference(
                file=re.findall(r"`([^`]+)`", cells[0])[0],
                n_lines=int(size.group(1) or 1),
                n_samples=int(size.group(2)),
                n_traces=int(size.group(3)),
                dt_ns=float(cells[3]),
                lat=_range(cells[4]),
                lon=_range(cells[5]),
            )
        )
    return out


REFERENCES = _references()


def _impdar_pretrigger_rows(data: np.ndarray) -> int:
    """Rows ImpDAR's gprMax loader drops: before mean |trace| first reaches half its maximum."""
    mean_trace = np.mean(np.abs(data.astype(float)), axis=1)
    return int(np.argmax(mean_trace > 0.5 * mean_trace.max()))


def _check_range(values: np.ndarray | None, ref: tuple[float, float] | None, what: str) -> None:
    if ref is None:
        assert values is None or not np.isfinite(values).any(), f"unexpected {what}"
        return
    assert values is not None and np.isfinite(values).any(), f"no {what}"
    lo, hi = float(np.nanmin(values)), float(np.nanmax(values))
    if np.isfinite(values).all():
        assert lo == pytest.approx(ref[0], abs=DEG_TOL) and hi == pytest.approx(ref[1], abs=DEG_TOL)
    else:
        assert ref[0] - DEG_TOL <= lo <= hi <= ref[1] + DEG_TOL, (what, lo, hi, ref)


@pytest.mark.shared
@pytest.mark.parametrize("ref", REFERENCES, ids=[r.file for r in REFERENCES])
def test_reference_values(shared_data, ref):
    for line in range(ref.n_lines):
        rg, fmt = read_radargram_and_format(FOLDER / ref.file, line=line)
        assert fmt.n_lines == ref.n_lines
        assert rg.n_traces == ref.n_traces
        if fmt.name == "gprMax":
            assert rg.n_samples - _impdar_pretrigger_rows(rg.data) == ref.n_samples
        else:
            assert rg.n_samples == ref.n_samples
        assert rg.sample_interval_ns == pytest.approx(ref.dt_ns, rel=1e-4)
        _check_range(rg.lat, ref.lat, "latitude")
        _check_range(rg.lon, ref.lon, "longitude")


def test_readme_table_parsed(shared_data):
    assert len(REFERENCES) >= 6
    bsi = next(r for r in REFERENCES if r.file == "test_bsi.h5")
    assert (bsi.n_lines, bsi.n_samples, bsi.n_traces, bsi.dt_ns) == (2, 2976, 10, 4.0)


SIDECARS = {".xyz", ".md"}
"""Files of the folder that are not radargrams (the projected pulseEKKO track, the README)."""


@pytest.mark.shared
def test_every_file_of_the_folder_reads(shared_data):
    files = sorted(p for p in FOLDER.iterdir() if p.suffix.lower() not in SIDECARS)
    assert files
    for path in files:
        rg, fmt = read_radargram_and_format(path)
        assert rg.n_traces > 0 and rg.n_samples > 0, path
        assert fmt.name, path
    for ref in REFERENCES:
        assert (FOLDER / ref.file).is_file()


@pytest.mark.shared
def test_projected_track_is_not_taken_as_a_radargram(shared_data):
    for path in FOLDER.glob("*.xyz"):
        with pytest.raises(ALPSFormatError, match="unsupported file type"):
            read_radargram_and_format(path)


def _file(name: str) -> Path:
    return FOLDER / name


@pytest.mark.shared
def test_mala_details(shared_data):
    rg, _ = read_radargram_and_format(_file("ten_col.rd3"))
    # 1000 / FREQUENCY (MHz) of the .rad; the antenna name's leading number is the frequency
    assert rg.sample_interval_ns == pytest.approx(1000.0 / 2426.187744)
    assert rg.frequency_mhz == 500.0 and rg.antenna == "500_shielded_egrip"
    # .cor fixes are at traces 7, 18 and 27 (1-based): traces 1-6 have no position
    assert np.isnan(rg.lat[:6]).all() and np.isfinite(rg.lat[6:]).all()
    assert rg.lat[6] == pytest.approx(75.63203000000, abs=1e-9)
    assert rg.lon[6] == pytest.approx(-35.98767333333, abs=1e-9)
    # interpolated a third of a fix step per trace towards the fix at trace 18
    step = (75.63203166667 - 75.63203000000) / 11
    assert rg.lat[9] == pytest.approx(75.63203 + 3 * step, abs=1e-9)
    assert rg.elevation[6] == pytest.approx(2663.65)
    assert rg.trace_time[6] == pytest.approx(1564160323.0)  # 2019-07-26 16:58:43 UTC
    raw = np.fromfile(_file("ten_col.rd3"), "<i2").reshape(10, 512).T
    np.testing.assert_array_equal(rg.data, raw)


@pytest.mark.shared
def test_bsi_details(shared_data):
    rg, fmt = read_radargram_and_format(_file("test_bsi.h5"), line=1)
    assert fmt.n_lines == 2 and rg.header["line"] == "line_1"
    # relativeInitialX = -5.96e-7 s at 4 ns per sample: the trigger is row 149
    assert rg.time_zero_sample == pytest.approx(149.0, abs=1e-3)
    # 6043.62815 N, 13850.60893 W (NMEA ddmm.mmmm) of location_0
    assert rg.lat[0] == pytest.approx(60 + 43.62815 / 60, abs=1e-9)
    assert rg.lon[0] == pytest.approx(-(138 + 50.60893 / 60), abs=1e-9)
    assert rg.elevation[0] == pytest.approx(1323.9)
    # 7/14/2018 (group comment) 22:24:48.6 UTC
    assert rg.trace_time[0] == pytest.approx(1531607088.6)
    with pytest.raises(Exception, match="line 2 not in the file") as info:
        read_radargram_and_format(_file("test_bsi.h5"), line=2)
    assert type(info.value).__name__ == "ALPSParameterError"


@pytest.mark.shared
def test_cresis_details(shared_data):
    rg, fmt = read_radargram_and_format(_file("zeros_mcords_mat.mat"))
    assert fmt.name == "CReSIS echogram"
    assert rg.sample_interval_ns == pytest.approx(1 / 19.0)  # Time steps of 5.26315789e-11 s
    np.testing.assert_allclose(rg.lon, np.arange(41) * 1.025)
    np.testing.assert_allclose(rg.elevation, 1000 + 25 * np.arange(41))
    assert rg.header["surface_row"] is None  # Surface is all NaN in this file


@pytest.mark.shared
def test_pulseekko_details(shared_data):
    rg, _ = read_radargram_and_format(_file("XLINE00.HD"))
    assert rg.frequency_mhz == 50.0
    assert rg.time_zero_sample == pytest.approx(2.18)  # TIMEZERO AT POINT = 3.18 (1-based)
    # positions 0..1060 ft in 2 ft steps
    assert rg.distance[-1] == pytest.approx(1060 * 0.3048)
    assert np.diff(rg.distance) == pytest.approx(np.full(530, 2 * 0.3048))
    raw = np.fromfile(_file("XLINE00.DT1"), np.uint8).reshape(531, 128 + 3000)
    np.testing.assert_array_equal(rg.data[:, 5], raw[5, 128:].view("<i2"))


@pytest.mark.shared
def test_impdar_details(shared_data):
    rg, fmt = read_radargram_and_format(_file("small_data.mat"))
    assert fmt.name == "ImpDAR"
    # travel_time starts at 0.00322266 us = 11 samples of 0.29297 ns after time zero
    assert rg.time_zero_sample == pytest.approx(-11.0, abs=1e-3)
    assert rg.elevation[0] == pytest.approx(2864.08220721)


@pytest.mark.shared
def test_gprmax_component_choice(shared_data):
    ez, fmt = read_radargram_and_format(_file("rectangle_gprMax_Bscan.h5"))
    ex, _ = read_radargram_and_format(_file("rectangle_gprMax_Bscan.h5"), component="Ex")
    assert ez.header["component"] == "Ez" and ex.header["component"] == "Ex"
    assert ez.n_samples == 1697  # the Iterations attribute
    assert not np.array_equal(ez.data, ex.data)
    with pytest.raises(Exception, match="component 'Qz' not recorded") as info:
        read_radargram_and_format(_file("rectangle_gprMax_Bscan.h5"), component="Qz")
    assert type(info.value).__name__ == "ALPSParameterError"
