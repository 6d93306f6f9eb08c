"""GSSI ``.DZT`` radargrams: reading, and writing files that readgssi reads back.

File layout (as documented by GSSI and read by readgssi 0.0.22): one 1024-byte header per
channel, then the scans. Each scan holds ``rh_nsamp`` samples of channel 0, then of channel 1,
... as unsigned 8- or 16-bit or signed 32-bit little-endian integers. Sample 0 of every trace
is a header word (GSSI stores the trace number there); it is dropped, as readgssi does, so a
radargram read here has ``first_sample = 1`` and ``rh_nsamp - 1`` rows.

The header is parsed here (:func:`read_dzt_header`): only the channel headers are read to
describe a file (``alps-cli info`` on a 2 GB file reads 4 kB and the GPS sidecar), and the
samples of the channel read are mapped from the file, so reading holds that channel alone in
memory. readgssi 0.0.22 divides by a zero permittivity and refuses an antenna name that is not
UTF-8; here both fall back (below) and the file stays readable.

Amplitudes: unsigned 8/16-bit words are centred by subtracting ``2**(bits - 1)`` so that zero
amplitude is 0 for every bit depth; the writer adds the offset back. Values are exact in
float32 up to ``2**24`` counts.

Header mapping: sample interval ``rhf_range / rh_nsamp`` (ns), permittivity ``rhf_epsr`` when
it lies in [1, 100] (else 2.0, the firn value used in the thesis, section 2.3.1), antenna name
(bytes that are not UTF-8 replaced, with a warning) and centre frequency (MHz) from the name as
readgssi derives it (its table of GSSI models, else the leading digits), ``rhf_spm`` and
``rhf_sps`` (None when 0), per-trace time from the GPS record, else from the creation date
``rhb_cdt`` and ``rhf_sps`` (the header clock is taken as UTC). Positions come from the
``.DZG`` (else ``.KML``) file next to the DZT (:mod:`alps_app.io.geolocate`). User marks of a
``.DZX`` sidecar are not read.
"""

from __future__ import annotations

import datetime as dt
import math
import os
import struct
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from alps_app.atomic import atomic_targets
from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.dzg import dzg_text
from alps_app.io.geolocate import TraceGeolocation, geolocate_traces, sibling_file
from alps_app.io.jsonable import json_safe
from alps_app.io.radargram import PERMITTIVITY_RANGE, SAMPLE_INTERVAL_RANGE_NS, Radargram

HEADER_BYTES = 1024
"""Size of one channel header, bytes."""

MAX_CHANNELS = 4
"""Largest channel count readgssi 0.0.22 handles."""

SUPPORTED_BITS = (8, 16, 32)

DEFAULT_PERMITTIVITY = 2.0
"""Relative permittivity of firn used when the header value is not plausible."""


_SAMPLE_TYPES = {8: "<u1", 16: "<u2", 32: "<i4"}
"""Sample word of each bit depth (unsigned 8/16-bit, signed 32-bit, little-endian)."""

ANTENNA_OFFSET = 98
"""Byte of a channel header where the 14-byte antenna name starts."""

_SYSTEM_MINI_XT = 14
"""``rh_system`` of the GSSI StructureScan Mini XT, whose 2.7 GHz antenna has no name."""


@dataclass(frozen=True)
class DztLayout:
    """The fields of a DZT header that fix where the samples are."""

    n_samples: int
    bits: int
    n_channels: int
    data_offset: int
    n_scans: int
    range_ns: float

    @property
    def bytes_per_scan(self) -> int:
        return self.n_samples * self.n_channels * self.bits // 8


