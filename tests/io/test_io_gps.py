"""DZG and KML GPS records, their mapping to traces, and the sidecar fallback order."""

from __future__ import annotations

from functools import reduce

import numpy as np
import pytest

from alps_app.errors import ALPSFormatError
from alps_app.io import read_gps
from alps_app.io.dzg import read_dzg, write_dzg
from alps_app.io.dzt import read_dzt, write_dzt
from alps_app.io.gps_track import interpolate_to_traces, make_track, spread_over_traces
from alps_app.io.kml import read_kml_track
from alps_app.io.radargram import haversine_m


def _xor(body: str) -> str:
    return f"{reduce(lambda a, b: a ^ b, body.encode(), 0):02X}"


def _gga(body: str, *, checksum: bool = True) -> str:
    return f"${body}*{_xor(body)}" if checksum else f"${body}"


def test_written_dzg_has_valid_checksums_and_round_trips(tmp_path):
    scans = np.array([0, 10, 20])
    lat = np.array([73.5, -12.25, 0.000001])
    lon = np.array([-49.75, 170.123456, -0.5])
    elev = np.array([2400.5, np.nan, -3.0])
    times = 1_497_000_000.0 + np.array([0.0, 1.25, 2.5])
    path = tmp_path / "a.DZG"
    write_dzg(path, scans, lat, lon, elev, times)
    lines = path.read_text().split()
    for line in lines:
        if "*" in line:
            body, _, given = line[1:].partition("*")
            assert given == _xor(body)
    assert sum(line.startswith("$GSSIS") for line in lines) == 3
    track = read_dzg(path)
    np.testing.assert_array_equal(track.index, scans)
    np.testing.assert_allclose(track.lat, lat, atol=1e-8)
    np.testing.assert_allclose(track.lon, lon, atol=1e-8)
    np.testing.assert_allclose(track.elevation, elev, atol=1e-3)
    assert track.has_date
    np.testing.assert_allclose(track.time, times, atol=0.011)


def _tolerant_record() -> str:
    good = "GPGGA,120000.00,7330.0000,N,04945.0000,W,1,08,1.0,2400.0,M,0.0,M,,"
    no_alt = "GPGGA,120001.00,7330.0600,N,04945.0000,W,0,00,,,M,,M,,"
    bad = "GPGGA,120002.00,1111.0000,N,01111.0000,W,1,08,1.0,2400.0,M,0.0,M,,"
    no_fix = "GPGGA,120003.00,,,,,0,00,,,M,,M,,"
    rmc_only = "GPRMC,120004.00,A,7330.1200,N,04945.0000,W,0.0,0.0,140617,,,A"
    text = "\n".join(
        [
            "$GSSIS,0,-1",
            _gga(good),
            "$GSSIS,8,-1",
            _gga(no_alt),
            "$GSSIS,16,-1",
            f"${bad}*00",
            "$GSSIS,24,-1",
            _gga(no_fix),
            "$GSSIS,32,-1",
            _gga(rmc_only),
            "$GSSIS,40,-1",
            "$GPGGA,120005.00,7330.18",
        ]
    )
    return text


def test_tolerant_parsing(tmp_path):
    path = tmp_path / "a.DZG"
    path.write_text(_tolerant_record())
    track = read_dzg(path)
    np.testing.assert_array_equal(track.index, [0, 8, 32])
    np.testing.assert_allclose(track.lat, [73.5, 73.501, 73.502])
    np.testing.assert_allclose(track.lon, -49.75)
    assert track.elevation[0] == 2400.0 and np.isnan(track.elevation[1:]).all()
    # the RMC date (14 June 2017) dates every fix of the file
    assert track.has_date
    assert track.time[0] == pytest.approx(1_497_441_600.0)


@pytest.mark.parametrize("chunk", [7, 61, 256])
@pytest.mark.parametrize("newline", ["\n", "\r\n", "\r"])
def test_reading_in_pieces_gives_the_whole_file_result(tmp_path, monkeypatch, chunk, newline):
    # a long record is read in pieces; a piece boundary inside a line, a CR LF pair or a
    # block changes nothing, whatever the line ends
    path = tmp_path / "a.DZG"
    path.write_bytes(("  " + _tolerant_record() + " \n").replace("\n", newline).encode())
    whole = read_dzg(path)
    monkeypatch.setattr("alps_app.io.dzg.CHUNK_BYTES", chunk)
    pieces = read_dzg(path)
    for name in ("index", "lat", "lon", "elevation", "time"):
        np.testing.assert_array_equal(getattr(pieces, name), getattr(whole, name))
    np.testing.assert_array_equal(whole.index, [0, 8, 32])


