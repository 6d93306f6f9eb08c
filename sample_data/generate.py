"""Generate the bundled sample transect: three consecutive synthetic 400 MHz DZT files.

Run from the repository root with ``python sample_data/generate.py`` (optionally
``--out DIR``). The output is deterministic: the same files are written on every run.

Files written (see ``sample_data/README.md``):

* ``transect_001.DZT`` ... ``transect_003.DZT`` and their ``.DZG`` GPS records;
* ``transect_layers.csv``: one line per layer (id, name, resolvable, mean row);
* ``transect_001_truth.csv`` ...: per file, layer and trace, the true row of the layer *in
  the data as read by* :func:`alps_app.io.read_radargram` and its two-way time.

After writing, every file is read back and checked against the generated data and the truth.
"""

from __future__ import annotations

import argparse
import csv
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from alps_app.io import read_radargram
from alps_app.io.dzt import write_dzt
from alps_app.io.radargram import Radargram
from alps_app.synthetic import FirnLayers, peak_rows, synthetic_transect

SEED = 20170523
N_FILES = 3
TRACES_PER_FILE = 1000
SAMPLES_PER_TRACE = 2048
"""Samples per recorded trace in the DZT, the GSSI trace-header word included."""

FULL_SCALE_COUNTS = 30000.0
"""Largest absolute amplitude after scaling to 16-bit counts."""


def make_transect() -> tuple[list[Radargram], list[FirnLayers]]:
    """The synthetic files as they will be read back: rows of the data after the header word.

    The radargrams get ``first_sample = 1`` so that the DZT writer puts the GSSI header word in
    front of them and a reader that drops it (readgssi) returns exactly these rows.
    """
    files, truths = synthetic_transect(
        N_FILES,
        SAMPLES_PER_TRACE - 1,
        TRACES_PER_FILE,
        seed=SEED,
        layers=12,
        pairs=2,
        diffractions=6,
        bursts=4,
    )
    scale = FULL_SCALE_COUNTS / max(float(np.abs(f.data).max()) for f in files)
    scaled = [
        replace(f, data=np.rint(f.data * scale), first_sample=1, antenna="synthetic 400MHz")
        for f in files
    ]
    return scaled, truths


def write_layer_table(path: Path, truths: list[FirnLayers], rg: Radargram) -> None:
    """Write the layer identities: id, name, resolvable, mean row and two-way time."""
    rows = np.concatenate([t.rows for t in truths], axis=1)
    truth = truths[0]
    with path.open("w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(["layer_id", "name", "resolvable", "mean_row", "mean_twtt_ns"])
        for i, name in enumerate(truth.names):
            mean_row = float(np.mean(rows[i]))
            twtt = float(rg.twtt_ns(mean_row))
            out.writerow([i + 1, name, int(truth.resolvable[i]), f"{mean_row:.1f}", f"{twtt:.2f}"])


def write_truth_table(path: Path, truth: FirnLayers, rg: Radargram) -> None:
    """Write per layer and trace the layer identity, true row (the maximum), exact row, time."""
    layer, trace = np.meshgrid(np.arange(truth.n_layers), np.arange(rg.n_traces), indexing="ij")
    twtt = rg.twtt_ns(truth.rows)
    with path.open("w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(["layer_id", "name", "resolvable", "trace", "row", "row_exact", "twtt_ns"])
        for i, j, row, exact, t in zip(
            layer.ravel(), trace.ravel(), truth.peak_rows.ravel(), truth.rows.ravel(), twtt.ravel()
        ):
            identity = [i + 1, truth.names[i], int(truth.resolvable[i])]
            out.writerow([*identity, j, row, f"{exact:.3f}", f"{t:.4f}"])


def check_round_trip(path: Path, expected: Radargram, truth: FirnLayers) -> None:
    """Read ``path`` back and check data, positions and that the truth sits on maxima."""
    got = read_radargram(path)
    if got.data.shape != expected.data.shape or not np.array_equal(got.data, expected.data):
        raise SystemExit(f"{path}: data read back differ from the data written")
    if not np.allclose(got.lat, expected.lat, atol=1e-6):
        raise SystemExit(f"{path}: positions read back differ from the track written")
    near = np.abs(peak_rows(got.data, truth.rows) - truth.peak_rows) <= 1
    on_max = near[truth.resolvable].mean()
    if on_max < 0.97:
        raise SystemExit(f"{path}: only {on_max:.1%} of resolvable truth rows are on a maximum")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent)
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    files, truths = make_transect()
    for i, (rg, truth) in enumerate(zip(files, truths), start=1):
        dzt = args.out / f"transect_{i:03d}.DZT"
        write_dzt(dzt, rg, bits=16, gps=True)
        write_truth_table(args.out / f"transect_{i:03d}_truth.csv", truth, rg)
        check_round_trip(dzt, rg, truth)
        print(f"wrote {dzt.name}: {rg.n_samples} rows x {rg.n_traces} traces, {rg.length_m:.0f} m")
    write_layer_table(args.out / "transect_layers.csv", truths, files[0])
    return 0


if __name__ == "__main__":
    sys.exit(main())
