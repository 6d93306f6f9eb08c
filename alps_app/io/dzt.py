"""GSSI ``.DZT`` radargrams: reading through readgssi and writing files readgssi reads back.

File layout (as read by readgssi 0.0.22): one 1024-byte header per channel, then the scans.
Each scan holds ``rh_nsamp`` samples of channel 0, then of channel 1, ... as unsigned 8- or
16-bit or signed 32-bit little-endian integers. Sample 0 of every trace is a header word
(GSSI stores the trace number there); readgssi drops it, so a radargram read here has
``first_sample = 1`` and ``rh_nsamp - 1`` rows.

Amplitudes: unsigned 8/16-bit words are centred by subtracting ``2**(bits - 1)`` so that zero
amplitude is 0 for every bit depth; the writer adds the offset back. Values are exact in
float32 up to ``2**24`` counts.

Header mapping: sample interval ``rhf_range / rh_nsamp`` (ns), permittivity ``rhf_epsr`` when
it lies in [1, 100] (else 2.0, the firn value used in the thesis, section 2.3.1), antenna name
and centre frequency (MHz) as readgssi decodes them, ``rhf_spm`` and ``rhf_sps`` (None when 0),
per-trace time from the GPS record, else from the creation date ``rhb_cdt`` and ``rhf_sps``
(the header clock is taken as UTC). Positions come from the ``.DZG`` (else ``.KML``) file next
to the DZT (:mod:`alps_app.io.geolocate`).
"""

from __future__ import annotations

import contextlib
import datetime as dt
import io
import math
import os
import struct
import threading
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from alps_app.atomic import atomic_targets
from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.dzg import dzg_text
from alps_app.io.geolocate import TraceGeolocation, geolocate_traces, sibling_file
from alps_app.io.jsonable import json_safe
from alps_app.io.radargram import Radargram

HEADER_BYTES = 1024
"""Size of one channel header, bytes."""

MAX_CHANNELS = 4
"""Largest channel count readgssi 0.0.22 handles."""

SUPPORTED_BITS = (8, 16, 32)

DEFAULT_PERMITTIVITY = 2.0
"""Relative permittivity of firn used when the header value is not plausible."""

_BLOB_KEYS = ("INFOAREA", "header_extra", "rgain_bytes", "dzt_ant", "infile", "dtype")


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


def read_dzt_layout(path: str | os.PathLike[str]) -> DztLayout:
    """Validate the header of a DZT file against its size, before readgssi parses it.

    Raises
    ------
    ALPSFormatError
        Empty or truncated header, unsupported sample size or channel count, non-positive
        range, a data section that is empty or not a whole number of scans.
    """
    try:
        size = os.path.getsize(path)
        with open(path, "rb") as f:
            head = f.read(HEADER_BYTES)
    except OSError as exc:
        raise ALPSFormatError(path, f"cannot read DZT file ({exc.strerror})") from exc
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
    offset = HEADER_BYTES * rh_data if 0 < rh_data < HEADER_BYTES else HEADER_BYTES * nchan
    if offset < HEADER_BYTES * nchan:
        raise ALPSFormatError(path, f"invalid data offset rh_data={rh_data}")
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


def _tolerant(reader: Callable[..., Any], empty: Any) -> Callable[..., Any]:
    """``reader`` of an optional ``.DZX`` sidecar that warns and returns ``empty`` on failure."""

    def read(path: str, *args: Any, **kwargs: Any) -> Any:
        try:
            return reader(path, *args, **kwargs)
        except Exception as exc:  # xml, int() and index errors of a damaged sidecar
            warnings.warn(f"{path}: unreadable DZX marks ignored ({exc})", UserWarning, 2)
            return empty

    return read


_READGSSI_LOCK = threading.Lock()


@contextlib.contextmanager
def _guarded_readgssi() -> Iterator[Any]:
    """readgssi's ``dzt`` module with its sidecar parsing made safe and its output silenced.

    readgssi 0.0.22 parses a sibling ``.DZG`` on its own and crashes on real files (an empty
    altitude field), so that step is disabled (GPS is read by :mod:`alps_app.io.dzg`); a
    damaged ``.DZX`` (user marks) is ignored with a warning instead of failing the read. The
    module attributes are swapped for the duration of the call, under a lock so that reads
    from several threads (the GUI loads files in workers) never see each other's patches.
    """
    import pandas
    import readgssi.dzt as rdzt

    with _READGSSI_LOCK:
        yield from _patched(rdzt, pandas)


