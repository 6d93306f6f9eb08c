"""Readers of other systems' formats on files written in their layouts (radar_format_files.py),
SEG-Y export, ImpDAR picks as layers, and the "not a format ALPS reads" message."""

from __future__ import annotations

import csv
import json

import h5py
import numpy as np
import pytest
import scipy.io
import segyio

import alps_app.cli as cli
from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io import read_radargram, write_radargram
from alps_app.io.formats import read_radargram_and_format
from alps_app.io.radargram import Radargram
from alps_app.picking.layer_sources import read_layer_source
from tests.io import radar_format_files as files
from tests.io.radar_format_files import IMPDAR_PICK_ROWS, N_SAMPLES, N_TRACES, amplitudes


@pytest.fixture
def run(capsys):
    def _run(*argv: str) -> tuple[int, str, str]:
        code = cli.main([str(a) for a in argv])
        out, err = capsys.readouterr()
        return code, out, err

    return _run


# --- MALA ------------------------------------------------------------------------------------
@pytest.mark.parametrize("suffix", [".rd3", ".rd7"])
def test_mala_reads_any_member_of_the_profile(tmp_path, suffix):
    data = files.write_mala(tmp_path, suffix)
    for path in (data, tmp_path / "prof.rad", tmp_path / "prof.cor"):
        rg = read_radargram(path)
        np.testing.assert_array_equal(rg.data, amplitudes())
        assert rg.sample_interval_ns == pytest.approx(2.0)  # 1000 / 500 MHz
        assert rg.frequency_mhz == 250.0 and rg.scans_per_s == pytest.approx(2.0)
    # fixes at traces 2 and 6 (1-based); linear in between, none outside
    assert np.isnan(rg.lat[[0, 6]]).all()
    np.testing.assert_allclose(rg.lat[1:6], 70 + 0.0001 * np.arange(5))
    np.testing.assert_allclose(rg.lon[1:6], -40 - 0.0002 * np.arange(5))
    np.testing.assert_allclose(np.diff(rg.trace_time[1:6]), 1.0)


def test_mala_without_gps_has_no_positions(tmp_path):
    rg = read_radargram(files.write_mala(tmp_path, cor=False))
    assert rg.lat is None and not rg.has_gps


def test_mala_truncated_trace_file_is_named(tmp_path):
    data = files.write_mala(tmp_path)
    data.write_bytes(data.read_bytes()[:-3])
    with pytest.raises(ALPSFormatError, match="not a whole number") as info:
        read_radargram(data)
    assert info.value.path == str(data)


# --- pulseEKKO -------------------------------------------------------------------------------
def test_pulseekko_with_gps(tmp_path):
    rg = read_radargram(files.write_pulseekko(tmp_path))
    np.testing.assert_array_equal(rg.data, amplitudes())
    assert rg.sample_interval_ns == pytest.approx(100.0 / N_SAMPLES)
    assert rg.time_zero_sample == 4.0  # TIMEZERO AT POINT = 5, 1-based
    np.testing.assert_allclose(rg.distance, 0.5 * np.arange(N_TRACES))
    # fixes at traces 2 and 4 (1-based), 45.5 N 73.25 W -> 45.501 N 73.253 W
    assert np.isnan(rg.lat[[0, 4, 5, 6]]).all()
    np.testing.assert_allclose(rg.lat[1:4], [45.5, 45.5005, 45.501], atol=2e-7)
    np.testing.assert_allclose(rg.lon[1:4], [-73.25, -73.2515, -73.253], atol=2e-7)
    # 2021-03-04 plus the GPS time of day 12:00:00
    assert rg.trace_time[1] == pytest.approx(1614859200.0)


def test_pulseekko_needs_both_files(tmp_path):
    files.write_pulseekko(tmp_path).unlink()
    with pytest.raises(ALPSFormatError, match=r"both its \.HD and \.DT1"):
        read_radargram(tmp_path / "line.HD")


# --- BSI ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("new_names", [False, True])
def test_bsi_lines_and_a_line_without_positions(tmp_path, new_names):
    path = files.write_bsi(tmp_path / "survey.h5", new_names=new_names)
    rg, fmt = read_radargram_and_format(path)
    assert fmt.n_lines == 2
    assert rg.sample_interval_ns == pytest.approx(4.0)
    assert rg.time_zero_sample == pytest.approx(10.0)  # 40 ns before the trigger
    np.testing.assert_allclose(rg.lat, 60 + (43.5 + 0.001 * np.arange(3)) / 60)
    np.testing.assert_allclose(rg.lon, -(138 + (43.5 + 0.001 * np.arange(3)) / 60))
    assert rg.trace_time[0] == pytest.approx(1531607088.6)  # 2018-07-14 22:24:48.6 UTC
    second = read_radargram(path, line=1)
    assert not second.has_gps and np.isnan(second.lat).all()
    np.testing.assert_array_equal(second.data, amplitudes(N_SAMPLES, 3))
    with pytest.raises(ALPSParameterError, match="channel 1 not recorded"):
        read_radargram(path, channel=1)


