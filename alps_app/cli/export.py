"""``alps-cli export SESSION.h5 --out F``: write a session's layers as CSV, GeoJSON, KML, ALPS
``.mat`` or another session file, the format given by the suffix of ``F``."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from alps_app.output_paths import refuse_input_as_output, refuse_replacing
from alps_app.picking.export import EXPORT_SUFFIXES, export_layers
from alps_app.picking.layers import LayerSet
from alps_app.picking.session import load_session, save_session

SESSION_SUFFIXES = (".h5", ".hdf5")
OUTPUT_SUFFIXES = (*EXPORT_SUFFIXES, *SESSION_SUFFIXES)
"""Suffixes accepted by :func:`write_output`."""


def write_output(path: str | os.PathLike[str], layerset: LayerSet) -> Path:
    """Write ``layerset`` to ``path``: a session for ``.h5``/``.hdf5``, else an export."""
    if Path(path).suffix.lower() in SESSION_SUFFIXES:
        return save_session(path, layerset)
    return export_layers(path, layerset)


def check_output(args: argparse.Namespace, out: Path, *inputs: str | os.PathLike[str]) -> None:
    """Refuse an ``out`` that is one of ``inputs``, or an existing session without --force."""
    refuse_input_as_output([("--out", out)], inputs)
    if out.suffix.lower() in SESSION_SUFFIXES:
        refuse_replacing("--out", out, "picking session", force=args.force)


def add_force_argument(parser: argparse.ArgumentParser) -> None:
    """The --force option (replace an existing session)."""
    parser.add_argument("--force", action="store_true", help="replace an existing session file")


def run(args: argparse.Namespace) -> int:
    check_output(args, Path(args.out), args.session)
    layerset = load_session(args.session)
    out = write_output(args.out, layerset)
    print(f"wrote {len(layerset)} layer(s) of {args.session} to {out}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "export",
        help="export the layers of a session file",
        description="Write the layers of a session as " + ", ".join(OUTPUT_SUFFIXES) + " file.",
    )
    parser.add_argument("session", metavar="SESSION.h5", help="session file")
    parser.add_argument(
        "--out", required=True, metavar="F", help="output file; the format follows its suffix"
    )
    add_force_argument(parser)
    parser.set_defaults(func=run)
