"""``alps-cli process IN --recipe R --out OUT.h5|OUT.sgy``: run a processing recipe on a radargram.

``R`` is a preset name (``default``: the thesis chain; ``none``: no processing) or a TOML/JSON
recipe file. The result, with its processing history, is written as an HDF5 radargram, or
exported as SEG-Y (sample interval and trace positions in the headers, the history in the
textual header). One progress line per step goes to standard error.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from alps_app.cli.info import add_selection_arguments
from alps_app.errors import ALPSParameterError
from alps_app.output_paths import refuse_input_as_output
from alps_app.progress import Task
from alps_app.resources import recipe_presets

OUT_SUFFIXES = (".h5", ".hdf5", ".sgy", ".segy")
"""Suffixes accepted for the output (lower case)."""


def _step_printer(n: int) -> Task:
    """A task printing ``[i/n] step`` on standard error before each of the ``n`` steps."""

    def show(fraction: float, name: str) -> None:
        if fraction < 1.0:
            print(f"[{round(fraction * n) + 1}/{n}] {name}", file=sys.stderr, flush=True)

    return Task(show)


def run(args: argparse.Namespace) -> int:
    """Read ``args.input``, apply ``args.recipe`` and write ``args.out``."""
    from alps_app.io import read_radargram, write_radargram
    from alps_app.processing import apply_recipe, load_recipe
    from alps_app.processing.summary import describe_change

    if Path(args.out).suffix.lower() not in OUT_SUFFIXES:
        raise ALPSParameterError(f"--out must be an HDF5 or SEG-Y file ({', '.join(OUT_SUFFIXES)})")
    refuse_input_as_output([("--out", args.out)], [args.input, args.recipe])
    recipe = load_recipe(args.recipe)
    rg = read_radargram(args.input, channel=args.channel, line=args.line, component=args.component)
    out = apply_recipe(rg, recipe, task=_step_printer(len(recipe)))
    write_radargram(args.out, out)
    print(
        f"wrote {args.out}: {out.n_samples} samples x {out.n_traces} traces, "
        f"{len(recipe)} step(s) of recipe {recipe.name!r}\n{describe_change(rg, out)}",
        file=sys.stderr,
    )
    return 0


def register(parser: argparse.ArgumentParser) -> None:
    """Add the ``process`` sub-command."""
    parser.description = "Run a processing recipe on a radargram and write the result as HDF5."
    parser.add_argument("input", type=Path, metavar="IN", help="radargram (any readable format)")
    parser.add_argument(
        "--recipe",
        default="default",
        help=f"preset ({', '.join(recipe_presets())}) or TOML/JSON recipe file (default: default)",
    )
    parser.add_argument("--out", type=Path, required=True, help="output HDF5 or SEG-Y file")
    add_selection_arguments(parser)
    parser.set_defaults(func=run)
