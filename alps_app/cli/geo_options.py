"""The ``--depth-model`` and ``--crs`` options shared by ``trace``, ``propagate`` and ``export``."""

from __future__ import annotations

import argparse

from alps_app.depth import parse_depth_model
from alps_app.picking.layers import LayerSet


def add_geo_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--depth-model VALUE|FILE.csv|FILE.toml`` and ``--crs EPSG:NNNN|auto``."""
    parser.add_argument(
        "--depth-model",
        metavar="VALUE|FILE.csv|FILE.toml",
        help="depth model of the session: a relative permittivity, a density profile CSV "
        "(depth_m,density_kg_m3) or a TOML model (default: the session's, else permittivity 2)",
    )
    parser.add_argument(
        "--crs",
        metavar="EPSG:NNNN|auto",
        help="projected CRS: adds x_m,y_m to CSV/GeoJSON and is the geometry CRS of "
        ".gpkg/.shp (auto: EPSG:3413 north of 60 N, EPSG:3031 south of 60 S, else UTM)",
    )


def apply_depth_model(args: argparse.Namespace, layersets: list[LayerSet]) -> None:
    """Give every layer set the ``--depth-model`` of ``args`` (if any) and print it."""
    if args.depth_model is None:
        return
    model = parse_depth_model(args.depth_model)
    for layerset in layersets:
        layerset.chosen_depth_model = model
    print(f"depth model: {model.description}")
