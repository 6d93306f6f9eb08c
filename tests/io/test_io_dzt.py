"""GSSI DZT reading and writing (round trips, readgssi compatibility, the real ImpDAR file)."""

from __future__ import annotations

import contextlib
import io
import json
import struct

import numpy as np
import pytest

from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.dzt import read_dzt, write_dzt

pytestmark = pytest.mark.usefixtures("quiet")


def _readgssi_channels(path):
    """The arrays readgssi itself returns with its default arguments (no DZG beside the file)."""
    import readgssi.dzt

    with contextlib.redirect_stdout(io.StringIO()):
        header, channels, _ = readgssi.dzt.readdzt(str(path))
    return header, channels


@pytest.mark.parametrize("bits", [8, 16, 32])
@pytest.mark.parametrize("n_channels", [1, 2])
def test_round_trip_is_exact_and_readgssi_agrees(tmp_path, radargram_factory, bits, n_channels):
    channels = [radargram_factory(bits=bits, seed=s, gps=False) for s in range(n_channels)]
    path = tmp_path / "line.DZT"
    write_dzt(path, channels, bits=bits)
    offset = 2 ** (bits - 1) if bits < 32 else 0
    header, raw = _readgssi_channels(path)
    assert header["rh_nchan"] == n_channels
    assert header["rh_bits"] == bits
    assert header["rh_nsamp"] == channels[0].n_samples + 1
    for ch, rg in enumerate(channels):
        back = read_dzt(path, channel=ch)
        np.testing.assert_array_equal(back.data, rg.data)
        np.testing.assert_array_equal(raw[ch], rg.data.astype(np.int64) + offset)
        assert back.first_sample == 1
        assert back.channel == ch


def test_header_fields_round_trip(tmp_path, radargram):
    path = tmp_path / "line.DZT"
    write_dzt(path, radargram, gps=False)
    back = read_dzt(path)
    assert back.sample_interval_ns == pytest.approx(radargram.sample_interval_ns, rel=1e-6)
    assert back.frequency_mhz == 400.0
    assert back.antenna == "5103"
    assert back.scans_per_s == 8.0
    assert back.scans_per_m == 0.25
    assert back.permittivity == pytest.approx(2.0)
    # header clock (2 s resolution) plus 1/sps per trace
    t0 = radargram.trace_time[0]
    expected = (t0 - t0 % 2) + np.arange(radargram.n_traces) / 8.0
    np.testing.assert_allclose(back.trace_time, expected)
    json.dumps(back.header)
    assert back.header["rh_nsamp"] == radargram.n_samples + 1


def test_frequency_without_known_antenna_name_survives(tmp_path, radargram_factory):
    rg = radargram_factory(gps=False)
    rg.antenna, rg.frequency_mhz = "custom horn", 900.0
    write_dzt(tmp_path / "a.DZT", rg)
    assert read_dzt(tmp_path / "a.DZT").frequency_mhz == 900.0


def test_gps_written_as_dzg_and_read_back(tmp_path, radargram):
    path = tmp_path / "line.DZT"
    write_dzt(path, radargram)
    assert (tmp_path / "line.DZG").is_file()
    back = read_dzt(path)
    np.testing.assert_allclose(back.lat, radargram.lat, atol=1e-7)
    np.testing.assert_allclose(back.lon, radargram.lon, atol=1e-7)
    np.testing.assert_allclose(back.elevation, radargram.elevation, atol=1e-3)
    np.testing.assert_allclose(back.trace_time, radargram.trace_time, atol=0.011)


def test_full_traces_lose_their_header_word(tmp_path, radargram_factory):
    rg = radargram_factory(first_sample=0, gps=False)
    write_dzt(tmp_path / "a.DZT", rg)
    back = read_dzt(tmp_path / "a.DZT")
    np.testing.assert_array_equal(back.data, rg.data[1:])
    # the same reflector keeps its ALPS (1-based full-trace) index
    assert back.alps_index_from_row(0) == rg.alps_index_from_row(1)


def test_later_first_sample_keeps_alps_indices(tmp_path, radargram_factory):
    rg = radargram_factory(first_sample=3, gps=False)
    write_dzt(tmp_path / "a.DZT", rg)
    back = read_dzt(tmp_path / "a.DZT")
    np.testing.assert_array_equal(back.data[2:], rg.data)
    np.testing.assert_array_equal(back.data[:2], 0)
    assert back.alps_index_from_row(2) == rg.alps_index_from_row(0)


