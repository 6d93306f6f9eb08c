"""Geolocated outputs of a :class:`~alps_app.picking.layers.LayerSet`: CSV, GeoJSON, KML and the
ALPS ``*_layers.mat`` layout (read and written, so ALPS files round-trip).

The per-layer table has one row per trace *with a pick* and the columns :data:`CSV_COLUMNS`:
layer id, name, trace (0-based), sample (0-based row of the radargram data), two-way travel time
(ns) and depth (m, at the radargram's permittivity) both measured from the surface row of the trace
(:mod:`alps_app.processing.surface`), along-track distance (m), lat, lon (decimal
degrees) and elevation (m). Unknown values are empty CSV cells.

Every writer is atomic: the file is written to a temporary name in the destination folder,
flushed to disk and then renamed over the destination.
"""

from __future__ import annotations

import csv
import json
import os
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np

from alps_app.atomic import atomic_write
from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.alps_layers import AlpsLayerFile, read_alps_layers, write_alps_layers
from alps_app.io.radargram import Radargram, alps_index_from_row, row_from_alps_index
from alps_app.picking.layers import Layer, LayerSet, RadargramRef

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

EXPORT_SUFFIXES = (".csv", ".geojson", ".json", ".kml", ".mat")
"""File suffixes understood by :func:`export_layers`."""

KML_NAMESPACE = "http://www.opengis.net/kml/2.2"


# --- the geolocated table ------------------------------------------------------------------
def layer_table(layer: Layer, ref: RadargramRef) -> dict[str, np.ndarray]:
    """Geolocated picks of one layer: a column array per entry of :data:`CSV_COLUMNS`.

    Only traces with a pick are included. Float columns hold NaN where unknown.
    """
    traces = np.flatnonzero(layer.valid)
    rows = layer.picks[traces]
    return {
        "layer": np.full(traces.size, layer.id),
        "name": np.full(traces.size, layer.name, dtype=object),
        "trace": traces,
        "sample": rows,
        "twtt_ns": ref.twtt_below_surface_ns(rows, traces),
        "depth_m": ref.depth_below_surface_m(rows, traces),
        "distance_m": ref.distance_m()[traces],
        "lat": ref.latitudes()[traces],
        "lon": ref.longitudes()[traces],
        "elevation_m": ref.elevations()[traces],
    }


def _cell(value: Any) -> str:
    if isinstance(value, float | np.floating):
        return "" if not np.isfinite(value) else repr(float(value))
    return str(value)


def write_csv(path: str | os.PathLike[str], layerset: LayerSet) -> Path:
    """Write the geolocated picks of all layers as CSV with the header :data:`CSV_COLUMNS`."""

    def write(tmp: Path) -> None:
        with open(tmp, "w", newline="", encoding="utf-8") as fh:
            out = csv.writer(fh)
            out.writerow(CSV_COLUMNS)
            for layer in layerset:
                table = layer_table(layer, layerset.ref)
                columns = [table[c] for c in CSV_COLUMNS]
                for values in zip(*columns):
                    out.writerow([_cell(v) for v in values])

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


def _track(layer: Layer, ref: RadargramRef) -> np.ndarray:
    """``[k, 3]`` lon, lat, elevation of the picked traces that have a position."""
    table = layer_table(layer, ref)
    lonlat = np.column_stack([table["lon"], table["lat"], table["elevation_m"]])
    return lonlat[np.isfinite(lonlat[:, :2]).all(axis=1)]


def _properties(layer: Layer) -> dict[str, Any]:
    return {
        "id": layer.id,
        "name": layer.name,
        "colour": colour_hex(layer.colour),
        "N": layer.N,
        "H": layer.H,
        "P": layer.P,
        "mode": layer.mode,
        "n_picks": int(layer.valid.sum()),
    }


def geojson_collection(layerset: LayerSet) -> dict[str, Any]:
    """A GeoJSON FeatureCollection with one LineString feature per layer.

    Coordinates are ``[lon, lat]`` of the picked traces that have a position. A layer with fewer
    than two such points gets a feature with ``"geometry": null`` (its properties are kept).
    """
    features = []
    for layer in layerset:
        track = _track(layer, layerset.ref)
        geometry = (
            {"type": "LineString", "coordinates": track[:, :2].tolist()}
            if len(track) >= 2
            else None
        )
        features.append({"type": "Feature", "geometry": geometry, "properties": _properties(layer)})
    return {"type": "FeatureCollection", "features": features}


def write_geojson(path: str | os.PathLike[str], layerset: LayerSet) -> Path:
    """Write :func:`geojson_collection` of ``layerset`` as a GeoJSON file."""

    def write(tmp: Path) -> None:
        tmp.write_text(json.dumps(geojson_collection(layerset)), encoding="utf-8")

    return atomic_write(path, write)


def kml_document(layerset: LayerSet) -> ET.Element:
    """A KML document with one Placemark/LineString per layer that has at least two positions.

    Layers without positions are left out (KML has no place for them).
    """
    ET.register_namespace("", KML_NAMESPACE)
    ns = f"{{{KML_NAMESPACE}}}"
    kml = ET.Element(f"{ns}kml")
    doc = ET.SubElement(kml, f"{ns}Document")
    ET.SubElement(doc, f"{ns}name").text = Path(layerset.ref.source).name or "ALPS layers"
    for layer in layerset:
        track = _track(layer, layerset.ref)
        if len(track) < 2:
            continue
        mark = ET.SubElement(doc, f"{ns}Placemark")
        ET.SubElement(mark, f"{ns}name").text = layer.name
        ET.SubElement(
            mark, f"{ns}description"
        ).text = f"layer {layer.id}: N={layer.N} H={layer.H} P={layer.P} mode={layer.mode}"
        line_style = ET.SubElement(ET.SubElement(mark, f"{ns}Style"), f"{ns}LineStyle")
        ET.SubElement(line_style, f"{ns}color").text = kml_colour(layer.colour)
        ET.SubElement(line_style, f"{ns}width").text = "2"
        line = ET.SubElement(mark, f"{ns}LineString")
        ET.SubElement(line, f"{ns}tessellate").text = "1"
        ET.SubElement(line, f"{ns}coordinates").text = " ".join(
            f"{lon!r},{lat!r}" if not np.isfinite(alt) else f"{lon!r},{lat!r},{alt!r}"
            for lon, lat, alt in track.tolist()
        )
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


_WRITERS = {
    ".csv": write_csv,
    ".geojson": write_geojson,
    ".json": write_geojson,
    ".kml": write_kml,
    ".mat": write_alps_mat,
}


def export_layers(path: str | os.PathLike[str], layerset: LayerSet) -> Path:
    """Write ``layerset`` in the format given by the suffix of ``path`` (see EXPORT_SUFFIXES)."""
    suffix = Path(path).suffix.lower()
    if suffix not in _WRITERS:
        raise ALPSParameterError(
            f"cannot export to {suffix or 'a file without suffix'!r}; use one of {EXPORT_SUFFIXES}"
        )
    return _WRITERS[suffix](path, layerset)