# --- CReSIS -------------------------------------------------------------------------------------
def _check_cresis(rg: Radargram) -> None:
    np.testing.assert_array_equal(rg.data, amplitudes())
    assert rg.sample_interval_ns == pytest.approx(0.1)
    assert rg.time_zero_sample == pytest.approx(10.0)  # Time starts 1 ns before zero
    np.testing.assert_allclose(rg.lat, np.linspace(-75, -75.01, N_TRACES))
    np.testing.assert_allclose(rg.elevation, np.linspace(3000, 3006, N_TRACES))
    assert rg.trace_time[3] == 1.5e9 + 3


@pytest.mark.parametrize("version", ["v5", "v7.3"])
def test_cresis_mat_both_versions_and_surface(tmp_path, version):
    path = tmp_path / "Data_20181010_01_001.mat"
    if version == "v5":
        scipy.io.savemat(path, files.cresis_variables())
    else:
        files.write_mat73(path, files.cresis_variables())
    rg, fmt = read_radargram_and_format(path)
    assert fmt.name == "CReSIS echogram"
    _check_cresis(rg)
    # surface at 2 ns two-way time, 3 ns after the first sample: row 30; NaN -> None
    assert rg.header["surface_row"][:-1] == pytest.approx([30.0] * (N_TRACES - 1))
    assert rg.header["surface_row"][-1] is None


def test_cresis_netcdf_form(tmp_path):
    path = tmp_path / "echogram.nc"
    v = files.cresis_variables()
    with h5py.File(path, "w") as f:
        f["amplitude"] = v["Data"].T  # traces x samples, as netCDF writers often store it
        f["fasttime"] = v["Time"].ravel() * 1e6
        f["lat"], f["lon"], f["time"] = v["Latitude"], v["Longitude"], v["GPS_time"]
    rg, fmt = read_radargram_and_format(path)
    assert fmt.name == "CReSIS echogram"
    np.testing.assert_array_equal(rg.data, amplitudes())
    assert rg.sample_interval_ns == pytest.approx(0.1)


def test_cresis_non_uniform_time_is_an_error(tmp_path):
    v = files.cresis_variables()
    v["Time"][5] += 0.05e-9
    scipy.io.savemat(tmp_path / "bad.mat", v)
    with pytest.raises(ALPSFormatError, match="not uniform"):
        read_radargram(tmp_path / "bad.mat")


# --- gprMax -------------------------------------------------------------------------------------
def test_gprmax_receivers_are_lines_and_components_chosen(tmp_path):
    path = files.write_gprmax(tmp_path / "model_merged.out")  # gprMax's suffix: content decides
    rg, fmt = read_radargram_and_format(path, line=1)
    assert fmt.n_lines == 2 and rg.header["receiver"] == "rx2"
    np.testing.assert_array_equal(rg.data, 2 * amplitudes())
    assert rg.sample_interval_ns == pytest.approx(0.002)
    hy = read_radargram(path, component="Hy")
    np.testing.assert_array_equal(hy.data, -amplitudes())
    with pytest.raises(ALPSParameterError, match="receiver 2 not in the file"):
        read_radargram(path, line=2)


# --- SEG-Y --------------------------------------------------------------------------------------
def _positioned() -> Radargram:
    lat = np.linspace(-89.9, -89.8, N_TRACES)
    lat[2] = np.nan  # a trace without a fix
    return Radargram(
        data=amplitudes() * 0.25,
        sample_interval_ns=0.41217,
        lat=lat,
        lon=np.linspace(139.9, 140.0, N_TRACES),
        elevation=np.linspace(2800.0, 2801.2, N_TRACES),
        trace_time=1_600_000_000.0 + 2 * np.arange(N_TRACES),
    )