def test_implausible_header_permittivity_falls_back_to_firn(tmp_path, radargram):
    path = tmp_path / "a.DZT"
    write_dzt(path, radargram)
    raw = bytearray(path.read_bytes())
    struct.pack_into("<f", raw, 54, 500.0)
    path.write_bytes(bytes(raw))
    assert read_dzt(path).permittivity == 2.0


def test_bad_channel_is_a_parameter_error(tmp_path, radargram):
    write_dzt(tmp_path / "a.DZT", [radargram, radargram])
    with pytest.raises(ALPSParameterError, match="channel 2"):
        read_dzt(tmp_path / "a.DZT", channel=2)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (lambda d: d * 1000.0, "outside the 16-bit range"),
        (lambda d: np.where(d > 0, np.nan, d), "non-finite"),
    ],
)
def test_unwritable_amplitudes_are_refused(tmp_path, radargram, change, match):
    radargram.data = change(radargram.data).astype(np.float32)
    with pytest.raises(ALPSParameterError, match=match):
        write_dzt(tmp_path / "a.DZT", radargram)
    assert not any(tmp_path.iterdir())


def test_unsupported_bits_and_mismatched_channels(tmp_path, radargram_factory):
    a, b = radargram_factory(), radargram_factory(n_traces=4)
    with pytest.raises(ALPSParameterError):
        write_dzt(tmp_path / "a.DZT", a, bits=12)
    with pytest.raises(ALPSParameterError):
        write_dzt(tmp_path / "a.DZT", [a, b])


def test_truncated_data_names_the_problem(tmp_path, radargram):
    path = tmp_path / "a.DZT"
    write_dzt(path, radargram, gps=False)
    path.write_bytes(path.read_bytes()[:-3])
    with pytest.raises(ALPSFormatError, match="truncated data") as info:
        read_dzt(path)
    assert info.value.path == str(path)


# --- the real SIR-4000 file of the ImpDAR test data -------------------------------------------
@pytest.fixture
def impdar(shared_data):
    return shared_data / "impdar_gssi" / "test_gssi.DZT"


@pytest.mark.shared
def test_impdar_dzt_matches_a_direct_decoding(impdar):
    raw = impdar.read_bytes()
    nsamp, bits = struct.unpack_from("<2h", raw, 4)
    (rh_data,) = struct.unpack_from("<h", raw, 2)
    samples = np.frombuffer(raw, dtype="<i4", offset=1024 * rh_data).reshape(-1, nsamp).T
    rg = read_dzt(impdar)
    assert bits == 32
    assert rg.data.shape == (nsamp - 1, samples.shape[1])
    np.testing.assert_array_equal(rg.data, samples[1:].astype(np.float32))
    assert rg.first_sample == 1
    assert rg.frequency_mhz == 200.0  # GSSI model 5106 is a 200 MHz antenna
    assert rg.scans_per_s == 24.0
    assert rg.sample_interval_ns == pytest.approx(2300.0 / 2048)


@pytest.mark.shared
def test_impdar_positions_come_from_its_dzg(impdar):
    rg = read_dzt(impdar)
    finite = np.isfinite(rg.lat)
    # fixes at scans 23..335 (0-based traces), no extrapolation beyond them
    assert finite.sum() == 335 - 23 + 1
    assert not finite[:23].any() and not finite[336:].any()
    np.testing.assert_allclose(rg.lat[finite], 47 + 39.2552 / 60)
    np.testing.assert_allclose(rg.lon[finite], -(122 + 18.5815 / 60))
    assert np.isnan(rg.elevation).all()


@pytest.mark.parametrize("content", [b"", b"garbage", b"<DZX><File><Profile><WayPt><scan>x"])
def test_damaged_dzx_sidecar_does_not_affect_the_read(tmp_path, radargram, content):
    path = tmp_path / "a.DZT"
    write_dzt(path, radargram)
    (tmp_path / "a.DZX").write_bytes(content)
    back = read_dzt(path)
    np.testing.assert_array_equal(back.data, radargram.data)


# --- header values readgssi cannot parse fall back --------------------------------------------
def _patched(path, offset, raw):
    data = bytearray(path.read_bytes())
    data[offset : offset + len(raw)] = raw
    path.write_bytes(bytes(data))


