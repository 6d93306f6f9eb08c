"""The DZG writer: its text field by field, and writer -> reader round trips on real tracks."""

from __future__ import annotations

import datetime as dt

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.io.dzg import dzg_text, read_dzg, write_dzg
from alps_app.io.nmea import nmea_checksum


def _expected_block(scan: int, lat: float, lon: float, alt: float, t: float) -> list[str]:
    """One block written field by field from the NMEA layout (the writer's specification)."""

    def coordinate(value: float, width: int, pos: str, neg: str) -> str:
        degrees = int(abs(value))
        minutes = (abs(value) - degrees) * 60.0
        if round(minutes, 6) >= 60.0:
            degrees, minutes = degrees + 1, 0.0
        return f"{degrees:0{width}d}{minutes:09.6f},{pos if value >= 0 else neg}"

    la, lo = coordinate(lat, 2, "N", "S"), coordinate(lon, 3, "E", "W")
    hms = ddmmyy = ""
    if np.isfinite(t):
        stamp = dt.datetime.fromtimestamp(t, tz=dt.UTC)
        hms, ddmmyy = f"{stamp:%H%M%S}.{stamp.microsecond // 10000:02d}", f"{stamp:%d%m%y}"
    height = f"{alt:.3f}" if np.isfinite(alt) else ""
    bodies = [f"GPGGA,{hms},{la},{lo},1,08,1.0,{height},M,0.0,M,,"]
    if ddmmyy:
        bodies.append(f"GPRMC,{hms},A,{la},{lo},0.0,0.0,{ddmmyy},,,A")
    return [f"$GSSIS,{scan},-1", *(f"${b}*{nmea_checksum(b)}" for b in bodies)]


def test_the_text_is_the_nmea_layout_field_by_field():
    rng = np.random.default_rng(7)
    n = 600
    lat = rng.uniform(-90, 90, n)
    lon = rng.uniform(-180, 180, n)
    lat[:50] = np.round(lat[:50]) - 1e-9  # minutes that print as 60: the degree rolls over
    lon[50:100] = np.round(lon[50:100]) + 8.3e-9
    alt = rng.uniform(-500, 5000, n)
    alt[rng.random(n) < 0.2] = np.nan
    t = rng.uniform(-2e9, 4e9, n)
    t[100:200] = np.round(t[100:200], 2) + rng.choice([0.0, 0.005, 0.9999995, 5e-7], 100)
    t[rng.random(n) < 0.2] = np.nan
    scans = np.sort(rng.integers(0, 10**7, n))
    text = dzg_text(scans, lat, lon, alt, t)
    expected = [_expected_block(*row) for row in zip(scans.tolist(), lat, lon, alt, t, strict=True)]
    assert text == "\r\n".join(line for block in expected for line in block) + "\r\n"


def test_fixes_without_a_position_are_left_out_and_an_empty_track_is_one_line_end():
    text = dzg_text([0, 1, 2], [60.0, np.nan, 61.0], [5.0, 5.0, np.nan])
    assert text.count("$GSSIS") == 1 and text.startswith("$GSSIS,0,-1\r\n")
    assert dzg_text([], [], []) == "\r\n"


@pytest.mark.parametrize(
    ("lat", "lon", "t"),
    [(91.0, 0.0, 0.0), (0.0, -180.5, 0.0), (0.0, 0.0, 1e12), (0.0, 0.0, -1e12)],
)
def test_impossible_fixes_are_a_typed_error(lat, lon, t):
    with pytest.raises(ALPSParameterError):
        dzg_text([0], [lat], [lon], None, [t])


def test_columns_of_different_lengths_are_a_typed_error():
    with pytest.raises(ALPSParameterError, match="same length"):
        dzg_text([0, 1], [60.0], [5.0])


@pytest.mark.parametrize("name", ["GPR_Example_1", "GPR_Example_2"])
def test_greentracs_tracks_round_trip(shared_data, tmp_path, name):
    track = read_dzg(shared_data / "greentracs_examples" / f"{name}.DZG")
    times = 1.497e9 + 0.125 * np.arange(track.lat.size)
    height = 2400.0 + np.sin(np.arange(track.lat.size))
    path = tmp_path / "copy.DZG"
    write_dzg(path, track.index, track.lat, track.lon, height, times)
    again = read_dzg(path)
    np.testing.assert_array_equal(again.index, track.index)
    # 6 decimals of minutes: half of 1e-6 / 60 degree
    np.testing.assert_allclose(again.lat, track.lat, rtol=0, atol=1e-6 / 120 * 1.0001)
    np.testing.assert_allclose(again.lon, track.lon, rtol=0, atol=1e-6 / 120 * 1.0001)
    np.testing.assert_allclose(again.elevation, height, rtol=0, atol=5e-4)
    assert again.has_date
    np.testing.assert_allclose(again.time, times, rtol=0, atol=0.01)
    assert path.read_bytes().decode() == dzg_text(track.index, track.lat, track.lon, height, times)


def test_impdar_track_round_trips_without_times(shared_data, tmp_path):
    track = read_dzg(shared_data / "impdar_gssi" / "test_gssi.DZG")
    path = tmp_path / "copy.DZG"
    write_dzg(path, track.index, track.lat, track.lon)
    again = read_dzg(path)
    np.testing.assert_array_equal(again.index, track.index)
    np.testing.assert_allclose(again.lat, track.lat, rtol=0, atol=1e-8)
    np.testing.assert_allclose(again.lon, track.lon, rtol=0, atol=1e-8)
    assert np.isnan(again.elevation).all() and np.isnan(again.time).all()


def test_a_long_track_is_written_in_pieces_with_the_same_text(monkeypatch):
    n = np.arange(1000)
    args = (n, 75.6 - 1e-5 * n, -36.0 - 2e-5 * n, 2400.0 + n, 1.497e9 + 0.1 * n)
    whole = dzg_text(*args)
    monkeypatch.setattr("alps_app.io.dzg.ROWS_AT_ONCE", 7)
    assert dzg_text(*args) == whole