def test_segy_export_headers_and_round_trip(tmp_path):
    rg = _positioned()
    path = tmp_path / "processed.sgy"
    write_radargram(path, rg)
    with segyio.open(path, ignore_geometry=True) as f:  # the headers, read without ALPS
        assert f.bin[segyio.BinField.Interval] == 412  # picoseconds
        assert f.bin[segyio.BinField.Format] == 5
        h = f.header[0]
        assert h[segyio.TraceField.CoordinateUnits] == 2  # seconds of arc
        assert h[segyio.TraceField.SourceGroupScalar] == -1000
        assert h[segyio.TraceField.SourceX] == round(139.9 * 3600 * 1000)
        assert h[segyio.TraceField.SourceY] == round(-89.9 * 3600 * 1000)
        assert f.header[2][segyio.TraceField.CoordinateUnits] == 0
        np.testing.assert_array_equal(f.trace[3], rg.data[:, 3])
    back, fmt = read_radargram_and_format(path)
    assert fmt.name == "SEG-Y"
    np.testing.assert_array_equal(back.data, rg.data)
    assert back.sample_interval_ns == pytest.approx(0.41217, rel=1e-9)  # textual header
    ok = np.isfinite(rg.lat)
    np.testing.assert_allclose(back.lat[ok], rg.lat[ok], atol=3e-7)  # 1/1000 arc second
    np.testing.assert_allclose(back.lon[ok], rg.lon[ok], atol=3e-7)
    assert np.isnan(back.lat[2]) and np.isnan(back.lon[2])
    np.testing.assert_allclose(back.elevation[ok], rg.elevation[ok], atol=0.005)
    np.testing.assert_allclose(back.trace_time, rg.trace_time)


def test_segy_of_another_program_in_microseconds(tmp_path):
    spec = segyio.spec()
    spec.format, spec.samples, spec.tracecount = 1, np.arange(N_SAMPLES), 3
    path = tmp_path / "other.segy"
    with segyio.create(path, spec) as f:
        f.bin.update({segyio.BinField.Interval: 4})
        for j in range(3):
            f.header[j] = {segyio.TraceField.TRACE_SAMPLE_INTERVAL: 4}
            f.trace[j] = amplitudes(N_SAMPLES, 3)[:, j].astype(np.float32)
    rg = read_radargram(path)
    assert rg.sample_interval_ns == 4000.0  # 4 us, the standard's unit
    np.testing.assert_array_equal(rg.data, amplitudes(N_SAMPLES, 3))


# --- ImpDAR -------------------------------------------------------------------------------------
def test_impdar_file_and_its_picks_as_layers(tmp_path):
    path = files.write_impdar(tmp_path / "line_proc.mat")
    rg = read_radargram(path)
    np.testing.assert_array_equal(rg.data, amplitudes())
    assert rg.sample_interval_ns == pytest.approx(0.5)
    layers = read_layer_source(path)
    assert [layer.name for layer in layers] == ["ImpDAR pick 3", "ImpDAR pick 8"]
    for layer, rows in zip(layers, IMPDAR_PICK_ROWS):
        expected = np.where(np.isnan(rows), -1, rows).astype(int)
        np.testing.assert_array_equal(layer.picks, expected)
    # attached to a DZT-like radargram whose row 0 is sample 1 of the trace: re-based
    shifted = Radargram(np.zeros((N_SAMPLES, N_TRACES)), 0.5, first_sample=1)
    layers = read_layer_source(path, shifted)
    assert layers[1].picks[0] == IMPDAR_PICK_ROWS[0, 0] - 1


def test_impdar_without_picks_says_so(tmp_path):
    path = files.write_impdar(tmp_path / "raw.mat", picks=False)
    with pytest.raises(ALPSFormatError, match="holds no picks"):
        read_layer_source(path)