@pytest.mark.parametrize("range_ns", [1e-30, 1e-3, 1e9])
def test_a_time_range_that_is_no_radar_sampling_names_the_file(tmp_path, radargram, range_ns):
    """A damaged rhf_range (finite, positive) whose sample interval is outside 0.1 ps - 10 us
    is a format error naming the file, not a parameter error of the radargram built from it."""
    path = tmp_path / "a.DZT"
    write_dzt(path, radargram, gps=False)
    _patched(path, 26, struct.pack("<f", range_ns))
    with pytest.raises(ALPSFormatError, match="sample interval") as info:
        read_dzt(path)
    assert info.value.path == str(path)


@pytest.mark.parametrize("epsr", [0.0, -3.0, float("nan"), float("inf"), 1e30])
def test_a_permittivity_that_is_not_a_medium_falls_back_to_firn(tmp_path, radargram, epsr):
    path = tmp_path / "a.DZT"
    write_dzt(path, radargram)
    _patched(path, 54, struct.pack("<f", epsr))
    back = read_dzt(path)
    assert back.permittivity == 2.0
    np.testing.assert_array_equal(back.data, radargram.data)


def test_readgssi_itself_divides_by_a_zero_permittivity(tmp_path, radargram):
    # the reason the header is parsed here: the file above is unreadable through readgssi
    path = tmp_path / "a.DZT"
    write_dzt(path, radargram, gps=False)
    _patched(path, 54, struct.pack("<f", 0.0))
    with pytest.raises(ZeroDivisionError):
        _readgssi_channels(path)


@pytest.mark.parametrize(
    ("raw", "name", "frequency"),
    [
        (b"\xff\xfe5103", "\ufffd\ufffd5103", None),  # digits after the damage: no frequency
        (b"400\xffMHz", "400\ufffdMHz", 400.0),  # leading digits still give one
    ],
)
def test_an_antenna_name_that_is_not_utf8_is_read_with_replacements(
    tmp_path, radargram, raw, name, frequency
):
    path = tmp_path / "a.DZT"
    write_dzt(path, radargram)
    _patched(path, 98, raw.ljust(14, b"\x00"))
    with pytest.warns(UserWarning, match="antenna name of channel 0 is not text"):
        back = read_dzt(path)
    assert back.antenna == name
    assert back.frequency_mhz == frequency
    np.testing.assert_array_equal(back.data, radargram.data)


@pytest.mark.parametrize("bits", [8, 32])
def test_header_fields_agree_with_readgssi(tmp_path, radargram_factory, bits):
    channels = [radargram_factory(bits=bits, seed=s, gps=False) for s in range(2)]
    path = tmp_path / "line.DZT"
    write_dzt(path, channels, bits=bits)
    expected, _ = _readgssi_channels(path)
    for ch in range(2):
        back = read_dzt(path, channel=ch)
        for key in ("rh_nsamp", "rh_bits", "rh_nchan", "rh_system", "rhf_range", "rhf_epsr"):
            assert back.header[key] == pytest.approx(expected[key]), key
        assert back.antenna == expected["rh_ant"][ch]
        assert back.frequency_mhz == expected["antfreq"][ch]
        created = expected["rhb_cdt"]  # readgssi gives a naive 1980-01-01 for "no date"
        assert back.header["rhb_cdt"] == (created.isoformat() if created.tzinfo else None)


@pytest.mark.shared
def test_real_header_agrees_with_readgssi(impdar, tmp_path):
    alone = tmp_path / impdar.name  # readgssi fails on the real file's DZG
    alone.write_bytes(impdar.read_bytes())
    expected, _ = _readgssi_channels(alone)
    header = read_dzt(impdar).header
    for key in ("rh_nsamp", "rh_bits", "rh_nchan", "rh_system", "rhf_sps", "rhf_spm", "rhf_epsr"):
        assert header[key] == pytest.approx(expected[key]), key
    assert header["rh_ant"][0] == expected["rh_ant"][0]
    assert header["rhb_cdt"] == expected["rhb_cdt"].isoformat()


def test_header_only_read_describes_the_file_without_its_samples(tmp_path, radargram):
    path = tmp_path / "a.DZT"
    write_dzt(path, radargram)
    full, described = read_dzt(path), read_dzt(path, header_only=True)
    assert described.data.shape == full.data.shape
    assert described.data.strides == (0, 0)  # no memory behind it
    assert not described.data.flags.writeable
    np.testing.assert_array_equal(described.lat, full.lat)
    assert described.header == full.header
