"""``alps-cli demo [--out-dir DIR] [--mode alps|global|both]``: the whole picking job on the
bundled sample transect, with its accuracy against the ground truth.

Every ground-truth layer is seeded once, on its true row at the first trace of the first file,
as a user would click it; the layers are then propagated through all files (ALPS' Next File).
The files are traced after an envelope (Hilbert magnitude) step, which keeps the rows of the
data, so the ground-truth rows of the sample files stay valid. Per file and mode, a CSV, a
GeoJSON and a session file are written to ``DIR/<mode>``, and a per-layer accuracy table is
printed: mean absolute error (samples) and the fraction of traces within
:data:`TOLERANCE_SAMPLES` of the truth.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from alps_app.picking.tracer import MODES
from alps_app.sample_truth import TruthLayer, read_truth, read_truth_layers, sample_files

if TYPE_CHECKING:
    from alps_app.io.radargram import Radargram
    from alps_app.picking.layers import LayerSet
    from alps_app.picking.transect import Transect

TOLERANCE_SAMPLES = 2
"""A pick within this many samples of the true row counts as correct."""

DEMO_RECIPE = {"step": [{"name": "envelope"}]}
"""Processing of the sample files before tracing (keeps every row and trace)."""


def pick_errors(picks: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """Absolute error (samples) per trace; a missing pick counts as an infinite error."""
    return np.where(picks >= 0, np.abs(picks - truth).astype(float), np.inf)


def _layer_errors(layerset: LayerSet, name: str, truth: np.ndarray) -> np.ndarray:
    """:func:`pick_errors` of the layer called ``name`` (all infinite when it is missing)."""
    for layer in layerset:
        if layer.name == name:
            return pick_errors(layer.picks, truth)
    return np.full(truth.shape, np.inf)


def load_demo_radargram(path: Path) -> Radargram:
    """A sample file read and processed with :data:`DEMO_RECIPE`."""
    from alps_app.io import read_radargram
    from alps_app.processing import apply_recipe, recipe_from_dict

    return apply_recipe(read_radargram(path), recipe_from_dict(DEMO_RECIPE, name="demo"))


def run_mode(
    files: list[Path],
    truth_layers: list[TruthLayer],
    first_truth: dict[int, np.ndarray],
    mode: str,
) -> Transect:
    """Seed every truth layer on file 1 (trace 0, true row) and propagate through the others.

    The files are a :class:`~alps_app.picking.transect.Transect` read with
    :func:`load_demo_radargram`, so the run is the app's Load GPR File, Add Layer and
    Propagate to All Following Files.
    """
    from alps_app.picking.commands import AddLayer
    from alps_app.picking.transect import Transect

    transect = Transect(reader=load_demo_radargram, use_sessions=False)
    first = transect.open(files).layers
    for layer in truth_layers:
        row = int(first_truth[layer.id][0])
        transect.push(AddLayer(first, (0, row), mode=mode, name=layer.name))
    transect.attach_propagated(transect.propagate_following(range(1, len(files))))
    return transect


def accuracy_rows(
    layersets: list[LayerSet], truths: list[dict[int, np.ndarray]], truth_layers: list[TruthLayer]
) -> list[tuple[TruthLayer, float, float]]:
    """Per truth layer: mean absolute error (samples) and fraction within the tolerance.

    Picked layers are matched to the truth by name (propagation leaves out a layer that has
    nothing to continue from; all its traces of that file then count as misses).
    """
    out = []
    for layer in truth_layers:
        errors = np.concatenate(
            [_layer_errors(ls, layer.name, t[layer.id]) for ls, t in zip(layersets, truths)]
        )
        finite = errors[np.isfinite(errors)]
        mae = float(finite.mean()) if finite.size else float("nan")
        out.append((layer, mae, float(np.mean(errors <= TOLERANCE_SAMPLES))))
    return out


def write_outputs(out_dir: Path, transect: Transect) -> None:
    """CSV, GeoJSON and session of every file in ``out_dir``: ``<file stem>.csv``,
    ``<file stem>.geojson`` and the session where the app finds it (``<file stem>_layers.h5``)."""
    from alps_app.picking.export import write_csv, write_geojson
    from alps_app.picking.transect import session_path

    out_dir.mkdir(parents=True, exist_ok=True)
    for index, f in enumerate(transect.files):
        write_csv(out_dir / f"{f.path.stem}.csv", f.layers)
        write_geojson(out_dir / f"{f.path.stem}.geojson", f.layers)
        transect.save(index, session_path(f.path, out_dir))


def run(args: argparse.Namespace) -> int:
    files = sample_files()
    truth_layers = read_truth_layers(files[0].parent)
    truths = [read_truth(p).rows for p in files]
    out_dir = Path(args.out_dir or tempfile.mkdtemp(prefix="alps-demo-"))
    modes = MODES if args.mode == "both" else (args.mode,)
    n_traces = sum(len(next(iter(t.values()))) for t in truths)
    print(f"sample transect: {len(files)} files, {n_traces} traces; outputs in {out_dir}/<mode>")
    print(f"{'layer':<7}{'resolvable':>11}" + "".join(f"{m + ' MAE':>13}{'<=2':>8}" for m in modes))
    table = {}
    for mode in modes:
        transect = run_mode(files, truth_layers, truths[0], mode)
        write_outputs(out_dir / mode, transect)
        layersets = [f.layers for f in transect.files]
        table[mode] = accuracy_rows(layersets, truths, truth_layers)
    for k, layer in enumerate(truth_layers):
        cells = "".join(f"{table[m][k][1]:>13.2f}{table[m][k][2]:>8.1%}" for m in modes)
        print(f"{layer.name:<7}{'yes' if layer.resolvable else 'no':>11}{cells}")
    return 0


def register(parser: argparse.ArgumentParser) -> None:
    parser.description = (
        "Seed every ground-truth layer of the sample transect once, propagate it "
        "through all files, write the outputs and print the accuracy per layer and mode."
    )
    parser.add_argument("--out-dir", metavar="DIR", help="output folder (default: a new temp dir)")
    parser.add_argument(
        "--mode", choices=(*MODES, "both"), default="both", help="tracing mode(s) (both)"
    )
    parser.set_defaults(func=run)
