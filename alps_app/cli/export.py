"""``alps-cli export SOURCE... --out F``: write the layers of sessions (or of an ALPS layer file,
or the picks of an ImpDAR ``.mat``) as CSV, GeoJSON, KML, ALPS ``.mat``, GeoPackage, Shapefile
or another session file, the format given by the suffix of ``F``. Several sessions, or a folder
of them, make a transect-wide GeoPackage/Shapefile. The sources are the files of a
:class:`~alps_app.picking.transect.Transect` known by their layers
(:meth:`~alps_app.picking.transect.Transect.of_layers`), which the transect writes
(:meth:`~alps_app.picking.transect.Transect.export`), as the app does."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from alps_app.errors import ALPSParameterError
from alps_app.output_paths import refuse_input_as_output, refuse_replacing
from alps_app.picking.export import EXPORT_SUFFIXES
from alps_app.picking.layer_sources import SESSION_SUFFIXES
from alps_app.picking.session import RECOVERY_SUFFIX

from .geo_options import add_geo_arguments, apply_depth_model

OUTPUT_SUFFIXES = (*EXPORT_SUFFIXES, *SESSION_SUFFIXES)
"""Suffixes accepted by :func:`~alps_app.picking.transect.write_layers`."""


def session_files(paths: list[str]) -> list[Path]:
    """The session files named by ``paths``; a folder stands for its ``*.h5`` sessions."""
    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            found = sorted(
                c
                for c in p.iterdir()
                if c.suffix.lower() in SESSION_SUFFIXES and not c.name.endswith(RECOVERY_SUFFIX)
            )
            if not found:
                raise ALPSParameterError(f"{p}: no session files (*.h5) in this folder")
            out.extend(found)
        else:
            out.append(p)
    return out


def check_output(args: argparse.Namespace, out: Path, *inputs: str | os.PathLike[str]) -> None:
    """Refuse an ``out`` that is one of ``inputs``, or an existing session without --force."""
    refuse_input_as_output([("--out", out)], inputs)
    if out.suffix.lower() in SESSION_SUFFIXES:
        refuse_replacing("--out", out, "picking session", force=args.force)


def add_force_argument(parser: argparse.ArgumentParser) -> None:
    """The --force option (replace an existing session)."""
    parser.add_argument("--force", action="store_true", help="replace an existing session file")


def run(args: argparse.Namespace) -> int:
    from alps_app.picking.layer_sources import read_layer_source
    from alps_app.picking.transect import Transect

    paths = session_files(args.session)
    out = Path(args.out)
    check_output(args, out, *paths, args.depth_model)
    layersets = [read_layer_source(p) for p in paths]
    apply_depth_model(args, layersets)
    written = Transect.of_layers(layersets).export(out, args.crs)
    n_layers = sum(len(ls) for ls in layersets)
    print(f"wrote {n_layers} layer(s) of {len(layersets)} session(s) to {written}")
    return 0


def register(parser: argparse.ArgumentParser) -> None:
    parser.description = (
        "Write the layers of a session, an ALPS *_layers.mat or the picks of an "
        "ImpDAR .mat as " + ", ".join(OUTPUT_SUFFIXES) + " file; "
        "several sessions (or a folder of them) as one GeoPackage or Shapefile."
    )
    parser.add_argument(
        "session",
        nargs="+",
        metavar="SESSION.h5|DIR|LAYERS.mat",
        help="session file(s) or folder(s), an ALPS *_layers.mat or an ImpDAR .mat with picks",
    )
    parser.add_argument(
        "--out", required=True, metavar="F", help="output file; the format follows its suffix"
    )
    add_geo_arguments(parser)
    add_force_argument(parser)
    parser.set_defaults(func=run)