def test_greentracs_short_form(tmp_path):
    path = tmp_path / "a.DZG"
    path.write_text("$GSSIS,1,0\n$GPGGA,0,7319.1596,N,04953.5352,W\n$GSSIS,2,0\n")
    track = read_dzg(path)
    np.testing.assert_allclose(track.lat, [73 + 19.1596 / 60])
    np.testing.assert_allclose(track.lon, [-(49 + 53.5352 / 60)])
    assert np.isnan(track.time).all()


@pytest.mark.parametrize("content", [b"", b"\n\n", b"$GSSIS,1,0\n", b"\x00\xff" * 50])
def test_dzg_without_positions_is_a_format_error(tmp_path, content):
    path = tmp_path / "a.DZG"
    path.write_bytes(content)
    with pytest.raises(ALPSFormatError):
        read_dzg(path)


def test_interpolation_is_linear_inside_and_nan_outside():
    track = make_track(
        np.array([2.0, 6.0]), np.array([10.0, 12.0]), np.array([179.0, -179.0]), np.array([0, 4.0])
    )
    out = interpolate_to_traces(track, 9)
    np.testing.assert_allclose(out["lat"][2:7], [10.0, 10.5, 11.0, 11.5, 12.0])
    # longitude interpolated across the antimeridian, not through 0
    np.testing.assert_allclose(np.abs(out["lon"][2:7]), [179.0, 179.5, 180.0, 179.5, 179.0])
    np.testing.assert_allclose(out["elevation"][2:7], [0, 1, 2, 3, 4])
    assert np.isnan(out["lat"][[0, 1, 7, 8]]).all()


def test_kml_spread_uniformly():
    track = make_track(np.arange(3.0), np.array([1.0, 2.0, 3.0]), np.zeros(3))
    out = interpolate_to_traces(spread_over_traces(track, 5), 5)
    np.testing.assert_allclose(out["lat"], [1.0, 1.5, 2.0, 2.5, 3.0])


KML = """<?xml version="1.0"?>
<kml {ns}><Document><Placemark><LineString><coordinates>
  -49.5,73.25,10 -49.4,73.3,11
  -49.3,73.35
</coordinates></LineString></Placemark></Document></kml>"""


@pytest.mark.parametrize(
    "ns", ['xmlns="http://www.opengis.net/kml/2.2"', 'xmlns="http://earth.google.com/kml/2.1"', ""]
)
def test_kml_namespaces(tmp_path, ns):
    path = tmp_path / "a.kml"
    path.write_text(KML.format(ns=ns))
    track = read_kml_track(path)
    np.testing.assert_allclose(track.lat, [73.25, 73.3, 73.35])
    np.testing.assert_allclose(track.lon, [-49.5, -49.4, -49.3])
    np.testing.assert_allclose(track.elevation[:2], [10.0, 11.0])
    assert np.isnan(track.elevation[2])


@pytest.mark.parametrize(
    "text",
    [
        "<kml><Document/></kml>",
        "<kml><LineString><coordinates>1,2,3 x,y</coordinates></LineString></kml>",
        "<kml><LineString><coordinates>10,95</coordinates></LineString></kml>",
        "<kml><LineString><coordinates>",
        "",
    ],
)
def test_bad_kml(tmp_path, text):
    path = tmp_path / "a.kml"
    path.write_text(text)
    with pytest.raises(ALPSFormatError):
        read_kml_track(path)


@pytest.mark.usefixtures("quiet")
def test_sidecar_order_dzg_then_kml_then_warning(tmp_path, radargram_factory):
    rg = radargram_factory(n_traces=5, gps=False)
    dzt = tmp_path / "line.DZT"
    write_dzt(dzt, rg)
    with pytest.warns(UserWarning, match="no usable .DZG or .KML"):
        assert np.isnan(read_dzt(dzt).lat).all()
    (tmp_path / "line.kml").write_text(KML.format(ns=""))
    np.testing.assert_allclose(read_dzt(dzt).lat, [73.25, 73.275, 73.3, 73.325, 73.35])
    write_dzg(tmp_path / "line.dzg", [0, 4], [60.0, 61.0], [5.0, 5.0])
    np.testing.assert_allclose(read_dzt(dzt).lat, [60.0, 60.25, 60.5, 60.75, 61.0])


