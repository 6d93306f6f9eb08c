"""``alps-cli export SOURCE... --out F``: write the layers of sessions (or of an ALPS layer file,
or the picks of an ImpDAR ``.mat``) as CSV, GeoJSON, KML, ALPS ``.mat``, GeoPackage, Shapefile
or another session file, the format given by the suffix of ``F``. Several sessions, or a folder
of them, make a transect-wide GeoPackage/Shapefile."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from alps_app.errors import ALPSParameterError
from alps_app.output_paths import refuse_input_as_output, refuse_replacing
from alps_app.picking.export import EXPORT_SUFFIXES, GIS_SUFFIXES, export_layers
from alps_app.picking.layer_sources import SESSION_SUFFIXES, read_layer_source
from alps_app.picking.layers import LayerSet
from alps_app.picking.session import RECOVERY_SUFFIX, save_session

from .geo_options import add_geo_arguments, apply_depth_model

OUTPUT_SUFFIXES = (*EXPORT_SUFFIXES, *SESSION_SUFFIXES)
"""Suffixes accepted by :func:`write_output`."""


def write_output(path: str | os.PathLike[str], layerset: LayerSet, crs: str | None = None) -> Path:
    """Write ``layerset`` to ``path``: a session for ``.h5``/``.hdf5``, else an export."""
    if Path(path).suffix.lower() in SESSION_SUFFIXES:
        if crs is not None:
            raise ALPSParameterError("a session file keeps WGS84 positions; --crs does not apply")
        return save_session(path, layerset)
    return export_layers(path, layerset, crs)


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
    paths = session_files(args.session)
    out = Path(args.out)
    check_output(args, out, *paths, args.depth_model)
    layersets = [read_layer_source(p) for p in paths]
    apply_depth_model(args, layersets)
    if len(layersets) > 1:
        if out.suffix.lower() not in GIS_SUFFIXES:
            raise ALPSParameterError(
                f"several sessions are exported together to {' or '.join(GIS_SUFFIXES)} only"
            )
        from alps_app.picking.gis_export import transect_crs, write_gis

        written = write_gis(out, layersets, transect_crs(layersets, args.crs))
    else:
        written = write_output(out, layersets[0], args.crs)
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
