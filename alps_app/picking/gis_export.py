"""GeoPackage and Shapefile exports of layer sets, written through pyogrio (GDAL).

Two layers, geometry in the chosen projected CRS (WGS84 longitude/latitude without one), the
CRS stored with them:

* ``picks`` (Point): one feature per traced pick: file, layer, name, trace, sample, twtt_ns,
  depth_m, distance_m, elevation_m, amplitude, low_confidence (and depth_sigma_m when the
  depth model has an uncertainty). A pick without a GPS position has a null geometry.
* ``isochrones`` (LineString): one feature per layer and file: file, layer, name, colour,
  mean/min/max depth, N, H, P, mode, n_picks; null geometry with fewer than two positions.

Several layer sets (the files of a transect) go into the same two layers, told apart by
``file``. A GeoPackage holds both layers in one file; a Shapefile holds one layer per file, so
``OUT.shp`` becomes ``OUT_picks.shp`` and ``OUT_isochrones.shp`` (with field names cut to the
ten characters dBase allows, see :data:`SHAPEFILE_NAMES`).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from alps_app.atomic import atomic_write
from alps_app.errors import ALPSParameterError
from alps_app.geodesy import WGS84, crs_code
from alps_app.picking.export import SIGMA_COLUMN, layer_properties, layer_table
from alps_app.picking.layers import LayerSet

if TYPE_CHECKING:
    import pyproj

PICK_FIELDS = (
    "file",
    "layer",
    "name",
    "trace",
    "sample",
    "twtt_ns",
    "depth_m",
    "distance_m",
    "elevation_m",
    "amplitude",
    "low_confidence",
)
"""Fields of the ``picks`` layer, in order (``depth_sigma_m`` follows when present)."""

ISOCHRONE_FIELDS = (
    "file",
    "layer",
    "name",
    "colour",
    "mean_depth_m",
    "min_depth_m",
    "max_depth_m",
    "N",
    "H",
    "P",
    "mode",
    "n_picks",
)
"""Fields of the ``isochrones`` layer, in order."""

SHAPEFILE_NAMES = {
    "elevation_m": "elev_m",
    "low_confidence": "low_conf",
    "mean_depth_m": "mean_dep_m",
    "min_depth_m": "min_dep_m",
    "max_depth_m": "max_dep_m",
    SIGMA_COLUMN: "dep_sig_m",
}
"""Shapefile (dBase) names of the fields longer than ten characters."""


def _file_name(layerset: LayerSet) -> str:
    return Path(layerset.ref.source).name


def _positions(
    lat: np.ndarray, lon: np.ndarray, crs: pyproj.CRS | None
) -> tuple[np.ndarray, np.ndarray]:
    if crs is None:
        return np.asarray(lon, float), np.asarray(lat, float)
    from alps_app.geodesy import project

    return project(crs, lat, lon)


def picks_features(
    layersets: Sequence[LayerSet], crs: pyproj.CRS | None
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """WKB points and field columns of the ``picks`` layer."""
    import shapely

    sigma = any(
        ls.depth_sigma_m(np.zeros(1), np.zeros(1, np.int64)) is not None for ls in layersets
    )
    names = (*PICK_FIELDS, *((SIGMA_COLUMN,) if sigma else ()))
    columns: dict[str, list[np.ndarray]] = {n: [] for n in names}
    xs, ys = [], []
    for ls in layersets:
        for layer in ls:
            table = layer_table(layer, ls)
            n = table["trace"].size
            table["file"] = np.full(n, _file_name(ls), dtype=object)
            table.setdefault(SIGMA_COLUMN, np.full(n, np.nan))
            for name in names:
                columns[name].append(table[name])
            x, y = _positions(table["lat"], table["lon"], crs)
            xs.append(x)
            ys.append(y)
    x, y = np.concatenate(xs or [np.zeros(0)]), np.concatenate(ys or [np.zeros(0)])
    geometry = shapely.points(x, y)
    geometry[~(np.isfinite(x) & np.isfinite(y))] = None
    fields = {
        name: np.concatenate(parts) if parts else np.zeros(0) for name, parts in columns.items()
    }
    for name in ("layer", "trace", "sample"):
        fields[name] = fields[name].astype(np.int64)
    fields["low_confidence"] = fields["low_confidence"].astype(bool)
    for name in ("file", "name"):
        fields[name] = fields[name].astype(object)
    return shapely.to_wkb(geometry), fields


def isochrone_features(
    layersets: Sequence[LayerSet], crs: pyproj.CRS | None
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """WKB line strings and field columns of the ``isochrones`` layer."""
    import shapely

    rows: list[dict[str, Any]] = []
    lines = []
    for ls in layersets:
        for layer in ls:
            table = layer_table(layer, ls)
            x, y = _positions(table["lat"], table["lon"], crs)
            ok = np.isfinite(x) & np.isfinite(y)
            lines.append(shapely.linestrings(x[ok], y[ok]) if ok.sum() >= 2 else None)
            properties = layer_properties(layer, table["depth_m"])
            properties["layer"] = properties.pop("id")
            rows.append({"file": _file_name(ls), **properties})
    fields = {}
    for name in ISOCHRONE_FIELDS:
        values = [r[name] for r in rows]
        if name in ("file", "name", "colour", "mode"):
            fields[name] = np.array(values, dtype=object)
        elif name.endswith("_depth_m"):
            fields[name] = np.array([np.nan if v is None else v for v in values], float)
        else:
            fields[name] = np.array(values, np.int64)
    return shapely.to_wkb(np.array(lines, dtype=object)), fields


def _write_layer(
    path: Path,
    driver: str,
    layer: str,
    geometry_type: str,
    features: tuple[np.ndarray, dict[str, np.ndarray]],
    crs: pyproj.CRS | None,
    rename: dict[str, str] | None = None,
) -> None:
    from pyogrio.raw import write

    geometry, fields = features
    if driver == "ESRI Shapefile":  # dBase has no boolean
        fields = {k: v.astype(np.int64) if v.dtype == bool else v for k, v in fields.items()}
    names = [(rename or {}).get(n, n) for n in fields]
    write(
        str(path),
        geometry,
        list(fields.values()),
        names,
        layer=layer,
        driver=driver,
        geometry_type=geometry_type,
        crs=(crs.to_wkt() if crs is not None else _wgs84_wkt()),
        append=path.exists() and driver == "GPKG",
    )


def _wgs84_wkt() -> str:
    import pyproj

    return pyproj.CRS.from_user_input(WGS84).to_wkt()


def shapefile_paths(path: str | os.PathLike[str]) -> tuple[Path, Path]:
    """The picks and isochrones Shapefiles written for ``path`` (``OUT.shp``)."""
    p = Path(path)
    return p.with_name(f"{p.stem}_picks.shp"), p.with_name(f"{p.stem}_isochrones.shp")


def _write_shapefiles(path: Path, picks: Any, lines: Any, crs: pyproj.CRS | None) -> Path:
    """Write both Shapefiles in a temporary folder beside ``path``, then move their files."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}."))
    try:
        targets = shapefile_paths(path)
        for target, layer, kind, features in zip(
            targets, ("picks", "isochrones"), ("Point", "LineString"), (picks, lines)
        ):
            _write_layer(
                tmp / target.name, "ESRI Shapefile", layer, kind, features, crs, SHAPEFILE_NAMES
            )
        for part in sorted(tmp.iterdir()):
            os.replace(part, path.parent / part.name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return targets[0]


def write_gis(
    path: str | os.PathLike[str], layersets: Sequence[LayerSet], crs: pyproj.CRS | None = None
) -> Path:
    """Write the ``picks`` and ``isochrones`` layers of ``layersets`` to a GeoPackage
    (``.gpkg``, atomically) or to two Shapefiles (``.shp``, see :func:`shapefile_paths`).

    Returns the GeoPackage, or the picks Shapefile.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".gpkg", ".shp"):
        raise ALPSParameterError(f"a GIS export ends in .gpkg or .shp, got {path.name!r}")
    picks = picks_features(layersets, crs)
    lines = isochrone_features(layersets, crs)
    if suffix == ".shp":
        return _write_shapefiles(path, picks, lines, crs)

    def write(tmp: Path) -> None:
        tmp.unlink()  # GDAL creates the GeoPackage itself
        _write_layer(tmp, "GPKG", "picks", "Point", picks, crs)
        _write_layer(tmp, "GPKG", "isochrones", "LineString", lines, crs)

    return atomic_write(path, write)


def transect_crs(layersets: Sequence[LayerSet], crs: str | None) -> pyproj.CRS | None:
    """The CRS ``crs`` names for the positions of all ``layersets`` together (None: WGS84)."""
    if crs is None:
        return None
    from alps_app.geodesy import resolve_crs

    lat = np.concatenate([ls.ref.latitudes() for ls in layersets])
    lon = np.concatenate([ls.ref.longitudes() for ls in layersets])
    return resolve_crs(crs, lat, lon)


def describe_crs(crs: pyproj.CRS | None) -> str:
    """``EPSG:NNNN`` of the geometry of a GIS export."""
    return WGS84 if crs is None else crs_code(crs)
