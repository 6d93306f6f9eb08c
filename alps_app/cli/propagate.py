"""``alps-cli propagate SESSION.h5 NEXT_FILE... --out-dir DIR``: ALPS' Next File, headless.

The layers of the session are propagated file after file through the next radargrams of the
transect; one session per file is written to ``DIR`` as ``<file stem>_session.h5``. By default
each next file is processed with the recipe that reproduces the session's processing history.
The depth model (``--depth-model``, else the session's) is carried into every file, and
``--gis OUT.gpkg|OUT.shp`` writes all files of the transect into one GeoPackage/Shapefile
(in ``--crs``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from alps_app.errors import ALPSParameterError
from alps_app.io import read_radargram
from alps_app.io.radargram import Radargram
from alps_app.output_paths import refuse_input_as_output, refuse_replacing
from alps_app.picking.export import GIS_SUFFIXES
from alps_app.picking.gis_export import transect_crs, write_gis
from alps_app.picking.layers import LayerSet
from alps_app.picking.propagation import Loader, propagate_transect
from alps_app.picking.session import load_session, save_session
from alps_app.processing import apply_recipe, recipe_from_history

from .export import add_force_argument
from .geo_options import add_geo_arguments, apply_depth_model
from .trace import layer_summary, read_processed

SESSION_RECIPE = "session"


def session_path(out_dir: Path, radargram_path: str | Path) -> Path:
    """Where the session of a propagated file is written."""
    return out_dir / f"{Path(radargram_path).stem}_session.h5"


def _loader(layerset: LayerSet, recipe: str) -> Loader:
    if recipe != SESSION_RECIPE:
        return lambda path: read_processed(path, recipe)
    replay = recipe_from_history(layerset.ref.history)

    def load(path: Path) -> Radargram:
        rg = read_radargram(path)
        return apply_recipe(rg, replay) if len(replay) else rg

    return load


def run(args: argparse.Namespace) -> int:
    if args.crs is not None and args.gis is None:
        raise ALPSParameterError("--crs applies to the --gis export of the transect; add --gis")
    if args.gis is not None and Path(args.gis).suffix.lower() not in GIS_SUFFIXES:
        raise ALPSParameterError(f"--gis must end in {' or '.join(GIS_SUFFIXES)}")
    out_dir = Path(args.out_dir)
    inputs = [args.session, *args.next_files, args.recipe, args.depth_model]
    refuse_input_as_output([("--gis", args.gis)], inputs)
    for path in args.next_files:
        target = session_path(out_dir, path)
        refuse_input_as_output([("--out-dir", target)], inputs)
        refuse_replacing("--out-dir", target, "picking session", force=args.force)
    first = load_session(args.session)
    apply_depth_model(args, [first])
    out_dir.mkdir(parents=True, exist_ok=True)
    results = propagate_transect(
        first, args.next_files, loader=_loader(first, args.recipe), keep_radargrams=False
    )
    for path, layerset in zip(args.next_files, results):
        written = save_session(session_path(out_dir, path), layerset)
        print(f"{path}: {len(layerset)} layer(s) -> {written}")
        for layer in layerset:
            print(layer_summary(layer))
    if args.gis is not None:
        transect = [first, *results]
        written = write_gis(args.gis, transect, transect_crs(transect, args.crs))
        print(f"transect of {len(transect)} file(s) -> {written}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "propagate",
        help="propagate a session's layers through the next files of a transect",
        description="Seed every layer at the first trace of each next file from the last pick "
        "of the previous one, trace it with its own N/H/P, and write one session per file.",
    )
    parser.add_argument("session", metavar="SESSION.h5", help="session of the first file")
    parser.add_argument("next_files", nargs="+", metavar="NEXT_FILE", help="next radargrams")
    parser.add_argument("--out-dir", required=True, metavar="DIR", help="folder of the sessions")
    parser.add_argument(
        "--recipe",
        default=SESSION_RECIPE,
        metavar="session|none|default|R",
        help="processing of the next files: the session's own history (default), none, "
        "a preset name or a recipe file",
    )
    parser.add_argument(
        "--gis",
        metavar="OUT.gpkg|OUT.shp",
        help="also write the first and every propagated file into one GeoPackage/Shapefile",
    )
    add_geo_arguments(parser)
    add_force_argument(parser)
    parser.set_defaults(func=run)
