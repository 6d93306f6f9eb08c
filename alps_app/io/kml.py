"""KML ``LineString`` tracks (``lon,lat[,alt]`` tuples), as written beside ALPS radargrams."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from alps_app.errors import ALPSFormatError
from alps_app.io.gps_track import GpsTrack


def _local(tag: str) -> str:
    """Element name without its XML namespace (KML 2.1, 2.2, Google extensions, or none)."""
    return tag.rsplit("}", 1)[-1]


def _parse_coordinates(path: str | os.PathLike[str], text: str) -> np.ndarray:
    rows = []
    for token in text.split():
        parts = token.split(",")
        if len(parts) not in (2, 3):
            raise ALPSFormatError(path, f"bad KML coordinate tuple {token[:40]!r}")
        try:
            values = [float(p) for p in parts]
        except ValueError as exc:
            raise ALPSFormatError(path, f"bad KML coordinate tuple {token[:40]!r}") from exc
        rows.append(values + [np.nan] * (3 - len(values)))
    return np.array(rows, dtype=float).reshape(-1, 3)


def read_kml_track(path: str | os.PathLike[str]) -> GpsTrack:
    """Read the vertices of every ``LineString`` of a KML file, in document order.

    Parameters
    ----------
    path
        The KML file (any KML namespace, or none).

    Returns
    -------
    GpsTrack
        ``index`` is the vertex number (0, 1, ...), ``lat``/``lon`` in decimal degrees,
        ``elevation`` the altitude (m, NaN where absent), ``time`` NaN.

    Raises
    ------
    ALPSFormatError
        Unreadable or malformed XML, no ``LineString``, bad or out-of-range coordinates.
    """
    try:
        root = ET.fromstring(Path(path).read_bytes())
    except OSError as exc:
        raise ALPSFormatError(path, f"cannot read KML file ({exc.strerror})") from exc
    except ET.ParseError as exc:
        raise ALPSFormatError(path, f"malformed KML/XML ({exc})") from exc
    blocks = [
        coords.text or ""
        for line in root.iter()
        if _local(line.tag) == "LineString"
        for coords in line
        if _local(coords.tag) == "coordinates"
    ]
    if not blocks:
        raise ALPSFormatError(path, "no LineString with coordinates in the KML file")
    xyz = np.concatenate([_parse_coordinates(path, b) for b in blocks])
    if xyz.shape[0] == 0:
        raise ALPSFormatError(path, "the KML LineString has no coordinates")
    lon, lat, alt = xyz.T
    if not (np.all(np.abs(lat) <= 90) and np.all(np.abs(lon) <= 180)):
        raise ALPSFormatError(path, "KML coordinates out of range (expected lon,lat in degrees)")
    n = lat.size
    return GpsTrack(np.arange(n, dtype=float), lat, lon, alt, np.full(n, np.nan))
