"""``alps-cli trace IN --seed TRACE:SAMPLE ... --out OUT``: trace layers from seed points.

Every seed becomes its own layer, traced across the whole file with the given windows. Seeds
are 0-based trace and row of the data as traced (after the recipe, if any).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import TYPE_CHECKING

from alps_app.errors import ALPSParameterError
from alps_app.picking.tracer import DEFAULT_MODE, MODES

from .export import OUTPUT_SUFFIXES, add_force_argument, check_output
from .geo_options import add_geo_arguments, apply_depth_model

if TYPE_CHECKING:
    from alps_app.io.radargram import Radargram
    from alps_app.picking.layers import Layer

NO_RECIPE = "none"


def read_processed(path: str | os.PathLike[str], recipe: str = NO_RECIPE) -> Radargram:
    """Read a radargram and apply a processing recipe (``"none"``: the data as stored)."""
    from alps_app.io import read_radargram
    from alps_app.processing import apply_recipe, load_recipe

    rg = read_radargram(path)
    if recipe == NO_RECIPE:
        return rg
    return apply_recipe(rg, load_recipe(recipe))


def parse_seed(text: str) -> tuple[int, int]:
    """``"TRACE:SAMPLE"`` as a pair of ints (argparse type)."""
    try:
        trace, sample = (int(v) for v in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"a seed is TRACE:SAMPLE, got {text!r}") from None
    return trace, sample


def layer_summary(layer: Layer) -> str:
    """One line describing a traced layer."""
    traced = int(layer.valid.sum())
    flagged = int(layer.low_confidence.sum())
    return (
        f"  layer {layer.id} {layer.name!r}: {traced}/{layer.n_traces} traces picked, "
        f"{flagged} low-confidence (N={layer.N} H={layer.H} P={layer.P} {layer.mode})"
    )


MAX_WINDOW = 32_768
"""Largest window (samples) accepted for any trace length: the longest GSSI trace."""


def add_window_arguments(parser: argparse.ArgumentParser) -> None:
    """The --N/--H/--P/--mode/--polarity options."""
    parser.add_argument("--N", type=int, default=200, help="search window, samples (200)")
    parser.add_argument("--H", type=int, default=20, help="shift window, samples (20)")
    parser.add_argument("--P", type=int, default=4, help="peak window, samples (4)")
    parser.add_argument(
        "--mode",
        choices=MODES,
        default=DEFAULT_MODE,
        help=f"tracing mode ({DEFAULT_MODE}; alps: the original ALPS algorithm)",
    )
    parser.add_argument(
        "--polarity", type=int, choices=(1, -1), default=1, help="1: maxima, -1: minima"
    )


def run(args: argparse.Namespace) -> int:
    from alps_app.picking.commands import AddLayers
    from alps_app.picking.layers import LayerSet
    from alps_app.picking.transect import write_layers

    out = Path(args.out)
    if out.suffix.lower() not in OUTPUT_SUFFIXES:
        raise ALPSParameterError(f"--out must end in one of {', '.join(OUTPUT_SUFFIXES)}")
    check_output(args, out, args.input, args.recipe, args.depth_model)
    rg = read_processed(args.input, args.recipe)
    longest = max(rg.n_samples, MAX_WINDOW)  # a window is clipped to the trace...
    for name in ("N", "H", "P"):  # ...but one of 10**9 samples is allocated first
        if getattr(args, name) > longest:
            raise ALPSParameterError(
                f"--{name} {getattr(args, name)}: a window is at most {longest} samples (the "
                f"longer of {MAX_WINDOW} and the {rg.n_samples} samples of {args.input})"
            )
    layerset = LayerSet(radargram=rg)
    apply_depth_model(args, [layerset])
    command = AddLayers(
        layerset, args.seed, args.N, args.H, args.P, args.mode, polarity=args.polarity
    )
    command.do()
    for layer, result in zip(command.layers, command.results):
        for warning in result.warnings:
            print(f"  warning ({layer.name}): {warning}")
    write_layers(out, layerset, args.crs)
    print(f"traced {len(layerset)} layer(s) on {args.input} -> {out}")
    for layer in layerset:
        print(layer_summary(layer))
    return 0


def register(parser: argparse.ArgumentParser) -> None:
    parser.description = (
        "Trace one layer per --seed across a radargram (together, keeping their order) and "
        "write the layers."
    )
    parser.add_argument("input", metavar="IN", help="radargram file")
    parser.add_argument(
        "--seed",
        action="append",
        required=True,
        type=parse_seed,
        metavar="TRACE:SAMPLE",
        help="seed point (0-based trace and row); repeat for several layers",
    )
    add_window_arguments(parser)
    parser.add_argument(
        "--recipe",
        default=NO_RECIPE,
        metavar="none|default|R",
        help="processing before tracing: none (data as stored), a preset name or a recipe file",
    )
    parser.add_argument(
        "--out", required=True, metavar="OUT", help="output: " + "|".join(OUTPUT_SUFFIXES)
    )
    add_geo_arguments(parser)
    add_force_argument(parser)
    parser.set_defaults(func=run)
