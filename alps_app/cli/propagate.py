"""``alps-cli propagate SESSION.h5 NEXT_FILE... [--out-dir DIR]``: ALPS' Next File, headless.

The layers of the session are propagated file after file through the next radargrams of the
transect (:meth:`~alps_app.picking.transect.Transect.propagate_following`). Each file's session
is written where the app looks for it (:func:`~alps_app.picking.transect.session_path`:
``<file stem>_layers.h5`` beside the radargram, or in ``DIR``), so opening a propagated file in
``alps`` shows its layers. By default each next file is processed like the session's data.
The depth model (``--depth-model``, else the session's) is carried into every file, and
``--gis OUT.gpkg|OUT.shp`` writes all files of the transect into one GeoPackage/Shapefile
(in ``--crs``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from alps_app.errors import ALPSParameterError
from alps_app.output_paths import refuse_input_as_output, refuse_replacing
from alps_app.picking.export import GIS_SUFFIXES
from alps_app.progress import Task

from .export import add_force_argument
from .geo_options import add_geo_arguments, apply_depth_model
from .trace import layer_summary, read_processed

SESSION_RECIPE = "session"


def _print_progress(fraction: float, message: str) -> None:
    print(f"[{fraction:4.0%}] {message}", file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    from alps_app.picking.session import load_session, save_session
    from alps_app.picking.transect import Transect, session_path

    if args.crs is not None and args.gis is None:
        raise ALPSParameterError("--crs applies to the --gis export of the transect; add --gis")
    if args.gis is not None and Path(args.gis).suffix.lower() not in GIS_SUFFIXES:
        raise ALPSParameterError(f"--gis must end in {' or '.join(GIS_SUFFIXES)}")
    paths = [Path(p) for p in args.next_files]
    out_dir = Path(args.out_dir) if args.out_dir else None
    inputs = [args.session, *args.next_files, args.recipe, args.depth_model]
    refuse_input_as_output([("--gis", args.gis)], inputs)
    for path in paths:
        target = session_path(path, out_dir)
        refuse_input_as_output([("--out-dir", target)], inputs)
        refuse_replacing("--out-dir", target, "picking session", force=args.force)
    first = load_session(args.session)
    apply_depth_model(args, [first])
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
    transect = Transect.continuing(first, paths, use_sessions=False)
    reader = None if args.recipe == SESSION_RECIPE else lambda p: read_processed(p, args.recipe)
    propagated = transect.propagate_following(
        range(1, len(transect.files)), Task(_print_progress), keep_radargrams=False, reader=reader
    )
    results = [p.layerset for p in propagated]
    for path, layerset in zip(paths, results):
        written = save_session(session_path(path, out_dir), layerset)
        print(f"{path}: {len(layerset)} layer(s) -> {written}")
        for layer in layerset:
            print(layer_summary(layer))
    if args.gis is not None:
        from alps_app.picking.gis_export import transect_crs, write_gis

        layersets = [first, *results]
        written = write_gis(args.gis, layersets, transect_crs(layersets, args.crs))
        print(f"transect of {len(layersets)} file(s) -> {written}")
    return 0


def register(parser: argparse.ArgumentParser) -> None:
    parser.description = (
        "Seed every layer at the first trace of each next file from the last pick "
        "of the previous one, trace it with its own N/H/P, and write one session per file "
        "(<file stem>_layers.h5, where the app finds it)."
    )
    parser.add_argument("session", metavar="SESSION.h5", help="session of the first file")
    parser.add_argument("next_files", nargs="+", metavar="NEXT_FILE", help="next radargrams")
    parser.add_argument(
        "--out-dir", metavar="DIR", help="folder of the sessions (default: beside each file)"
    )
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
