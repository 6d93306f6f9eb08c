"""MATLAB ``.mat`` files: variable loading (v5 through scipy, v7.3 through h5py) and radargrams.

A MATLAB radargram is a 2-D numeric matrix ``[sample, trace]`` holding whole traces
(``first_sample = 0`` unless a ``first_sample`` scalar says otherwise). The matrix is the
variable named ``data``, ``samp`` or ``radargram`` (any letter case), else the largest 2-D
numeric matrix of the file. Optional variables: ``latlon`` (traces x 2, decimal degrees) or
``lat`` and ``lon``; ``elevation`` (m); ``sample_interval_ns`` (else ``range_ns`` divided by
the sample count, else 1 ns so that the time axis counts samples); ``permittivity``;
``history`` (JSON text written by :func:`write_mat_radargram`).
"""

from __future__ import annotations

import io
import json
import os
import struct
import zlib
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from alps_app.atomic import atomic_target
from alps_app.checked_hdf5 import open_file
from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.mat5_check import check_mat5
from alps_app.io.radargram import (
    MAX_FIRST_SAMPLE,
    PERMITTIVITY_RANGE,
    SAMPLE_INTERVAL_RANGE_NS,
    ProcessingStep,
    Radargram,
    TracePositions,
    physical_value,
)

DATA_NAMES = ("data", "samp", "radargram")
"""Variable names taken as the radargram matrix, in order of preference."""


def _load_v73(path: Path) -> dict[str, Any]:
    import h5py

    out: dict[str, Any] = {}
    with open_file(path) as f:
        for name, item in f.items():
            if not isinstance(item, h5py.Dataset) or name.startswith("#"):
                continue
            value = item[()]
            cls = item.attrs.get("MATLAB_class", b"")
            cls = cls.decode() if isinstance(cls, bytes) else str(cls)
            if cls == "char":
                out[name] = "".join(chr(c) for c in np.asarray(value).ravel(order="F"))
            elif isinstance(value, np.ndarray) and value.dtype.kind in "biuf":
                out[name] = value.T
    return out


def _load_v5(path: Path) -> dict[str, Any]:
    import scipy.io

    check_mat5(path)  # scipy crashes on some damaged tags instead of raising
    raw = scipy.io.loadmat(path, squeeze_me=False, mat_dtype=False)
    out: dict[str, Any] = {}
    for name, value in raw.items():
        if name.startswith("__") or not isinstance(value, np.ndarray):
            continue
        if value.dtype.kind == "U":
            out[name] = "".join(str(s) for s in value.ravel())
        elif value.dtype.kind in "biuf":
            out[name] = value
    return out