def test_export_impdar_picks_as_csv(run, tmp_path):
    path = files.write_impdar(tmp_path / "line.mat")
    code, out, err = run("export", path, "--out", tmp_path / "picks.csv")
    assert code == 0, err
    with open(tmp_path / "picks.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == np.isfinite(IMPDAR_PICK_ROWS).sum()
    first = rows[0]
    assert first["name"] == "ImpDAR pick 3" and int(first["sample"]) == 5
    assert float(first["twtt_ns"]) == pytest.approx(5 * 0.5)  # travel_time starts at 0
    assert float(first["lat"]) == pytest.approx(-89.9)


# --- the CLI on every format -------------------------------------------------------------------
def test_info_json_format_lines_and_line_option(run, tmp_path):
    path = files.write_bsi(tmp_path / "survey.h5")
    code, out, _ = run("info", path, "--json", "--line", "1")
    assert code == 0
    info = json.loads(out)
    assert (info["format"], info["n_lines"], info["gps_fraction"]) == ("BSI IceRadar", 2, 0.0)
    code, out, err = run("info", path, "--line", "5")
    assert code == 1 and "line 5 not in the file" in err and len(err.splitlines()) == 1


@pytest.mark.parametrize("out_suffix", [".h5", ".mat", ".sgy"])
def test_convert_from_every_format(run, tmp_path, out_suffix):
    sources = [
        files.write_mala(tmp_path),
        files.write_pulseekko(tmp_path),
        files.write_bsi(tmp_path / "b.h5"),
        files.write_impdar(tmp_path / "i.mat"),
        files.write_gprmax(tmp_path / "g.h5"),
    ]
    scipy.io.savemat(tmp_path / "c.mat", files.cresis_variables())
    sources.append(tmp_path / "c.mat")
    for source in sources:
        rg = read_radargram(source)
        out = tmp_path / f"out_{source.stem}{out_suffix}"
        code, _, err = run("convert", source, out)
        assert code == 0, err
        back = read_radargram(out)
        np.testing.assert_array_equal(back.data, rg.data)
        assert back.sample_interval_ns == pytest.approx(rg.sample_interval_ns, rel=1e-6)


# --- files ALPS does not read -------------------------------------------------------------------
def test_foreign_hdf5_is_not_called_damaged(run, tmp_path):
    path = tmp_path / "model.h5"
    with h5py.File(path, "w") as f:
        f["temperature"] = np.zeros(4)
        f.create_group("mesh")
    code, out, err = run("info", path)
    assert code == 1 and out == ""
    line = err.strip()
    assert len(err.strip().splitlines()) == 1
    assert "not a format ALPS reads" in line and "mesh, temperature" in line
    assert "damaged" not in line


def test_foreign_mat_lists_its_variables(tmp_path):
    path = tmp_path / "settings.mat"
    scipy.io.savemat(path, {"cfg": {"gain": 3.0}, "note": "x", "v": np.arange(3)})
    with pytest.raises(ALPSFormatError, match="not a format ALPS reads") as info:
        read_radargram(path)
    assert "cfg" in info.value.reason and "v" in info.value.reason


@pytest.mark.shared
def test_impdar_info_has_no_traceback(run, shared_data):
    code, out, err = run("info", shared_data / "radar_formats" / "small_data.mat")
    assert code == 0 and err == ""
    assert "lat -89.779454..-89.766580, lon 139.951049..139.995291" in out


def test_cresis_surface_is_the_surface_pick(tmp_path):
    from alps_app.picking.layers import RadargramRef
    from alps_app.processing.surface import detect_surface_rows

    path = tmp_path / "echogram.mat"
    scipy.io.savemat(path, files.cresis_variables())
    rg = read_radargram(path)
    rows = detect_surface_rows(rg)
    assert rows[:-1] == pytest.approx([30.0] * (N_TRACES - 1))  # 2 ns at 0.1 ns from -1 ns
    assert np.isfinite(rows[-1])  # not recorded there: detected
    assert RadargramRef.from_radargram(rg).surface_rows()[0] == pytest.approx(30.0)
    processed = rg.with_step("crop", rg.data[5:])
    assert detect_surface_rows(processed)[0] != pytest.approx(30.0)  # rows moved: not used


def test_mala_cor_in_nmea_degrees_and_with_a_bad_line(tmp_path):
    path = files.write_mala(tmp_path)
    (tmp_path / "prof.cor").write_text(
        "2\t2020-01-02\t10:00:00\t7000.000000\tN\t4000.000000\tW\t100.0\tM\t1.0\n"
        "garbage line\n"
        "6\t2020-01-02\t10:00:04\t7000.024000\tN\t4000.048000\tW\t104.0\tM\t1.0\n"
    )
    rg = read_radargram(path)
    np.testing.assert_allclose(rg.lat[1:6], 70 + 0.0001 * np.arange(5))  # 0.024' = 0.0004 deg
    np.testing.assert_allclose(rg.lon[1:6], -40 - 0.0002 * np.arange(5))
    assert "1 line(s)" in rg.header["cor_note"]


def test_a_session_given_as_radargram_says_what_it_is(tmp_path):
    from alps_app.picking.layers import LayerSet
    from alps_app.picking.session import save_session

    rg = read_radargram(files.write_mala(tmp_path))
    save_session(tmp_path / "prof_layers.h5", LayerSet(radargram=rg))
    with pytest.raises(ALPSFormatError, match="an ALPS picking session, not a radargram"):
        read_radargram(tmp_path / "prof_layers.h5")
