"""``alps-cli demo [--out-dir DIR] [--mode alps|global|both]``: the whole picking job on the
bundled sample transect, with its accuracy against the ground truth.

Every ground-truth layer is seeded once, on its true row at the first trace of the first file,
as a user would click it; the layers are then propagated through all files (ALPS' Next File).
The files are traced after an envelope (Hilbert magnitude) step, which keeps the rows of the
data, so the ground-truth rows of the sample files stay valid. Per file and mode, a CSV, a
GeoJSON and a session file are written to ``DIR``, and a per-layer accuracy table is printed:
mean absolute error (samples) and the fraction of traces within
:data:`TOLERANCE_SAMPLES` of the truth.
"""

from __future__ import annotations

import argparse
import csv
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from alps_app.errors import ALPSFormatError
from alps_app.io import read_radargram
from alps_app.io.radargram import Radargram
from alps_app.picking.commands import AddLayer
from alps_app.picking.export import write_csv, write_geojson
from alps_app.picking.layers import MODES, LayerSet
from alps_app.picking.propagation import propagate_transect
from alps_app.picking.session import save_session
from alps_app.processing import apply_recipe, recipe_from_dict
from alps_app.resources import sample_data_path

TOLERANCE_SAMPLES = 2
"""A pick within this many samples of the true row counts as correct."""

DEMO_RECIPE = {"step": [{"name": "envelope"}]}
"""Processing of the sample files before tracing (keeps every row and trace)."""

LAYER_TABLE = "transect_layers.csv"
FILE_PATTERN = "transect_*.DZT"


@dataclass(frozen=True)
class TruthLayer:
    """A ground-truth layer of the sample transect (``transect_layers.csv``)."""

    id: int
    name: str
    resolvable: bool


def _read_csv(path: Path) -> list[dict[str, str]]:
    try:
        with path.open(newline="") as fh:
            return list(csv.DictReader(fh))
    except OSError as exc:
        raise ALPSFormatError(path, f"cannot read ({exc.strerror})") from exc


def read_truth_layers(folder: Path) -> list[TruthLayer]:
    """The layers listed in ``transect_layers.csv`` of the sample folder."""
    path = folder / LAYER_TABLE
    try:
        return [
            TruthLayer(int(r["layer_id"]), r["name"], r["resolvable"] == "1")
            for r in _read_csv(path)
        ]
    except (KeyError, ValueError) as exc:
        raise ALPSFormatError(path, f"malformed layer table ({exc})") from exc


def read_truth_rows(path: Path, n_traces: int) -> dict[int, np.ndarray]:
    """True rows ``{layer id: int64 [n_traces]}`` of one file's ``*_truth.csv``."""
    rows: dict[int, np.ndarray] = {}
    try:
        for r in _read_csv(path):
            layer = rows.setdefault(int(r["layer_id"]), np.full(n_traces, -1, np.int64))
            layer[int(r["trace"])] = int(r["row"])
    except (KeyError, ValueError, IndexError) as exc:
        raise ALPSFormatError(path, f"malformed truth table ({exc})") from exc
    return rows


def pick_errors(picks: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """Absolute error (samples) per trace; a missing pick counts as an infinite error."""
    return np.where(picks >= 0, np.abs(picks - truth).astype(float), np.inf)


def sample_files(folder: Path) -> list[Path]:
    """The DZT files of the sample transect, in order."""
    files = sorted(folder.glob(FILE_PATTERN))
    if not files:
        raise ALPSFormatError(folder, "no sample transect files found")
    return files


def _layer_errors(layerset: LayerSet, name: str, truth: np.ndarray) -> np.ndarray:
    """:func:`pick_errors` of the layer called ``name`` (all infinite when it is missing)."""
    for layer in layerset:
        if layer.name == name:
            return pick_errors(layer.picks, truth)
    return np.full(truth.shape, np.inf)


def load_demo_radargram(path: Path) -> Radargram:
    """A sample file read and processed with :data:`DEMO_RECIPE`."""
    return apply_recipe(read_radargram(path), recipe_from_dict(DEMO_RECIPE, name="demo"))


def run_mode(
    radargrams: list[Radargram],
    truth_layers: list[TruthLayer],
    first_truth: dict[int, np.ndarray],
    mode: str,
) -> list[LayerSet]:
    """Seed every truth layer on file 1 (trace 0, true row) and propagate; one set per file."""
    first = LayerSet(radargram=radargrams[0])
    for layer in truth_layers:
        row = int(first_truth[layer.id][0])
        AddLayer(first, (0, row), mode=mode, name=layer.name).do()
    return [first, *propagate_transect(first, radargrams[1:])]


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


def write_outputs(out_dir: Path, files: list[Path], layersets: list[LayerSet], mode: str) -> None:
    """CSV, GeoJSON and session of every file, named ``<file stem>_<mode>.*``."""
    for path, ls in zip(files, layersets):
        stem = out_dir / f"{path.stem}_{mode}"
        write_csv(stem.with_suffix(".csv"), ls)
        write_geojson(stem.with_suffix(".geojson"), ls)
        save_session(out_dir / f"{path.stem}_{mode}_session.h5", ls)


def run(args: argparse.Namespace) -> int:
    folder = sample_data_path()
    files = sample_files(folder)
    truth_layers = read_truth_layers(folder)
    radargrams = [load_demo_radargram(p) for p in files]
    truths = [
        read_truth_rows(p.with_name(f"{p.stem}_truth.csv"), rg.n_traces)
        for p, rg in zip(files, radargrams)
    ]
    out_dir = Path(args.out_dir or tempfile.mkdtemp(prefix="alps-demo-"))
    out_dir.mkdir(parents=True, exist_ok=True)
    modes = MODES if args.mode == "both" else (args.mode,)
    n_traces = sum(rg.n_traces for rg in radargrams)
    print(f"sample transect: {len(files)} files, {n_traces} traces; outputs in {out_dir}")
    print(f"{'layer':<7}{'resolvable':>11}" + "".join(f"{m + ' MAE':>13}{'<=2':>8}" for m in modes))
    table = {}
    for mode in modes:
        layersets = run_mode(radargrams, truth_layers, truths[0], mode)
        write_outputs(out_dir, files, layersets, mode)
        table[mode] = accuracy_rows(layersets, truths, truth_layers)
    for k, layer in enumerate(truth_layers):
        cells = "".join(f"{table[m][k][1]:>13.2f}{table[m][k][2]:>8.1%}" for m in modes)
        print(f"{layer.name:<7}{'yes' if layer.resolvable else 'no':>11}{cells}")
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "demo",
        help="pick and propagate every layer of the bundled sample transect",
        description="Seed every ground-truth layer of the sample transect once, propagate it "
        "through all files, write the outputs and print the accuracy per layer and mode.",
    )
    parser.add_argument("--out-dir", metavar="DIR", help="output folder (default: a new temp dir)")
    parser.add_argument(
        "--mode", choices=(*MODES, "both"), default="both", help="tracing mode(s) (both)"
    )
    parser.set_defaults(func=run)
