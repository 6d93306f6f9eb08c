"""Geolocated outputs of a :class:`~alps_app.picking.layers.LayerSet`: CSV, GeoJSON, KML and the
ALPS ``*_layers.mat`` layout (read and written, so ALPS files round-trip); GeoPackage and
Shapefile are written by :mod:`alps_app.picking.gis_export`.

The per-layer table has one row per trace *with a pick* and the columns :data:`CSV_COLUMNS`:
layer id, name, trace (0-based), sample (0-based row of the radargram data), two-way travel time
(ns) and depth (m, through the session's depth model :attr:`LayerSet.depth_model`) both
measured from the surface row of the trace (:mod:`alps_app.processing.surface`), along-track
distance (m, geodesic), lat, lon (decimal degrees) and elevation (m). Unknown values are empty
CSV cells. When the depth model has a density uncertainty a ``depth_sigma_m`` column follows,
and when a projected CRS is chosen (``crs``, see :func:`alps_app.geodesy.resolve_crs`) the
columns ``x_m, y_m`` come last.

GeoJSON (RFC 7946, always WGS84) has one LineString feature per layer whose properties carry the
summary (N/H/P, mode, mean/min/max depth) and, per vertex, the arrays ``trace``, ``twtt_ns``,
``depth_m`` (and ``x_m``, ``y_m``). KML has a folder per layer with the LineString and one
point placemark per pick whose ExtendedData holds trace, twtt_ns, depth_m, distance_m; every
geometry is clamped to the ground, so layers lie on the map instead of floating at GPS height.

Every writer is atomic: the file is written to a temporary name in the destination folder,
flushed to disk and then renamed over the destination.
"""

from __future__ import annotations

import csv
import io
import json
import os
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from alps_app.atomic import atomic_write
from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.geodesy import project, resolve_crs
from alps_app.io.alps_layers import AlpsLayerFile, read_alps_layers, write_alps_layers
from alps_app.io.radargram import Radargram, alps_index_from_row, row_from_alps_index
from alps_app.picking.layers import Layer, LayerSet, RadargramRef

if TYPE_CHECKING:
    import pyproj

CSV_COLUMNS = (
    "layer",
    "name",
    "trace",
    "sample",
    "twtt_ns",
    "depth_m",
    "distance_m",
    "lat",
    "lon",
    "elevation_m",
)
"""Columns of the per-layer geolocated table, in order."""

SIGMA_COLUMN = "depth_sigma_m"
"""Column of the 1-sigma depth uncertainty, present when the depth model has one."""

XY_COLUMNS = ("x_m", "y_m")
"""Projected coordinates, appended when a CRS is chosen."""

GIS_SUFFIXES = (".gpkg", ".shp")
EXPORT_SUFFIXES = (".csv", ".geojson", ".json", ".kml", ".mat", *GIS_SUFFIXES)
"""File suffixes understood by :func:`export_layers`."""

KML_NAMESPACE = "http://www.opengis.net/kml/2.2"

CSV_LINE_END = "\r\n"
"""Line end of every CSV row (the :mod:`csv` module's default)."""


# --- the geolocated table ------------------------------------------------------------------
def layer_table(
    layer: Layer, layerset: LayerSet, crs: pyproj.CRS | None = None
) -> dict[str, np.ndarray]:
    """Geolocated picks of one layer of ``layerset``: a column array per table column.

    Only traces with a pick are included. Besides :data:`CSV_COLUMNS` the table holds
    ``amplitude`` (the picked sample of the loaded radargram, NaN when not loaded) and
    ``low_confidence``; :data:`SIGMA_COLUMN` when the depth model has an uncertainty and
    :data:`XY_COLUMNS` when ``crs`` is given. Float columns hold NaN where unknown.
    """
    ref = layerset.ref
    traces = np.flatnonzero(layer.valid)
    rows = layer.picks[traces]
    lat, lon = ref.latitudes()[traces], ref.longitudes()[traces]
    table = {
        "layer": np.full(traces.size, layer.id),
        "name": np.full(traces.size, layer.name, dtype=object),
        "trace": traces,
        "sample": rows,
        "twtt_ns": ref.twtt_below_surface_ns(rows, traces),
        "depth_m": layerset.depth_m(rows, traces),
        "distance_m": ref.distance_m()[traces],
        "lat": lat,
        "lon": lon,
        "elevation_m": ref.elevations()[traces],
    }
    sigma = layerset.depth_sigma_m(rows, traces)
    if sigma is not None:
        table[SIGMA_COLUMN] = sigma
    if crs is not None:
        table["x_m"], table["y_m"] = project(crs, lat, lon)
    rg = layerset.radargram
    table["amplitude"] = (
        rg.data[rows, traces].astype(float) if rg is not None else np.full(traces.size, np.nan)
    )
    table["low_confidence"] = layer.low_confidence[traces]
    return table