@dataclass(frozen=True)
class DztHeader:
    """A DZT header as ALPS reads it: the layout, the acquisition settings and every field.

    Attributes
    ----------
    layout
        Where the samples are (checked against the file size).
    permittivity
        Relative permittivity to use: ``rhf_epsr`` when it lies in [1, 100], else
        :data:`DEFAULT_PERMITTIVITY` (a recorded 0, NaN or 1e30 is not a medium).
    antennas, frequencies_mhz
        Antenna name and centre frequency (MHz, None when unknown) of each channel.
    created
        Creation time ``rhb_cdt`` (UTC), None when the field is not a valid date.
    fields
        The header fields by their GSSI names (JSON-safe), for :attr:`Radargram.header`.
    """

    layout: DztLayout
    permittivity: float
    scans_per_m: float | None
    scans_per_s: float | None
    antennas: tuple[str, ...]
    frequencies_mhz: tuple[float | None, ...]
    created: dt.datetime | None
    fields: dict[str, Any]


def _head_bytes(path: str | os.PathLike[str]) -> tuple[bytes, int]:
    """The channel headers of ``path`` (at most :data:`MAX_CHANNELS` of them) and its size."""
    try:
        size = os.path.getsize(path)
        with open(path, "rb") as f:
            return f.read(HEADER_BYTES * MAX_CHANNELS), size
    except OSError as exc:
        raise ALPSFormatError(path, f"cannot read DZT file ({exc.strerror})") from exc


def _layout(path: str | os.PathLike[str], head: bytes, size: int) -> DztLayout:
    if size == 0:
        raise ALPSFormatError(path, "empty file")
    if len(head) < HEADER_BYTES:
        raise ALPSFormatError(path, f"truncated header: {len(head)} of {HEADER_BYTES} bytes")
    _tag, rh_data, nsamp, bits = struct.unpack_from("<4h", head, 0)
    (range_ns,) = struct.unpack_from("<f", head, 26)
    (nchan,) = struct.unpack_from("<h", head, 52)
    if bits not in SUPPORTED_BITS:
        raise ALPSFormatError(path, f"unsupported sample size rh_bits={bits} (8, 16 or 32)")
    if nsamp < 2:
        raise ALPSFormatError(path, f"invalid samples per trace rh_nsamp={nsamp}")
    if not 1 <= nchan <= MAX_CHANNELS:
        raise ALPSFormatError(path, f"invalid channel count rh_nchan={nchan}")
    if not (math.isfinite(range_ns) and range_ns > 0):
        raise ALPSFormatError(path, f"invalid time range rhf_range={range_ns} ns")
    low, high = SAMPLE_INTERVAL_RANGE_NS
    if not low <= range_ns / nsamp <= high:
        raise ALPSFormatError(
            path,
            f"time range rhf_range={range_ns:g} ns over {nsamp} samples is a sample interval "
            f"outside {low:g}-{high:g} ns",
        )
    offset = HEADER_BYTES * rh_data if 0 < rh_data < HEADER_BYTES else HEADER_BYTES * nchan
    if offset < HEADER_BYTES * nchan:
        raise ALPSFormatError(path, f"invalid data offset rh_data={rh_data}")
    if len(head) < HEADER_BYTES * nchan:
        raise ALPSFormatError(path, f"truncated header: {nchan} channels announced")
    layout = DztLayout(nsamp, bits, nchan, offset, 0, float(range_ns))
    data_bytes = size - offset
    if data_bytes <= 0:
        raise ALPSFormatError(path, "no traces after the header")
    n_scans, rest = divmod(data_bytes, layout.bytes_per_scan)
    if rest:
        raise ALPSFormatError(
            path,
            f"truncated data: {data_bytes} bytes is not a whole number of scans of "
            f"{layout.bytes_per_scan} bytes ({nsamp} samples x {nchan} channels x {bits} bits)",
        )
    return DztLayout(nsamp, bits, nchan, offset, n_scans, float(range_ns))


def _date(word: int) -> dt.datetime | None:
    """A GSSI packed date (see :func:`_dos_datetime`) as UTC, None when it is not a date."""
    try:
        return dt.datetime(
            (word >> 25) + 1980,
            (word >> 21) & 0xF,
            (word >> 16) & 0x1F,
            (word >> 11) & 0x1F,
            (word >> 5) & 0x3F,
            (word & 0x1F) * 2,
            tzinfo=dt.UTC,
        )
    except ValueError:  # month 0 (an empty field), day 31 of a short month, second 60...
        return None


