"""Blue Systems Integration (BSI) IceRadar HDF5 files: several lines per file.

Layout (as written by BSI IceRadar, documented by the IceRadar manual and irlib):

* one group per line, ``line_K`` (K = 0, 1, ...), each with one group per trace,
  ``location_M``, holding ``datacapture_C/echogram_C``: a 1-D dataset of the samples of
  channel ``C`` (0, or 1 for the amplified channel of dual-channel receivers);
* attributes of each echogram, XML text of LabVIEW clusters (``<Name>..</Name><Val>..</Val>``):
  the digitizer settings (``Digitizer-MetaData_xml``, ``DigitizerMetaData_xml`` in older
  files: ``Sample Rate`` in Hz, ``relativeInitialX``, the time of the first sample relative to
  the trigger in s) and the GPS fix (``GPS Cluster- MetaData_xml`` or ``GPSData_xml``:
  ``GPS_timestamp_UTC`` as ``hhmmss.s``, latitude and longitude as NMEA ``ddmm.mmmm`` named
  ``Lat_N``/``Lat_S``/``Lat`` (signed) and ``Long_ W``/``Long_ E``/``Long`` (signed),
  ``Alt_asl_m``, ``GPS Fix valid``);
* the survey date: the HDF5 comment of ``location_0`` (``location_0[delimiter][delimiter]
  M/D/YYYY h:mm:ss PM``) or its ``CreationTimestamp`` attribute (``D/M/YYYY ...``).

Traces without a valid fix get NaN positions. When traces of a line differ in length (the
settings were changed while recording) the shorter ones are padded with zeros (noted in the
header). Time zero is the row of the trigger, ``-relativeInitialX / dt``.
"""

from __future__ import annotations

import datetime as dt
import math
import re
from typing import Any

import h5py
import numpy as np

from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.radargram import Radargram

_PAIR = re.compile(r"<Name>([^<]*)</Name>\s*<Val>([^<]*)</Val>")


def _norm(name: str) -> str:
    return re.sub(r"[^a-z0-9]", "", name.lower())


def _text(value: Any) -> str:
    return value.decode("utf-8", errors="replace") if isinstance(value, bytes) else str(value)


def xml_values(xml: str) -> dict[str, str]:
    """The ``Name -> Val`` pairs of a LabVIEW XML cluster, names lower case without spaces."""
    return {_norm(k): v.strip() for k, v in _PAIR.findall(xml)}


def _attr_xml(attrs: h5py.AttributeManager, *names: str) -> dict[str, str]:
    wanted = {_norm(n) for n in names}
    for key in attrs:
        if _norm(key) in wanted:
            return xml_values(_text(attrs[key]))
    return {}


def _float(values: dict[str, str], *names: str) -> float:
    for name in names:
        try:
            return float(values[_norm(name)])
        except (KeyError, ValueError):
            continue
    return math.nan


def _nmea_degrees(value: float) -> float:
    """Decimal degrees of a signed NMEA ``dddmm.mmmm`` value (NaN when invalid)."""
    if not math.isfinite(value):
        return math.nan
    raw = abs(value)
    degrees = math.floor(raw / 100.0)
    minutes = raw - 100.0 * degrees
    return math.copysign(degrees + minutes / 60.0, value) if minutes < 60.0 else math.nan


def _fix(gps: dict[str, str]) -> tuple[float, float, float, float]:
    """``(lat, lon, elevation, seconds of day)`` of one GPS cluster, NaN where unknown."""
    valid = _float(gps, "GPS Fix valid", "GPSFixValid")
    if not gps or valid == 0:
        return (math.nan,) * 4
    lat = _nmea_degrees(_float(gps, "Lat", "Lat_N"))
    if not math.isfinite(lat):
        lat = -_nmea_degrees(_float(gps, "Lat_S"))
    lon = _nmea_degrees(_float(gps, "Long", "Long_E"))
    if not math.isfinite(lon):
        lon = -_nmea_degrees(_float(gps, "Long_W"))
    if not (abs(lat) <= 90 and abs(lon) <= 180):
        lat = lon = math.nan
    hhmmss = _float(gps, "GPS_timestamp_UTC", "GPSTimestamp_UTC")
    tod = math.nan
    if 0 <= hhmmss < 240000:
        h, rest = divmod(hhmmss, 10000)
        m, s = divmod(rest, 100)
        tod = 3600 * h + 60 * m + s if m < 60 and s < 61 else math.nan
    return lat, lon, _float(gps, "Alt_asl_m", "Alt_ASL_m"), tod


