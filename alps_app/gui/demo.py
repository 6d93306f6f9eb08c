"""The bundled sample transect as the ``--demo`` option opens it."""

from __future__ import annotations

import csv
from pathlib import Path

from alps_app.resources import sample_data_path


def demo_files() -> list[Path]:
    """The radargrams of the sample transect, in transect order."""
    return sorted(sample_data_path().glob("transect_*.DZT"))


def demo_seeds(radargram: Path, trace: int) -> list[tuple[int, int]]:
    """Seeds ``(trace, row)`` on the resolvable sample layers at ``trace``, from the ground truth.

    Reads ``transect_layers.csv`` (which layers are resolvable) and the file's
    ``<name>_truth.csv`` (true row of every layer at every trace); empty when they are missing.
    """
    layers_csv = radargram.with_name("transect_layers.csv")
    truth_csv = radargram.with_name(f"{radargram.stem}_truth.csv")
    if not (layers_csv.is_file() and truth_csv.is_file()):
        return []
    with layers_csv.open(newline="") as fh:
        resolvable = {int(r["layer_id"]) for r in csv.DictReader(fh) if r["resolvable"] == "1"}
    seeds = []
    with truth_csv.open(newline="") as fh:
        for r in csv.DictReader(fh):
            if int(r["trace"]) == trace and int(r["layer_id"]) in resolvable:
                seeds.append((trace, int(r["row"])))
    return seeds