def load_mat_variables(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Numeric arrays and strings of a MATLAB file, by variable name.

    MATLAB v4/v5/v7 files are read with :func:`scipy.io.loadmat`, v7.3 (HDF5) files with h5py
    (transposed back to MATLAB's row/column order). Structs, cells and objects are skipped.

    Raises
    ------
    ALPSFormatError
        Missing, empty, truncated or corrupted file.
    """
    import h5py

    p = Path(path)
    try:
        if p.stat().st_size == 0:
            raise ALPSFormatError(path, "empty file")
        loader = _load_v73 if h5py.is_hdf5(p) else _load_v5
        return loader(p)
    except ALPSFormatError:
        raise
    except OSError as exc:
        raise ALPSFormatError(path, f"cannot read MATLAB file ({exc})") from exc
    except Exception as exc:  # scipy/h5py raise ValueError, TypeError, zlib.error, ...
        reason = f"not a readable MATLAB file ({type(exc).__name__}: {exc})"
        raise ALPSFormatError(path, reason) from exc


def _radargram_matrix(path: str | os.PathLike[str], variables: dict[str, Any]) -> str:
    lower = {k.lower(): k for k in variables}
    for name in DATA_NAMES:
        key = lower.get(name)
        if key is not None and np.ndim(variables[key]) == 2:
            return key
    matrices = [
        (np.size(v), k)
        for k, v in variables.items()
        if isinstance(v, np.ndarray) and v.ndim == 2 and min(v.shape) > 1
    ]
    if not matrices:
        found = ", ".join(sorted(variables)) or "none"
        raise ALPSFormatError(
            path,
            f"not a format ALPS reads: a MATLAB file without a 2-D numeric matrix "
            f"(numeric/text variables found: {found})",
        )
    return max(matrices)[1]


def _scalar(variables: dict[str, Any], name: str) -> float | None:
    value = variables.get(name)
    if (
        isinstance(value, np.ndarray)
        and value.size == 1
        and value.dtype.kind in "iuf"
        and np.isfinite(value).all()
    ):
        return float(value.ravel()[0])
    return None


def _checked(
    path: str | os.PathLike[str], name: str, value: float | None, low: float, high: float
) -> float | None:
    """``value`` of the variable ``name`` when in ``[low, high]``; a format error otherwise."""
    if value is None:
        return None
    try:
        return physical_value(name, value, low, high)
    except ALPSParameterError as exc:
        raise ALPSFormatError(path, str(exc)) from None


def _per_trace(
    path: str | os.PathLike[str], variables: dict[str, Any], n_traces: int
) -> TracePositions:
    out = TracePositions(lat=None, lon=None, elevation=None)
    latlon = variables.get("latlon")
    if isinstance(latlon, np.ndarray) and latlon.size:
        if latlon.ndim != 2 or latlon.shape[1] != 2 or latlon.shape[0] != n_traces:
            raise ALPSFormatError(
                path, f"latlon has shape {latlon.shape}, expected ({n_traces}, 2)"
            )
        out["lat"], out["lon"] = latlon[:, 0].astype(float), latlon[:, 1].astype(float)
    for name in ("lat", "lon", "elevation"):
        value = variables.get(name)
        if out[name] is None and isinstance(value, np.ndarray) and value.size:
            if value.size != n_traces:
                raise ALPSFormatError(path, f"{name} has {value.size} values for {n_traces} traces")
            out[name] = value.astype(float).ravel()
    return out


def _history(path: str | os.PathLike[str], text: Any) -> tuple[ProcessingStep, ...]:
    if not isinstance(text, str) or not text:
        return ()
    try:
        return tuple(ProcessingStep.from_dict(d) for d in json.loads(text))
    except (ValueError, TypeError, KeyError) as exc:
        raise ALPSFormatError(path, f"unreadable processing history ({exc})") from exc


def read_mat_radargram(path: str | os.PathLike[str]) -> Radargram:
    """Read a radargram matrix (and optional positions) from a MATLAB file.

    Raises
    ------
    ALPSFormatError
        Unreadable file, an ALPS layer file, no 2-D matrix, or per-trace arrays that do not
        match the traces.
    """
    return radargram_from_variables(path, load_mat_variables(path))


def radargram_from_variables(path: str | os.PathLike[str], variables: dict[str, Any]) -> Radargram:
    """The radargram matrix of the variables of a MATLAB file (see :func:`read_mat_radargram`)."""
    if "final_layers" in variables:
        raise ALPSFormatError(path, "this is an ALPS layer file, not a radargram")
    key = _radargram_matrix(path, variables)
    data = np.asarray(variables[key], dtype=np.float32)
    if data.size == 0 or not np.isfinite(data).all():
        raise ALPSFormatError(path, f"variable {key!r} is empty or holds non-finite values")
    n_samples, n_traces = data.shape
    low, high = SAMPLE_INTERVAL_RANGE_NS
    dt_ns = _checked(
        path, "sample_interval_ns", _scalar(variables, "sample_interval_ns"), low, high
    )
    range_ns = _checked(path, "range_ns", _scalar(variables, "range_ns"), 0.0, high * n_samples)
    if dt_ns is None and range_ns is not None and range_ns > 0:
        dt_ns = _checked(path, "range_ns / samples", range_ns / n_samples, low, high)
    if dt_ns is None:
        dt_ns = 1.0
    eps = _checked(
        path, "permittivity", _scalar(variables, "permittivity"), 0.0, PERMITTIVITY_RANGE[1]
    )
    first = _checked(path, "first_sample", _scalar(variables, "first_sample"), 0, MAX_FIRST_SAMPLE)
    return Radargram(
        data=data,
        sample_interval_ns=dt_ns,
        permittivity=eps if eps is not None and eps >= 1.0 else 2.0,
        first_sample=int(first) if first is not None and first >= 0 else 0,
        sources=(str(path),),
        history=_history(path, variables.get("history")),
        header={"variable": key, "variables": sorted(variables)},
        **_per_trace(path, variables, n_traces),
    )


MAT_HEADER_BYTES = 128
"""Length of the descriptive header of a MATLAB v5 file."""

MI_COMPRESSED = 15
"""Data type of a zlib-compressed element of a MATLAB v5 file (MAT-file format, table 1-1)."""

_COMPRESS_CHUNK_BYTES = 1 << 22


def _write_compressed_element(fh: BinaryIO, element: memoryview) -> None:
    """Append ``element`` (a complete uncompressed data element) as a compressed element.

    The element is compressed in pieces of :data:`_COMPRESS_CHUNK_BYTES`, so that Ctrl-C
    stops a large write within a fraction of a second (one ``zlib.compress`` of a whole
    radargram ignores it for a minute); its byte count is written once known.
    """
    tag_at = fh.tell()
    fh.write(struct.pack("=II", MI_COMPRESSED, 0))
    compressor = zlib.compressobj()
    size = 0
    for start in range(0, len(element), _COMPRESS_CHUNK_BYTES):
        piece = compressor.compress(element[start : start + _COMPRESS_CHUNK_BYTES])
        size += fh.write(piece)
    size += fh.write(compressor.flush())
    if size >= 2**32:
        raise ALPSParameterError("the radargram is too large for a MATLAB v5 file (4 GiB)")
    end = fh.tell()
    fh.seek(tag_at)
    fh.write(struct.pack("=II", MI_COMPRESSED, size))
    fh.seek(end)


def write_mat_radargram(path: str | os.PathLike[str], rg: Radargram) -> None:
    """Write ``rg`` as a MATLAB v5 file that :func:`read_mat_radargram` and MATLAB read.

    Variables: ``data`` (single, samples x traces), ``sample_interval_ns``, ``permittivity``,
    ``first_sample``, ``history`` (JSON text) and, when positions exist, ``latlon`` (traces x 2)
    and ``elevation``, each a compressed element. The data element is laid out by
    :func:`scipy.io.savemat` and compressed here in pieces (:func:`_write_compressed_element`),
    so the write can be interrupted.
    """
    import scipy.io

    variables: dict[str, Any] = {
        "sample_interval_ns": float(rg.sample_interval_ns),
        "permittivity": float(rg.permittivity),
        "first_sample": float(rg.first_sample),
        "history": json.dumps([s.to_dict() for s in rg.history]),
    }
    if rg.lat is not None and rg.lon is not None:
        variables["latlon"] = np.column_stack([rg.lat, rg.lon])
    if rg.elevation is not None:
        variables["elevation"] = rg.elevation[:, None]
    options = {"format": "5", "oned_as": "column"}
    head = io.BytesIO()
    scipy.io.savemat(head, variables, do_compression=True, **options)
    matrix = io.BytesIO()
    scipy.io.savemat(matrix, {"data": rg.data}, do_compression=False, **options)
    with (
        atomic_target(path) as tmp,
        open(tmp, "wb") as fh,
        head.getbuffer() as small,
        matrix.getbuffer() as element,
    ):
        fh.write(small[:MAT_HEADER_BYTES])
        _write_compressed_element(fh, element[MAT_HEADER_BYTES:])
        fh.write(small[MAT_HEADER_BYTES:])