def _survey_midnight(location0: h5py.Group) -> float | None:
    """POSIX time of midnight UTC of the day the line was recorded, None when unknown."""
    try:
        comment = h5py.h5g.open(location0.id, b".").get_comment(b".").decode("utf-8", "replace")
    except Exception:  # no comment, or a comment HDF5 cannot read
        comment = ""
    candidates = []
    m = re.search(r"(\d{1,2})/(\d{1,2})/(\d{4})", comment)
    if m:
        candidates.append((int(m.group(3)), int(m.group(1)), int(m.group(2))))
    m = re.search(
        r"(\d{1,2})/(\d{1,2})/(\d{4})", _text(location0.attrs.get("CreationTimestamp", ""))
    )
    if m:
        candidates.append((int(m.group(3)), int(m.group(2)), int(m.group(1))))
    for year, month, day in candidates:
        try:
            return dt.datetime(year, month, day, tzinfo=dt.UTC).timestamp()
        except ValueError:
            continue
    return None


def _numbered(group: h5py.Group, prefix: str) -> list[str]:
    found = []
    for key in group:
        m = re.fullmatch(rf"{prefix}_(\d+)", key)
        if m and isinstance(group[key], h5py.Group):
            found.append((int(m.group(1)), key))
    return [key for _, key in sorted(found)]


def bsi_lines(f: h5py.File) -> list[str]:
    """Names of the line groups of an open BSI file, in line order."""
    return _numbered(f, "line")


def read_bsi_file(f: h5py.File, line: int = 0, channel: int = 0) -> Radargram:
    """Read line number ``line`` (0-based position among the ``line_K`` groups) of an open file.

    Raises
    ------
    ALPSParameterError
        ``line`` or ``channel`` not in the file.
    ALPSFormatError
        A line without traces, an echogram that is not 1-D numeric, no sample rate.
    """
    path = f.filename
    lines = bsi_lines(f)
    if not 0 <= line < len(lines):
        raise ALPSParameterError(f"{path}: line {line} not in the file (lines 0..{len(lines) - 1})")
    group = f[lines[line]]
    locations = _numbered(group, "location")
    if not locations:
        raise ALPSFormatError(f"{path}:{group.name}", "line without traces")
    where = f"datacapture_{channel}/echogram_{channel}"
    traces, fixes = [], []
    digitizer: dict[str, str] = {}
    for name in locations:
        if where not in group[name]:
            raise ALPSParameterError(
                f"{path}: channel {channel} not recorded ({name} has no {where})"
            )
        echogram = group[name][where]
        if not isinstance(echogram, h5py.Dataset) or echogram.ndim != 1:
            raise ALPSFormatError(f"{path}:{echogram.name}", "echogram is not a 1-D dataset")
        if echogram.dtype.kind not in "biuf":
            raise ALPSFormatError(f"{path}:{echogram.name}", "echogram is not numeric")
        traces.append(np.asarray(echogram[()], dtype=np.float32))
        digitizer = digitizer or _attr_xml(echogram.attrs, "Digitizer-MetaData_xml")
        fixes.append(_fix(_attr_xml(echogram.attrs, "GPS Cluster- MetaData_xml", "GPSData_xml")))
    rate = _float(digitizer, "Sample Rate", "SampleRate")
    if not 0 < rate < 1e13:
        step = _float(digitizer, "xIncrement")
        rate = 1.0 / step if 0 < step < 1 else math.nan
    if not math.isfinite(rate):
        raise ALPSFormatError(f"{path}:{group.name}", "no sample rate in the digitizer metadata")
    dt_ns = 1e9 / rate
    n_samples = max(t.size for t in traces)
    data = np.zeros((n_samples, len(traces)), dtype=np.float32)
    for j, t in enumerate(traces):
        data[: t.size, j] = t
    if not np.isfinite(data).all():
        raise ALPSFormatError(f"{path}:{group.name}", "echograms hold non-finite values")
    lat, lon, elevation, tod = (np.array(v, dtype=float) for v in zip(*fixes))
    if np.isfinite(tod).sum() > 1:
        ok = np.isfinite(tod)
        tod[ok] += 86400.0 * np.concatenate([[0], np.cumsum(np.diff(tod[ok]) < -43200.0)])
    midnight = _survey_midnight(group[locations[0]])
    x0_s = _float(digitizer, "relativeInitialX")
    header: dict[str, Any] = {
        "format": "BSI IceRadar HDF5",
        "line": lines[line],
        "lines": lines,
        "stacking": _float(digitizer, "Stacking"),
    }
    if any(t.size != n_samples for t in traces):
        header["note"] = f"traces of {lines[line]} differ in length; padded with zeros"
    return Radargram(
        data=data,
        sample_interval_ns=dt_ns,
        time_zero_sample=-x0_s * 1e9 / dt_ns if math.isfinite(x0_s) else 0.0,
        trace_time=None if midnight is None else midnight + tod,
        lat=lat,
        lon=lon,
        elevation=elevation,
        sources=(str(path),),
        header=header,
        channel=channel,
    )