def _patched(rdzt: Any, pandas: Any) -> Iterator[Any]:
    originals = {name: getattr(rdzt, name) for name in ("readdzg", "get_user_marks", "get_picks")}
    rdzt.readdzg = lambda *args, **kwargs: pandas.DataFrame()
    rdzt.get_user_marks = _tolerant(originals["get_user_marks"], [])
    rdzt.get_picks = _tolerant(originals["get_picks"], {})
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            yield rdzt
    finally:
        for name, value in originals.items():
            setattr(rdzt, name, value)


def _frequency(value: Any) -> float | None:
    return float(value) if isinstance(value, int | float) and value > 0 else None


def _rate(value: Any) -> float | None:
    """A header rate (scans per metre or second), None when not recorded (0 or non-finite)."""
    value = float(value)
    return value if math.isfinite(value) and value > 0 else None


def _trace_times(header: dict[str, Any], n_traces: int) -> np.ndarray | None:
    created, sps = header.get("rhb_cdt"), _rate(header.get("rhf_sps", 0.0))
    if not isinstance(created, dt.datetime) or created.tzinfo is None or sps is None:
        return None
    return created.timestamp() + np.arange(n_traces) / sps


def _amplitudes(raw: np.ndarray, bits: int) -> np.ndarray:
    out = raw.astype(np.float32)
    if bits in (8, 16):
        out -= np.float32(2 ** (bits - 1))
    return out


def read_dzt(path: str | os.PathLike[str], channel: int = 0) -> Radargram:
    """Read one channel of a GSSI DZT file (and its GPS sidecar) as a :class:`Radargram`.

    Parameters
    ----------
    path
        The ``.DZT`` file.
    channel
        0-based channel of a multi-channel file.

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
    layout = read_dzt_layout(path)
    if not 0 <= channel < layout.n_channels:
        raise ALPSParameterError(
            f"{path}: channel {channel} requested, the file has {layout.n_channels} channel(s)"
        )
    try:
        with _guarded_readgssi() as rdzt:
            header, channels, _ = rdzt.readdzt(str(path), zero=[1] * MAX_CHANNELS)
    except (Exception, SystemExit) as exc:  # anything from struct.error to sys.exit()
        raise ALPSFormatError(path, f"readgssi cannot parse the header ({exc})") from exc
    data = _amplitudes(channels[channel], layout.bits)
    n_traces = data.shape[1]
    geo = geolocate_traces(path, n_traces)
    times = _times_from_gps(geo, header, n_traces)
    epsr = header.get("rhf_epsr", math.nan)
    clean = {k: v for k, v in header.items() if k not in _BLOB_KEYS}
    clean["amplitude_offset"] = 2 ** (layout.bits - 1) if layout.bits in (8, 16) else 0
    clean["gps_source"] = None if geo.source is None else str(geo.source)
    return Radargram(
        data=data,
        sample_interval_ns=layout.range_ns / layout.n_samples,
        permittivity=float(epsr) if 1.0 <= epsr <= 100.0 else DEFAULT_PERMITTIVITY,
        first_sample=1,
        frequency_mhz=_frequency(header["antfreq"][channel]),
        antenna=str(header["rh_ant"][channel] or ""),
        scans_per_m=_rate(header["rhf_spm"]),
        scans_per_s=_rate(header["rhf_sps"]),
        trace_time=times,
        lat=geo.lat,
        lon=geo.lon,
        elevation=geo.elevation,
        sources=(str(path),),
        header=json_safe(clean),
        channel=channel,
    )


def _times_from_gps(
    geo: TraceGeolocation, header: dict[str, Any], n_traces: int
) -> np.ndarray | None:
    """Per-trace POSIX times: GPS clock (dated by RMC or the DZT creation date), else header."""
    header_times = _trace_times(header, n_traces)
    if not np.isfinite(geo.time).any():
        return header_times
    if geo.time_has_date:
        return geo.time
    created = header.get("rhb_cdt")
    if isinstance(created, dt.datetime) and created.tzinfo is not None:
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