def _antenna(path: str | os.PathLike[str], raw: bytes, channel: int) -> str:
    """The antenna name of a channel; bytes that are not UTF-8 become U+FFFD, with a warning."""
    raw = raw.split(b"\x00")[0]
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        name = raw.decode("utf-8", errors="replace")
        warnings.warn(
            f"{path}: antenna name of channel {channel} is not text ({raw!r}); read as {name!r}",
            UserWarning,
            4,
        )
        return name


def read_dzt_header(path: str | os.PathLike[str]) -> DztHeader:
    """Read and check the header of a DZT file (not its samples).

    Only the channel headers are read (at most ``MAX_CHANNELS`` kB), whatever the size of the
    file. A value ALPS does not need to place the samples never makes the file unreadable: an
    implausible permittivity falls back to :data:`DEFAULT_PERMITTIVITY`, an antenna name that
    is not UTF-8 is read with replacement characters (and no frequency unless its digits give
    one), a creation date that is not a date is None.

    Raises
    ------
    ALPSFormatError
        Empty or truncated header, unsupported sample size or channel count, non-positive
        range, a data section that is empty or not a whole number of scans.
    """
    head, size = _head_bytes(path)
    layout = _layout(path, head, size)
    tag, rh_data, nsamp, bits, zero = struct.unpack_from("<5h", head, 0)
    sps, spm, mpm, position, range_ns = struct.unpack_from("<5f", head, 10)
    (npass,) = struct.unpack_from("<h", head, 30)
    created, modified = struct.unpack_from("<2I", head, 32)
    epsr, top, depth = struct.unpack_from("<3f", head, 54)
    system, version = head[113] >> 3, head[113] & 0x7
    antennas = tuple(
        _antenna(path, head[c * HEADER_BYTES + ANTENNA_OFFSET :][:14], c)
        for c in range(layout.n_channels)
    )
    frequencies = [_antenna_frequency(name) for name in antennas]
    if system == _SYSTEM_MINI_XT:
        frequencies[0] = 2700.0
    fields = {
        "rh_tag": tag,
        "rh_data": rh_data,
        "rh_nsamp": nsamp,
        "rh_bits": bits,
        "rh_zero": zero,
        "rhf_sps": sps,
        "rhf_spm": spm,
        "rhf_mpm": mpm,
        "rhf_position": position,
        "rhf_range": range_ns,
        "rh_npass": npass,
        "rhb_cdt": _date(created),
        "rhb_mdt": _date(modified),
        "rh_nchan": layout.n_channels,
        "rhf_epsr": epsr,
        "rhf_top": top,
        "rhf_depth": depth,
        "rh_system": system,
        "rh_version": version,
        "rh_ant": list(antennas),
        "antfreq": frequencies,
        "data_offset": layout.data_offset,
    }
    plausible = math.isfinite(epsr) and PERMITTIVITY_RANGE[0] <= epsr <= PERMITTIVITY_RANGE[1]
    return DztHeader(
        layout=layout,
        permittivity=float(epsr) if plausible else DEFAULT_PERMITTIVITY,
        scans_per_m=_rate(spm),
        scans_per_s=_rate(sps),
        antennas=antennas,
        frequencies_mhz=tuple(frequencies),
        created=_date(created),
        fields=json_safe(fields),
    )


def _rate(value: float) -> float | None:
    """A header rate (scans per metre or second), None when not recorded (0 or non-finite)."""
    value = float(value)
    return value if math.isfinite(value) and value > 0 else None


def _trace_times(
    created: dt.datetime | None, sps: float | None, n_traces: int
) -> np.ndarray | None:
    if created is None or sps is None:
        return None
    return created.timestamp() + np.arange(n_traces) / sps