def table_columns(layerset: LayerSet, crs: pyproj.CRS | None = None) -> tuple[str, ...]:
    """The CSV header of ``layerset``: :data:`CSV_COLUMNS`, then the optional columns."""
    sigma = layerset.depth_sigma_m(np.zeros(1), np.zeros(1, np.int64)) is not None
    return (*CSV_COLUMNS, *((SIGMA_COLUMN,) if sigma else ()), *(XY_COLUMNS if crs else ()))


def csv_cell(value: Any) -> str:
    """A CSV cell: floats in full precision, empty when not finite."""
    if isinstance(value, float | np.floating):
        return "" if not np.isfinite(value) else repr(float(value))
    return str(value)


def session_crs(layerset: LayerSet, crs: str | None) -> pyproj.CRS | None:
    """The CRS ``crs`` names for the positions of ``layerset`` (None for none)."""
    if crs is None:
        return None
    return resolve_crs(crs, layerset.ref.latitudes(), layerset.ref.longitudes())


def csv_column(values: np.ndarray) -> list[str]:
    """The CSV cells of one column at once (what :func:`csv_cell` gives for each value).

    Floats are written in full precision (shortest round-trip repr) and non-finite ones as
    empty cells; each distinct value is formatted once (a column of a whole export repeats its
    positions in every layer, and its two-way times and depths in many traces); text is quoted
    as the :mod:`csv` module does.
    """
    a = np.asarray(values)
    if a.dtype.kind in "iubf":
        distinct, inverse = np.unique(a, return_inverse=True)
        if a.dtype.kind == "f":
            cells = np.array(list(map(repr, distinct.astype(float).tolist())), dtype=object)
            cells[~np.isfinite(distinct)] = ""
        else:
            cells = np.array(list(map(str, distinct.tolist())), dtype=object)
        return cells[inverse.reshape(-1)].tolist()
    quoted = {v: _quoted(str(v)) for v in set(a.tolist())}
    return [quoted[v] for v in a.tolist()]


def _quoted(text: str) -> str:
    """``text`` as one CSV cell (quoted when it holds a comma, quote or line break)."""
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="").writerow([text])
    return buffer.getvalue()


def write_csv(
    path: str | os.PathLike[str], layerset: LayerSet, crs: pyproj.CRS | None = None
) -> Path:
    """Write the geolocated picks of all layers as CSV with the header :func:`table_columns`.

    The columns of all layers are formatted at once (:func:`csv_column`) and the rows written
    with one join, with the line ends of the :mod:`csv` module (``\\r\\n``).
    """
    columns = table_columns(layerset, crs)
    tables = [layer_table(layer, layerset, crs) for layer in layerset]
    cells = [csv_column(np.concatenate([t[c] for t in tables] or [np.zeros(0)])) for c in columns]
    lines = [",".join(_quoted(c) for c in columns), *map(",".join, zip(*cells)), ""]

    def write(tmp: Path) -> None:
        with open(tmp, "w", newline="", encoding="utf-8") as fh:
            fh.write(CSV_LINE_END.join(lines))

    return atomic_write(path, write)


# --- GeoJSON and KML ---------------------------------------------------------------------------
def colour_hex(colour: tuple[float, float, float]) -> str:
    """``#rrggbb`` of an RGB colour in [0, 1]."""
    r, g, b = (round(255 * c) for c in colour)
    return f"#{r:02x}{g:02x}{b:02x}"


