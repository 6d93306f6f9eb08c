"""Reading and writing GPR data: GSSI DZT/DZG, KML tracks, MATLAB, ALPS layer files, HDF5.

The entry points are :func:`read_radargram` for every supported radargram format and
:func:`read_gps` for GPS records. Everything here is free of Qt.
"""

from __future__ import annotations

import os
from collections.abc import Collection
from pathlib import Path

import numpy as np

from alps_app.errors import ALPSFormatError
from alps_app.io.radargram import ProcessingStep as ProcessingStep
from alps_app.io.radargram import Radargram
from alps_app.lazy_exports import lazy_exports

_EXPORTS = {
    "AlpsLayerFile": "alps_layers",
    "read_alps_layers": "alps_layers",
    "write_alps_layers": "alps_layers",
    "read_dzg": "dzg",
    "write_dzg": "dzg",
    "read_dzt": "dzt",
    "write_dzt": "dzt",
    "GpsTrack": "gps_track",
    "interpolate_to_traces": "gps_track",
    "read_radargram_group": "hdf5",
    "read_radargram_h5": "hdf5",
    "write_radargram_group": "hdf5",
    "write_radargram_h5": "hdf5",
    "read_kml_track": "kml",
    "read_mat_radargram": "matlab",
    "write_mat_radargram": "matlab",
}
"""Module of the package holding each re-exported name (imported when the name is first read,
so that reading one format does not import the libraries of all the others)."""

__getattr__, _exported = lazy_exports(__name__, _EXPORTS)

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

__all__ = sorted(
    [*_exported, "ProcessingStep", "Radargram", "read_gps", "read_radargram", "write_radargram"]
)


def _suffix(path: str | os.PathLike[str], known: Collection[str]) -> str:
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
        from alps_app.io.dzt import write_dzt

        write_dzt(path, rg)
    elif suffix == ".mat":
        from alps_app.io.matlab import write_mat_radargram

        write_mat_radargram(path, rg)
    elif RADARGRAM_SUFFIXES[suffix] == "SEG-Y":
        from alps_app.io.segy import write_segy

        write_segy(path, rg)
    else:
        from alps_app.io.hdf5 import write_radargram_h5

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
    if suffix == ".dzg":
        from alps_app.io.dzg import read_dzg

        return read_dzg(path).as_tuple()
    from alps_app.io.kml import read_kml_track

    track = read_kml_track(path)
    return track.as_tuple()