def _channel_samples(path: str | os.PathLike[str], layout: DztLayout, channel: int) -> np.ndarray:
    """Amplitudes of one channel, ``[sample, trace]`` float32, the header word dropped.

    The samples are mapped from the file, so only the channel read is held in memory (as
    float32). Unsigned 8/16-bit words are centred by subtracting ``2**(bits - 1)``.
    """
    scans = np.memmap(
        path,
        dtype=_SAMPLE_TYPES[layout.bits],
        mode="r",
        offset=layout.data_offset,
        shape=(layout.n_scans, layout.n_channels, layout.n_samples),
    )
    try:
        out = scans[:, channel, 1:].T.astype(np.float32)
    finally:
        del scans
    if layout.bits in (8, 16):
        out -= np.float32(2 ** (layout.bits - 1))
    return out


def read_dzt(
    path: str | os.PathLike[str], channel: int = 0, *, header_only: bool = False
) -> Radargram:
    """Read one channel of a GSSI DZT file (and its GPS sidecar) as a :class:`Radargram`.

    Parameters
    ----------
    path
        The ``.DZT`` file.
    channel
        0-based channel of a multi-channel file.
    header_only
        Read the header and the GPS sidecar only, to describe the file (``alps-cli info``):
        ``data`` is then a read-only array of NaN of the file's shape that takes no memory.

    Returns
    -------
    Radargram
        ``first_sample = 1``, ``rh_nsamp - 1`` rows, header fields in ``header`` (JSON-safe).

    Raises
    ------
    ALPSFormatError
        Malformed DZT (a malformed GPS sidecar only gives a warning).
    ALPSParameterError
        ``channel`` not in the file.
    """
    head = read_dzt_header(path)
    layout = head.layout
    if not 0 <= channel < layout.n_channels:
        raise ALPSParameterError(
            f"{path}: channel {channel} requested, the file has {layout.n_channels} channel(s)"
        )
    shape = (layout.n_samples - 1, layout.n_scans)
    if header_only:
        data = np.broadcast_to(np.float32(np.nan), shape)
    else:
        try:
            data = _channel_samples(path, layout, channel)
        except (OSError, ValueError) as exc:
            raise ALPSFormatError(path, f"cannot read the samples ({exc})") from exc
        except MemoryError as exc:
            raise ALPSFormatError(
                path, f"{shape[0]} x {shape[1]} samples do not fit in memory"
            ) from exc
    n_traces = layout.n_scans
    geo = geolocate_traces(path, n_traces)
    header = dict(head.fields)
    header["amplitude_offset"] = 2 ** (layout.bits - 1) if layout.bits in (8, 16) else 0
    header["gps_source"] = None if geo.source is None else str(geo.source)
    return Radargram(
        data=data,
        sample_interval_ns=layout.range_ns / layout.n_samples,
        permittivity=head.permittivity,
        first_sample=1,
        frequency_mhz=head.frequencies_mhz[channel],
        antenna=head.antennas[channel],
        scans_per_m=head.scans_per_m,
        scans_per_s=head.scans_per_s,
        trace_time=_times_from_gps(geo, head, n_traces),
        lat=geo.lat,
        lon=geo.lon,
        elevation=geo.elevation,
        sources=(str(path),),
        header=header,
        channel=channel,
    )


def _times_from_gps(geo: TraceGeolocation, head: DztHeader, n_traces: int) -> np.ndarray | None:
    """Per-trace POSIX times: GPS clock (dated by RMC or the DZT creation date), else header."""
    header_times = _trace_times(head.created, head.scans_per_s, n_traces)
    if not np.isfinite(geo.time).any():
        return header_times
    if geo.time_has_date:
        return geo.time
    created = head.created
    if created is not None:
        midnight = dt.datetime(created.year, created.month, created.day, tzinfo=dt.UTC)
        return geo.time + midnight.timestamp()
    return header_times


# --- writing ------------------------------------------------------------------------------
def _dos_datetime(posix_s: float | None) -> int:
    """GSSI packed date (seconds/2, minutes, hours, day, month, year-1980; 5/6/5/5/4/7 bits)."""
    if posix_s is None or not math.isfinite(posix_s):
        return 0
    t = dt.datetime.fromtimestamp(posix_s, tz=dt.UTC)
    if not 1980 <= t.year <= 2107:
        return 0
    return (
        (t.year - 1980) << 25
        | t.month << 21
        | t.day << 16
        | t.hour << 11
        | t.minute << 5
        | t.second // 2
    )


