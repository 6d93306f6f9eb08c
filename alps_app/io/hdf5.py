"""The native HDF5 format of a (processed) radargram.

A radargram is one HDF5 group (the file root for a ``.h5`` radargram file, or a sub-group of
a picking session file):

* attributes ``format = "alps-radargram"`` and ``format_version`` (:data:`FORMAT_VERSION`);
  ``sample_interval_ns``, ``time_zero_sample``, ``permittivity``, ``first_sample``,
  ``channel``, ``antenna``, ``frequency_mhz``, ``scans_per_m``, ``scans_per_s`` (NaN for
  unknown); ``sources``, ``header`` and ``history`` as JSON text (the history is a list of
  ``{"name", "params"}``);
* dataset ``data``: float32 ``[sample, trace]``, chunked, gzip-compressed with shuffle;
* datasets ``trace_time``, ``lat``, ``lon``, ``elevation``, ``distance`` when present.
"""

from __future__ import annotations

import json
import math
import os
from typing import Any

import h5py
import numpy as np

from alps_app.checked_hdf5 import create_dataset, create_file, open_file
from alps_app.errors import ALPSFormatError
from alps_app.io.jsonable import json_safe
from alps_app.io.radargram import ProcessingStep, Radargram

FORMAT_NAME = "alps-radargram"
FORMAT_VERSION = 1
PER_TRACE = ("trace_time", "lat", "lon", "elevation", "distance")
_CHUNK = (512, 256)


def _optional(value: float | None) -> float:
    return math.nan if value is None else float(value)


def write_radargram_group(group: h5py.Group, rg: Radargram) -> None:
    """Store ``rg`` in ``group`` (which should be empty) in the layout of the module docstring."""
    a = group.attrs
    a["format"] = FORMAT_NAME
    a["format_version"] = FORMAT_VERSION
    a["sample_interval_ns"] = float(rg.sample_interval_ns)
    a["time_zero_sample"] = float(rg.time_zero_sample)
    a["permittivity"] = float(rg.permittivity)
    a["first_sample"] = int(rg.first_sample)
    a["channel"] = int(rg.channel)
    a["antenna"] = rg.antenna
    a["frequency_mhz"] = _optional(rg.frequency_mhz)
    a["scans_per_m"] = _optional(rg.scans_per_m)
    a["scans_per_s"] = _optional(rg.scans_per_s)
    a["sources"] = json.dumps(list(rg.sources))
    a["header"] = json.dumps(json_safe(rg.header))
    a["history"] = json.dumps([json_safe(s.to_dict()) for s in rg.history])
    chunks = tuple(min(c, n) for c, n in zip(_CHUNK, rg.data.shape)) if rg.data.size else None
    create_dataset(
        group,
        "data",
        rg.data,
        chunks=chunks,
        compression="gzip" if chunks else None,
        compression_opts=1 if chunks else None,
        shuffle=bool(chunks),
    )
    for name in PER_TRACE:
        value = getattr(rg, name)
        if value is not None:
            create_dataset(group, name, np.asarray(value, dtype=float))


def _attr(group: h5py.Group, name: str) -> Any:
    if name not in group.attrs:
        raise KeyError(f"missing attribute {name!r}")
    value = group.attrs[name]
    return value.decode() if isinstance(value, bytes) else value


def _maybe(value: Any) -> float | None:
    value = float(value)
    return None if math.isnan(value) else value


def read_radargram_group(group: h5py.Group) -> Radargram:
    """Read a radargram stored by :func:`write_radargram_group`.

    Raises
    ------
    ALPSFormatError
        The group is not an ALPS radargram, has a newer format version, holds non-finite
        amplitudes, or is damaged.
    """
    where = f"{group.file.filename}:{group.name}"
    try:
        if _attr(group, "format") != FORMAT_NAME:
            raise ALPSFormatError(where, f"not an {FORMAT_NAME} group")
        version = int(_attr(group, "format_version"))
        if version > FORMAT_VERSION:
            raise ALPSFormatError(
                where, f"format version {version} is newer than supported ({FORMAT_VERSION})"
            )
        data = group["data"][()]
        if not np.isfinite(data).all():
            raise ALPSFormatError(where, "the radargram data hold non-finite values")
        per_trace = {n: group[n][()] for n in PER_TRACE if n in group}
        return Radargram(
            data=data,
            sample_interval_ns=float(_attr(group, "sample_interval_ns")),
            time_zero_sample=float(_attr(group, "time_zero_sample")),
            permittivity=float(_attr(group, "permittivity")),
            first_sample=int(_attr(group, "first_sample")),
            channel=int(_attr(group, "channel")),
            antenna=str(_attr(group, "antenna")),
            frequency_mhz=_maybe(_attr(group, "frequency_mhz")),
            scans_per_m=_maybe(_attr(group, "scans_per_m")),
            scans_per_s=_maybe(_attr(group, "scans_per_s")),
            sources=tuple(json.loads(_attr(group, "sources"))),
            header=json.loads(_attr(group, "header")),
            history=tuple(ProcessingStep.from_dict(d) for d in json.loads(_attr(group, "history"))),
            **per_trace,
        )
    except ALPSFormatError:
        raise
    except Exception as exc:  # h5py, json and Radargram validation errors of a damaged group
        reason = f"damaged radargram group ({type(exc).__name__}: {exc})"
        raise ALPSFormatError(where, reason) from exc


def write_radargram_h5(path: str | os.PathLike[str], rg: Radargram) -> None:
    """Write ``rg`` as an HDF5 radargram file (root group layout), replacing ``path`` atomically."""
    with create_file(path) as f:
        write_radargram_group(f, rg)


def read_radargram_h5(path: str | os.PathLike[str]) -> Radargram:
    """Read an HDF5 radargram file written by :func:`write_radargram_h5`.

    Raises
    ------
    ALPSFormatError
        Not an HDF5 file, truncated or corrupted, or not an ALPS radargram.
    """
    try:
        f = open_file(path)
    except OSError as exc:
        raise ALPSFormatError(path, f"not a readable HDF5 file ({exc})") from exc
    with f:
        return read_radargram_group(f)