def kml_colour(colour: tuple[float, float, float], alpha: float = 1.0) -> str:
    """KML ``aabbggrr`` of an RGB colour in [0, 1]."""
    r, g, b = (round(255 * c) for c in colour)
    return f"{round(255 * alpha):02x}{b:02x}{g:02x}{r:02x}"


def positioned(table: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The rows of a :func:`layer_table` that have a position."""
    ok = np.isfinite(table["lat"]) & np.isfinite(table["lon"])
    return {k: v[ok] for k, v in table.items()}


def _finite_or_none(values: np.ndarray) -> list[float | None]:
    return [float(v) if np.isfinite(v) else None for v in np.asarray(values, float)]


def depth_summary(depth_m: np.ndarray) -> dict[str, float | None]:
    """Mean, min and max of the finite depths (m), None for a layer without any."""
    d = np.asarray(depth_m, float)
    d = d[np.isfinite(d)]
    if d.size == 0:
        return {"mean_depth_m": None, "min_depth_m": None, "max_depth_m": None}
    return {
        "mean_depth_m": float(d.mean()),
        "min_depth_m": float(d.min()),
        "max_depth_m": float(d.max()),
    }


def layer_properties(layer: Layer, depth_m: np.ndarray) -> dict[str, Any]:
    """Attributes of a layer's line: id, name, colour, N/H/P, mode, pick count, depths."""
    return {
        "id": layer.id,
        "name": layer.name,
        "colour": colour_hex(layer.colour),
        "N": layer.N,
        "H": layer.H,
        "P": layer.P,
        "mode": layer.mode,
        "n_picks": int(layer.valid.sum()),
        **depth_summary(depth_m),
    }


def geojson_collection(layerset: LayerSet, crs: pyproj.CRS | None = None) -> dict[str, Any]:
    """A GeoJSON FeatureCollection with one LineString feature per layer.

    Coordinates are ``[lon, lat]`` of the picked traces that have a position; the properties
    hold :func:`layer_properties` and per-vertex arrays ``trace``, ``twtt_ns``, ``depth_m``
    (and ``x_m``, ``y_m`` with a ``crs``). A layer with fewer than two positioned picks gets a
    feature with ``"geometry": null`` (its properties are kept).
    """
    features = []
    for layer in layerset:
        table = layer_table(layer, layerset, crs)
        points = positioned(table)
        geometry = (
            {
                "type": "LineString",
                "coordinates": np.column_stack([points["lon"], points["lat"]]).tolist(),
            }
            if len(points["lon"]) >= 2
            else None
        )
        properties = layer_properties(layer, table["depth_m"])
        if geometry is not None:
            properties["trace"] = points["trace"].tolist()
            for column in ("twtt_ns", "depth_m", *(XY_COLUMNS if crs else ())):
                properties[column] = _finite_or_none(points[column])
        features.append({"type": "Feature", "geometry": geometry, "properties": properties})
    return {"type": "FeatureCollection", "features": features}


def write_geojson(
    path: str | os.PathLike[str], layerset: LayerSet, crs: pyproj.CRS | None = None
) -> Path:
    """Write :func:`geojson_collection` of ``layerset`` as a GeoJSON file."""

    def write(tmp: Path) -> None:
        tmp.write_text(json.dumps(geojson_collection(layerset, crs)), encoding="utf-8")

    return atomic_write(path, write)


KML_POINT_FIELDS = ("trace", "twtt_ns", "depth_m", "distance_m")
"""ExtendedData of every pick's KML placemark."""


def _kml_data(parent: ET.Element, ns: str, values: dict[str, Any]) -> None:
    extended = ET.SubElement(parent, f"{ns}ExtendedData")
    for key, value in values.items():
        data = ET.SubElement(extended, f"{ns}Data", name=key)
        ET.SubElement(data, f"{ns}value").text = "" if value is None else csv_cell(value)


def kml_document(layerset: LayerSet) -> ET.Element:
    """A KML document with a folder per layer that has at least two positions.

    Each folder holds the layer's LineString (ExtendedData: :func:`layer_properties`) and a
    point placemark per positioned pick (ExtendedData: :data:`KML_POINT_FIELDS`), all with
    ``altitudeMode`` ``clampToGround``. Layers without positions are left out.
    """
    ET.register_namespace("", KML_NAMESPACE)
    ns = f"{{{KML_NAMESPACE}}}"
    kml = ET.Element(f"{ns}kml")
    doc = ET.SubElement(kml, f"{ns}Document")
    ET.SubElement(doc, f"{ns}name").text = Path(layerset.ref.source).name or "ALPS layers"
    for layer in layerset:
        table = layer_table(layer, layerset)
        points = positioned(table)
        if len(points["lon"]) < 2:
            continue
        folder = ET.SubElement(doc, f"{ns}Folder")
        ET.SubElement(folder, f"{ns}name").text = layer.name
        style = ET.SubElement(folder, f"{ns}Style", id=f"layer{layer.id}")
        line_style = ET.SubElement(style, f"{ns}LineStyle")
        ET.SubElement(line_style, f"{ns}color").text = kml_colour(layer.colour)
        ET.SubElement(line_style, f"{ns}width").text = "2"
        icon_style = ET.SubElement(style, f"{ns}IconStyle")
        ET.SubElement(icon_style, f"{ns}color").text = kml_colour(layer.colour)
        ET.SubElement(icon_style, f"{ns}scale").text = "0.3"
        mark = ET.SubElement(folder, f"{ns}Placemark")
        ET.SubElement(mark, f"{ns}name").text = layer.name
        ET.SubElement(mark, f"{ns}styleUrl").text = f"#layer{layer.id}"
        _kml_data(mark, ns, layer_properties(layer, table["depth_m"]))
        line = ET.SubElement(mark, f"{ns}LineString")
        ET.SubElement(line, f"{ns}tessellate").text = "1"
        ET.SubElement(line, f"{ns}altitudeMode").text = "clampToGround"
        ET.SubElement(line, f"{ns}coordinates").text = " ".join(
            f"{lon!r},{lat!r}" for lon, lat in zip(points["lon"].tolist(), points["lat"].tolist())
        )
        for i in range(len(points["lon"])):
            pick = ET.SubElement(folder, f"{ns}Placemark")
            ET.SubElement(pick, f"{ns}styleUrl").text = f"#layer{layer.id}"
            _kml_data(pick, ns, {k: points[k][i] for k in KML_POINT_FIELDS})
            point = ET.SubElement(pick, f"{ns}Point")
            ET.SubElement(point, f"{ns}altitudeMode").text = "clampToGround"
            ET.SubElement(
                point, f"{ns}coordinates"
            ).text = f"{float(points['lon'][i])!r},{float(points['lat'][i])!r}"
    ET.indent(kml)
    return kml


def write_kml(path: str | os.PathLike[str], layerset: LayerSet) -> Path:
    """Write :func:`kml_document` of ``layerset`` as a KML file."""

    def write(tmp: Path) -> None:
        ET.ElementTree(kml_document(layerset)).write(tmp, encoding="UTF-8", xml_declaration=True)

    return atomic_write(path, write)


# --- the ALPS layer-file layout ----------------------------------------------------------------
def to_alps_layer_file(layerset: LayerSet) -> AlpsLayerFile:
    """The ALPS ``*_layers.mat`` content of ``layerset``.

    ``final_layers`` holds 1-based sample indices of the full recorded trace (0 = no pick),
    converted with the radargram's ``first_sample`` convention.
    """
    ref = layerset.ref
    layers = list(layerset)
    final = np.zeros((len(layers), ref.n_traces), dtype=np.uint16)
    for i, layer in enumerate(layers):
        alps = alps_index_from_row(layer.picks, ref.first_sample)
        if layer.valid.any() and alps[layer.valid].max() > np.iinfo(np.uint16).max:
            raise ALPSParameterError(f"{layer.name}: sample index too large for an ALPS file")
        final[i, layer.valid] = alps[layer.valid]
    return AlpsLayerFile(
        final_layers=final,
        latlon=np.column_stack([ref.latitudes(), ref.longitudes()]),
        vsp_p=np.array([(l.N, l.H, l.P) for l in layers], np.uint16).reshape(-1, 3).T.copy(),
        co_p=np.array([l.colour for l in layers], float).reshape(-1, 3).T.copy(),
        filename_radargram=ref.source,
    )


def from_alps_layer_file(
    alf: AlpsLayerFile, radargram: Radargram | None = None, *, first_sample: int = 1
) -> LayerSet:
    """A LayerSet from ALPS layer-file content (layers named "Layer 1", ..., mode ``alps``).

    Parameters
    ----------
    alf
        :class:`~alps_app.io.alps_layers.AlpsLayerFile`.
    radargram
        The radargram the layers belong to (gives the index convention and the axes).
    first_sample
        Used without ``radargram``: index in the full trace of data row 0 (1 for a DZT read
        through readgssi, 0 for a MATLAB matrix); rows are re-based when a radargram with a
        different convention is attached later.
    """
    final = np.asarray(alf.final_layers).astype(np.int64)
    n_layers, n_traces = final.shape
    latlon = np.asarray(alf.latlon, dtype=float).reshape(n_traces, 2)
    ref = RadargramRef(
        source=str(alf.filename_radargram),
        n_traces=n_traces,
        first_sample=first_sample,
        lat=latlon[:, 0].copy(),
        lon=latlon[:, 1].copy(),
    )
    layerset = LayerSet(ref)
    if radargram is not None:
        layerset.attach(radargram)
    vsp = np.asarray(alf.vsp_p).reshape(3, n_layers)
    colours = np.asarray(alf.co_p, dtype=float).reshape(3, n_layers)
    for i in range(n_layers):
        picks = np.where(final[i] > 0, row_from_alps_index(final[i], layerset.ref.first_sample), -1)
        layerset.insert(
            Layer(
                id=i + 1,
                picks=picks,
                name=f"Layer {i + 1}",
                colour=tuple(colours[:, i]),
                N=int(vsp[0, i]),
                H=int(vsp[1, i]),
                P=int(vsp[2, i]),
            )
        )
    return layerset


def write_alps_mat(path: str | os.PathLike[str], layerset: LayerSet) -> Path:
    """Write ``layerset`` in the ALPS ``*_layers.mat`` layout (atomically)."""
    write_alps_layers(path, to_alps_layer_file(layerset))
    return Path(path)


def read_alps_mat(
    path: str | os.PathLike[str], radargram: Radargram | None = None, *, first_sample: int = 1
) -> LayerSet:
    """Read an ALPS ``*_layers.mat`` file into a LayerSet (see :func:`from_alps_layer_file`).

    Raises
    ------
    ALPSFormatError
        The file is unreadable, or its layers are unusable (window sizes that are not positive
        even integers, a trace count that differs from ``radargram``'s).
    """
    alf = read_alps_layers(path)
    try:
        return from_alps_layer_file(alf, radargram, first_sample=first_sample)
    except ALPSParameterError as exc:
        raise ALPSFormatError(path, str(exc)) from exc


def export_layers(path: str | os.PathLike[str], layerset: LayerSet, crs: str | None = None) -> Path:
    """Write ``layerset`` in the format given by the suffix of ``path`` (see EXPORT_SUFFIXES).

    ``crs`` (``EPSG:NNNN`` or ``auto``) adds projected ``x_m, y_m`` to CSV and GeoJSON and is the
    geometry CRS of a GeoPackage/Shapefile (WGS84 without it); KML and ``.mat`` are always
    WGS84 and refuse a CRS.
    """
    suffix = Path(path).suffix.lower()
    if suffix not in EXPORT_SUFFIXES:
        raise ALPSParameterError(
            f"cannot export to {suffix or 'a file without suffix'!r}; use one of {EXPORT_SUFFIXES}"
        )
    if crs is not None and suffix in (".kml", ".mat"):
        raise ALPSParameterError(f"{suffix} files are always in WGS84; --crs does not apply")
    projected = session_crs(layerset, crs)
    if suffix in GIS_SUFFIXES:
        from alps_app.picking.gis_export import write_gis

        return write_gis(path, [layerset], projected)
    if suffix == ".csv":
        return write_csv(path, layerset, projected)
    if suffix in (".geojson", ".json"):
        return write_geojson(path, layerset, projected)
    if suffix == ".kml":
        return write_kml(path, layerset)
    return write_alps_mat(path, layerset)
