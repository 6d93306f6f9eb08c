"""``alps-cli crossovers SESSION.h5... --out crossovers.csv [--max-distance M]``: where the
tracks of the sessions' files cross (or one file crosses itself), and the depth misfit of every
layer name they share there (:mod:`alps_app.picking.crossovers`). Files without GPS are skipped
with a note."""

from __future__ import annotations

import argparse
from pathlib import Path

from alps_app.errors import ALPSParameterError
from alps_app.output_paths import refuse_input_as_output
from alps_app.picking.crossovers import DEFAULT_MAX_DISTANCE_M, crossovers, write_crossovers
from alps_app.picking.session import load_session

from .export import session_files
from .geo_options import apply_depth_model


def run(args: argparse.Namespace) -> int:
    if not (args.max_distance > 0):
        raise ALPSParameterError(f"--max-distance must be > 0 m, got {args.max_distance}")
    out = Path(args.out)
    if out.suffix.lower() != ".csv":
        raise ALPSParameterError("--out must end in .csv")
    paths = session_files(args.session)
    refuse_input_as_output([("--out", out)], [*paths, args.depth_model])
    layersets = [load_session(p) for p in paths]
    apply_depth_model(args, layersets)
    names = [Path(ls.ref.source).name or p.name for p, ls in zip(paths, layersets)]
    rows, notes = crossovers(list(zip(names, layersets)), args.max_distance)
    for note in notes:
        print(f"note: {note}")
    write_crossovers(out, rows)
    n_crossings = len({(r.file_a, r.trace_a, r.file_b, r.trace_b) for r in rows})
    print(f"{n_crossings} crossover(s), {len(rows)} row(s) -> {out}")
    return 0


def register(parser: argparse.ArgumentParser) -> None:
    parser.description = (
        "Find where the GPS tracks of the sessions' files come within "
        "--max-distance of each other (or of themselves) and write, for every layer name two "
        "crossing files share, both depths and the misfit."
    )
    parser.add_argument(
        "session", nargs="+", metavar="SESSION.h5|DIR", help="session file(s) or folder(s)"
    )
    parser.add_argument("--out", required=True, metavar="crossovers.csv", help="output CSV")
    parser.add_argument(
        "--max-distance",
        type=float,
        default=DEFAULT_MAX_DISTANCE_M,
        metavar="M",
        help=f"tracks closer than this cross, m ({DEFAULT_MAX_DISTANCE_M:g})",
    )
    parser.add_argument(
        "--depth-model",
        metavar="VALUE|FILE.csv|FILE.toml",
        help="depth model for every file (default: each session's own)",
    )
    parser.set_defaults(func=run)
