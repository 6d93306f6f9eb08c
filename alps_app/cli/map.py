"""``alps-cli map LAYERS.gpkg --out map.png [--layer NAME]``: a quick map of a GIS export, the
picks of one layer coloured by depth over the tracks of every file
(:mod:`alps_app.picking.gis_map`)."""

from __future__ import annotations

import argparse
from pathlib import Path

from alps_app.errors import ALPSParameterError
from alps_app.output_paths import refuse_input_as_output


def run(args: argparse.Namespace) -> int:
    from alps_app.picking.gis_map import render_map

    out = Path(args.out)
    if out.suffix.lower() != ".png":
        raise ALPSParameterError("--out must end in .png")
    if Path(args.input).suffix.lower() not in (".gpkg", ".shp"):
        raise ALPSParameterError("the map is drawn from a .gpkg or .shp export of ALPS")
    refuse_input_as_output([("--out", out)], [args.input])
    written = render_map(args.input, out, args.layer, args.title)
    print(f"map of {args.input} -> {written}")
    return 0


def register(parser: argparse.ArgumentParser) -> None:
    parser.description = (
        "Draw the tracks of a GIS export and the picks of one layer coloured by depth."
    )
    parser.add_argument("input", metavar="LAYERS.gpkg|OUT.shp", help="GIS export of ALPS")
    parser.add_argument("--out", required=True, metavar="MAP.png", help="output PNG")
    parser.add_argument("--layer", metavar="NAME", help="layer coloured by depth (the deepest)")
    parser.add_argument("--title", default="", help="title of the map")
    parser.set_defaults(func=run)
