"""A quick map (PNG) of a GeoPackage/Shapefile written by :mod:`alps_app.picking.gis_export`.

The ``isochrones`` lines are drawn as the tracks of the files and the picks of one layer name
are coloured by ``depth_m`` (m), in the CRS of the file (x/y in metres, or longitude/latitude
for WGS84). The layers are read with pyogrio as arrays (no geopandas needed) and drawn with
matplotlib's Agg backend, so it runs headless.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from alps_app.atomic import atomic_write
from alps_app.errors import ALPSFormatError, ALPSParameterError


def _read(path: Path, layer: str) -> tuple[dict, np.ndarray, dict[str, np.ndarray]]:
    import pyogrio
    import shapely
    from pyogrio.raw import read

    try:
        meta, _, wkb, values = read(str(path), layer=layer)
    except (pyogrio.errors.DataSourceError, pyogrio.errors.DataLayerError) as exc:
        raise ALPSFormatError(path, f"no {layer!r} layer of an ALPS GIS export ({exc})") from exc
    return meta, shapely.from_wkb(wkb), dict(zip(meta["fields"], values))


def _layer_paths(path: Path) -> tuple[tuple[Path, str | None], tuple[Path, str | None]]:
    if path.suffix.lower() == ".gpkg":
        return (path, "picks"), (path, "isochrones")
    from alps_app.picking.gis_export import shapefile_paths

    picks, lines = shapefile_paths(path)
    return (picks, None), (lines, None)


def render_map(
    path: str | os.PathLike[str],
    out: str | os.PathLike[str],
    layer_name: str | None = None,
    title: str = "",
) -> Path:
    """Draw the map of the GIS export ``path`` (``.gpkg``, or the ``OUT.shp`` given to the
    export) into the PNG ``out``; ``layer_name`` picks the layer coloured by depth (default:
    the deepest by mean depth)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import shapely

    (picks_path, picks_layer), (lines_path, lines_layer) = _layer_paths(Path(path))
    meta, points, f = _read(picks_path, picks_layer or "picks")
    _, lines, g = _read(lines_path, lines_layer or "isochrones")
    names = list(dict.fromkeys(f["name"].tolist()))
    if not names:
        raise ALPSParameterError(f"{path}: no picks to draw")
    if layer_name is None:
        means = {n: np.nanmean(np.where(f["name"] == n, f["depth_m"], np.nan)) for n in names}
        layer_name = max(names, key=lambda n: -np.inf if np.isnan(means[n]) else means[n])
    if layer_name not in names:
        raise ALPSParameterError(f"no layer {layer_name!r} in {path}; it has {', '.join(names)}")
    crs = meta["crs"] or "unknown CRS"
    geographic = crs == "EPSG:4326"
    scale = 1.0 if geographic else 1e-3  # projected maps in km
    has_line = np.array([ln is not None for ln in lines], bool)
    fig, ax = plt.subplots(figsize=(8, 7), dpi=110)
    for line in lines[has_line]:
        xy = shapely.get_coordinates(line) * scale
        ax.plot(xy[:, 0], xy[:, 1], color="0.6", linewidth=4, zorder=1)
    chosen = (f["name"] == layer_name) & np.array([p is not None for p in points], bool)
    xy = shapely.get_coordinates(points[chosen]) * scale
    depth = np.asarray(f["depth_m"], float)[chosen]
    scatter = ax.scatter(xy[:, 0], xy[:, 1], c=depth, s=10, cmap="viridis_r", zorder=2)
    fig.colorbar(scatter, ax=ax, shrink=0.8, label=f"depth of {layer_name} (m)")
    files = list(dict.fromkeys(g["file"].tolist()))
    for name in files:
        first = np.flatnonzero((g["file"] == name) & has_line)
        if first.size:
            x0, y0 = shapely.get_coordinates(lines[first[0]])[0] * scale
            ax.plot(x0, y0, "k|", markersize=12, zorder=3)
            ax.annotate(name, (x0, y0), fontsize=8, xytext=(8, -3), textcoords="offset points")
    if geographic:
        ax.set_aspect(1 / np.cos(np.radians(np.nanmean(xy[:, 1]))), adjustable="datalim")
        ax.set_xlabel("longitude (deg)")
        ax.set_ylabel("latitude (deg)")
    else:
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel(f"x (km, {crs})")
        ax.set_ylabel(f"y (km, {crs})")
    ax.ticklabel_format(useOffset=False, style="plain")
    ax.grid(True, linewidth=0.3)
    ax.set_title(title or f"{Path(path).name}: {layer_name}, {len(files)} file(s)", fontsize=10)
    fig.tight_layout()

    def write(tmp: Path) -> None:
        fig.savefig(tmp, format="png")

    try:
        return atomic_write(out, write)
    finally:
        plt.close(fig)