def _frequency(value: Any) -> float | None:
    return float(value) if isinstance(value, int | float) and value > 0 else None


def _antenna_frequency(name: str) -> float | None:
    """Centre frequency (MHz) readgssi derives from an antenna name, None when it cannot."""
    from readgssi.constants import ANT

    known = ANT.get(name.rsplit("x")[0])
    if known is not None:
        return _frequency(known)
    digits = ""
    for ch in name.replace("D5", "").replace("D6", ""):
        if not ch.isdigit():
            break
        digits += ch
    return float(digits) if digits else None


def _antenna_name(rg: Radargram) -> str:
    """An antenna name (<= 14 bytes) from which readgssi recovers ``rg.frequency_mhz``."""
    name = rg.antenna.encode("ascii", errors="ignore").decode()[:14]
    freq = rg.frequency_mhz
    if freq is None or (name and _antenna_frequency(name) == float(freq)):
        return name
    return f"{freq:g}MHz"[:14]


def _header_block(rg: Radargram, n_channels: int, nsamp: int, bits: int) -> bytes:
    block = bytearray(HEADER_BYTES)
    range_ns = nsamp * rg.sample_interval_ns
    depth_m = range_ns * rg.velocity_m_per_ns / 2.0
    finite_times = rg.trace_time[np.isfinite(rg.trace_time)] if rg.trace_time is not None else []
    created = float(finite_times[0]) if len(finite_times) else None
    struct.pack_into(
        "<5h5fh",
        block,
        0,
        0x00FF,
        HEADER_BYTES * n_channels,
        nsamp,
        bits,
        1,
        float(rg.scans_per_s or 0.0),
        float(rg.scans_per_m or 0.0),
        0.0,
        0.0,
        range_ns,
        0,
    )
    struct.pack_into("<2I", block, 32, _dos_datetime(created), 0)  # created, modified
    struct.pack_into("<7h", block, 40, 0, 0, 0, 0, 0, 0, n_channels)  # no gain/text/proc
    struct.pack_into("<3f", block, 54, rg.permittivity, 0.0, depth_m)  # epsr, top, depth
    block[98:112] = _antenna_name(rg).encode("ascii").ljust(14, b"\x00")
    # byte 113: system type in the high 5 bits (1 = unknown), GPS capability in the low 3
    # (1 = no, 2 = yes)
    block[113] = (1 << 3) | (2 if rg.has_gps else 1)
    return bytes(block)


def _counts(rg: Radargram, bits: int) -> np.ndarray:
    """Integer sample words of ``rg`` (unsigned for 8/16 bits), one column per trace."""
    if not np.isfinite(rg.data).all():
        raise ALPSParameterError("cannot write non-finite amplitudes to a DZT file")
    counts = np.rint(rg.data)
    lo, hi = -(2 ** (bits - 1)), 2 ** (bits - 1) - 1
    if counts.size and (counts.min() < lo or counts.max() > hi):
        raise ALPSParameterError(
            f"amplitudes span [{counts.min():g}, {counts.max():g}], outside the {bits}-bit "
            f"range [{lo}, {hi}]; scale the data before writing"
        )
    if bits in (8, 16):
        counts += 2 ** (bits - 1)
    return counts.astype({8: np.uint8, 16: np.uint16, 32: np.int32}[bits])


