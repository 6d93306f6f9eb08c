"""Reading and writing GPR data: GSSI DZT/DZG, KML tracks, MATLAB, ALPS layer files, HDF5.

The entry points are :func:`read_radargram` for every supported radargram format and
:func:`read_gps` for GPS records. Everything here is free of Qt.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from alps_app.errors import ALPSFormatError
from alps_app.io.alps_layers import AlpsLayerFile, read_alps_layers, write_alps_layers
from alps_app.io.dzg import read_dzg, write_dzg
from alps_app.io.dzt import read_dzt, write_dzt
from alps_app.io.gps_track import GpsTrack, interpolate_to_traces
from alps_app.io.hdf5 import (
    read_radargram_group,
    read_radargram_h5,
    write_radargram_group,
    write_radargram_h5,
)
from alps_app.io.kml import read_kml_track
from alps_app.io.matlab import read_mat_radargram, write_mat_radargram
from alps_app.io.radargram import ProcessingStep, Radargram

RADARGRAM_SUFFIXES = {
    ".dzt": "GSSI DZT",
    ".mat": "MATLAB",
    ".h5": "HDF5",
    ".hdf5": "HDF5",
    ".sgy": "SEG-Y",
    ".segy": "SEG-Y",
}
"""Radargram file suffixes (lower case) that :func:`write_radargram` writes."""

GPS_SUFFIXES = (".dzg", ".kml")

__all__ = [
    "AlpsLayerFile",
    "GpsTrack",
    "ProcessingStep",
    "Radargram",
    "interpolate_to_traces",
    "read_alps_layers",
    "read_dzg",
    "read_dzt",
    "read_gps",
    "read_kml_track",
    "read_mat_radargram",
    "read_radargram",
    "read_radargram_group",
    "read_radargram_h5",
    "write_alps_layers",
    "write_dzg",
    "write_dzt",
    "write_mat_radargram",
    "write_radargram",
    "write_radargram_group",
    "write_radargram_h5",
]


def _suffix(path: str | os.PathLike[str], known: object) -> str:
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in known:
        raise ALPSFormatError(path, f"unsupported file type {p.suffix or '(none)'!r}")
    if not p.is_file():
        raise ALPSFormatError(path, "no such file")
    return suffix


def read_radargram(
    path: str | os.PathLike[str],
    channel: int = 0,
    line: int = 0,
    component: str | None = None,
) -> Radargram:
    """Read a radargram of any supported format (chosen by content, then by suffix).

    Formats: GSSI ``.DZT``, MATLAB ``.mat`` (a matrix, ImpDAR, CReSIS echograms; v5 and v7.3),
    HDF5 (ALPS, BSI IceRadar, gprMax, CReSIS netCDF), MALA ``.rd3``/``.rd7`` + ``.rad``,
    pulseEKKO ``.HD``/``.DT1`` and SEG-Y (see :mod:`alps_app.io.formats`).

    Parameters
    ----------
    path
        The file; the suffix is matched case-insensitively.
    channel
        Channel of a multi-channel DZT or of a dual-channel BSI receiver.
    line
        Line of a BSI file or receiver of a gprMax file (0-based).
    component
        Field component of a gprMax file (``Ez`` by default).

    Raises
    ------
    ALPSFormatError
        Unknown suffix, missing file, content that is not a valid file of that type, or a
        valid file of a layout ALPS does not read.
    ALPSParameterError
        ``channel``, ``line`` or ``component`` not in the file.
    """
    from alps_app.io.formats import read_radargram_and_format

    return read_radargram_and_format(path, channel, line, component)[0]


def write_radargram(path: str | os.PathLike[str], rg: Radargram) -> None:
    """Write ``rg`` as DZT (16 bit, with DZG when positioned), MATLAB, HDF5 or SEG-Y by suffix."""
    suffix = Path(path).suffix.lower()
    if suffix not in RADARGRAM_SUFFIXES:
        raise ALPSFormatError(path, f"unsupported file type {Path(path).suffix or '(none)'!r}")
    if suffix == ".dzt":
        write_dzt(path, rg)
    elif suffix == ".mat":
        write_mat_radargram(path, rg)
    elif RADARGRAM_SUFFIXES[suffix] == "SEG-Y":
        from alps_app.io.segy import write_segy

        write_segy(path, rg)
    else:
        write_radargram_h5(path, rg)


def read_gps(
    path: str | os.PathLike[str],
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Read a ``.DZG`` or ``.KML`` GPS record.

    Returns
    -------
    index, lat, lon, elevation
        Scan number (DZG) or vertex number (KML) of each fix, decimal degrees, and metres
        (NaN where the record has no altitude).

    Raises
    ------
    ALPSFormatError
        Unknown suffix, missing file or malformed content.
    """
    suffix = _suffix(path, GPS_SUFFIXES)
    track = read_dzg(path) if suffix == ".dzg" else read_kml_track(path)
    return track.as_tuple()