@pytest.mark.shared
def test_impdar_dzg(shared_data):
    index, lat, lon, elev = read_gps(shared_data / "impdar_gssi" / "test_gssi.DZG")
    np.testing.assert_array_equal(index, np.arange(23, 336, 24))
    assert np.all(np.abs(lat - 47.65) < 0.01) and np.all(np.abs(lon + 122.31) < 0.01)
    assert np.isnan(elev).all()


@pytest.mark.shared
@pytest.mark.parametrize("n", [1, 2])
def test_greentracs_dzg_and_kml_are_the_same_track(shared_data, n):
    folder = shared_data / "greentracs_examples"
    _, dlat, dlon, _ = read_gps(folder / f"GPR_Example_{n}.DZG")
    _, klat, klon, _ = read_gps(folder / f"GPR_Example_{n}.KML")
    assert dlat.size > 2000 and klat.size in (377, 435)
    assert np.all((dlat > 73) & (dlat < 74) & (dlon > -50) & (dlon < -49))
    nearest = haversine_m(klat[:, None], klon[:, None], dlat[None, :], dlon[None, :]).min(axis=1)
    assert np.max(nearest) < 5.0


def test_damaged_or_prestack_dzg_defers_to_the_kml(tmp_path, radargram_factory):
    rg = radargram_factory(n_traces=5, gps=False)
    dzt = tmp_path / "line.DZT"
    write_dzt(dzt, rg)
    (tmp_path / "line.DZG").write_bytes(b"\x00garbage")
    (tmp_path / "line.KML").write_text(KML.format(ns=""))
    with pytest.warns(UserWarning, match="GPS record ignored"):
        np.testing.assert_allclose(read_dzt(dzt).lat[[0, -1]], [73.25, 73.35])
    # scans 0..40 for 5 traces: the record before stacking by 10; the per-trace KML wins
    write_dzg(tmp_path / "line.DZG", [0, 40], [60.0, 61.0], [5.0, 5.0])
    np.testing.assert_allclose(read_dzt(dzt).lat[[0, -1]], [73.25, 73.35])
    (tmp_path / "line.KML").unlink()
    with pytest.warns(UserWarning, match="rescaled"):
        np.testing.assert_allclose(read_dzt(dzt).lat, [60.0, 60.25, 60.5, 60.75, 61.0])


@pytest.mark.parametrize(
    "body",
    [
        "GPGGA,120000.00,inf,N,04945.0000,W,1,08,1.0,2400.0,M,0.0,M,,",
        "GPGGA,120000.00,7330.0000,N,nan,W,1,08,1.0,2400.0,M,0.0,M,,",
        "GPGGA,120000.00,9130.0000,N,04945.0000,W,1,08,1.0,2400.0,M,0.0,M,,",
        "GPGGA,120000.00,7375.0000,N,04945.0000,W,1,08,1.0,2400.0,M,0.0,M,,",
        "GPGGA,120000.00,7330.0000,X,04945.0000,W,1,08,1.0,2400.0,M,0.0,M,,",
        "GPGGA,120000.00,7330.0000,N,04945.0000,W,1,08,1.0,24x0,M,0.0,M,,",
        "GPRMC,120000.00,A,7330.0000,N,18100.0000,W,0.0,0.0,140617,,,A",
    ],
)
def test_sentences_with_impossible_values_are_skipped(tmp_path, body):
    good = _gga("GPGGA,120001.00,7330.0000,N,04945.0000,W,1,08,1.0,2400.0,M,0.0,M,,")
    path = tmp_path / "a.DZG"
    path.write_text(f"$GSSIS,0,-1\n{_gga(body)}\n$GSSIS,5,-1\n{good}\n")
    track = read_dzg(path)
    np.testing.assert_array_equal(track.index, [5])
    assert track.elevation[0] == 2400.0