def _full_traces(rg: Radargram, bits: int) -> np.ndarray:
    """Sample words of whole recorded traces, header word included, ``[sample, trace]``.

    A radargram that holds whole traces (``first_sample = 0``) is written as it is, its sample
    0 becoming the header word. Otherwise the header word (the trace number modulo
    ``2**bits``) and, if ``first_sample > 1``, zero-amplitude rows are put in front, so that
    the rows keep their full-trace sample numbers (and ALPS layer indices stay valid).
    """
    counts = _counts(rg, bits)
    if rg.first_sample == 0:
        return counts
    dtype = counts.dtype
    word = (np.arange(rg.n_traces) % (2**bits)).astype(dtype)
    zero = np.zeros((), dtype) + (2 ** (bits - 1) if bits in (8, 16) else 0)
    pad = np.full((rg.first_sample - 1, rg.n_traces), zero, dtype=dtype)
    return np.concatenate([word[None, :], pad, counts], axis=0)


def write_dzt(
    path: str | os.PathLike[str],
    rg: Radargram | Sequence[Radargram],
    *,
    bits: int = 16,
    gps: bool | None = None,
) -> None:
    """Write a GSSI DZT file that readgssi 0.0.22 (and :func:`read_dzt`) reads back.

    Parameters
    ----------
    path
        Destination ``.DZT`` (replaced atomically).
    rg
        The radargram, or one per channel (same shape and sample interval). Amplitudes are
        rounded to integer counts and must fit the signed ``bits`` range.
    bits
        8, 16 or 32 bits per sample.
    gps
        Write a ``.DZG`` beside the DZT with one fix per trace with a finite position of the
        first channel: None writes it when the radargram has positions, True requires them,
        False never writes it. The DZT and its GPS sidecars are written together: the ``.DZG``
        and ``.KML`` files beside ``path`` (any letter case), which described the file being
        replaced, are removed (the new ``.DZG``, if any, takes their place), so that the new
        file never reports the previous track.

    Raises
    ------
    ALPSParameterError
        Unsupported ``bits``, too many channels, mismatched channels, amplitudes out of range,
        or ``gps=True`` without positions.
    """
    channels = [rg] if isinstance(rg, Radargram) else list(rg)
    if bits not in SUPPORTED_BITS:
        raise ALPSParameterError(f"bits must be one of {SUPPORTED_BITS}, got {bits}")
    if not 1 <= len(channels) <= MAX_CHANNELS:
        raise ALPSParameterError(f"a DZT holds 1 to {MAX_CHANNELS} channels, got {len(channels)}")
    first = channels[0]
    for other in channels[1:]:
        same = (other.n_samples, other.n_traces, other.first_sample) == (
            first.n_samples,
            first.n_traces,
            first.first_sample,
        )
        if not same or not math.isclose(other.sample_interval_ns, first.sample_interval_ns):
            raise ALPSParameterError("all channels must share shape, first sample and interval")
    if gps and not first.has_gps:
        raise ALPSParameterError("gps=True but the radargram has no positions")
    traces = [_full_traces(c, bits) for c in channels]
    nsamp = traces[0].shape[0]
    if not 2 <= nsamp <= 32767:
        raise ALPSParameterError(f"a DZT trace holds 2 to 32767 samples, got {nsamp}")
    headers = b"".join(_header_block(c, len(channels), nsamp, bits) for c in channels)
    scans = np.stack(traces, axis=0).transpose(2, 0, 1)
    dzg = None
    if gps is not False and first.lat is not None and first.lon is not None and first.has_gps:
        idx = np.flatnonzero(np.isfinite(first.lat) & np.isfinite(first.lon))
        dzg = dzg_text(
            idx,
            first.lat[idx],
            first.lon[idx],
            None if first.elevation is None else first.elevation[idx],
            None if first.trace_time is None else first.trace_time[idx],
        )
    dzg_path = Path(path).with_suffix(".DZG")
    stale = [
        p
        for p in (sibling_file(path, ".DZG"), sibling_file(path, ".KML"))
        if p is not None and p.name != dzg_path.name
    ]
    with atomic_targets(path, dzg_path, *stale) as (tmp, tmp_dzg, *_):
        with open(tmp, "wb") as f:
            f.write(headers)
            f.write(np.ascontiguousarray(scans).astype(scans.dtype.newbyteorder("<")).tobytes())
        if dzg is not None:
            tmp_dzg.write_text(dzg, encoding="ascii")
