"""The ground truth of the bundled sample transect, read in one place.

``sample_data/generate.py`` writes, next to the radargrams ``transect_001.DZT`` ...:

* ``transect_layers.csv``: one row per layer (``layer_id, name, resolvable, ...``); a layer is
  resolvable when the tracer can follow it (isolated from its neighbours);
* ``transect_001_truth.csv`` ...: per file, layer and trace the true row of the layer in the
  data as read (``layer_id, name, resolvable, trace, row, row_exact, twtt_ns``).

The demo (``alps-cli demo``, ``alps --demo``) and the tests read them through :func:`read_truth`
and :func:`read_truth_layers`.
"""

from __future__ import annotations

import csv
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from alps_app.errors import ALPSFormatError
from alps_app.resources import sample_data_path

LAYER_TABLE = "transect_layers.csv"
FILE_PATTERN = "transect_*.DZT"


@dataclass(frozen=True)
class TruthLayer:
    """A ground-truth layer of the sample transect (a row of ``transect_layers.csv``)."""

    id: int
    name: str
    resolvable: bool


@dataclass(frozen=True)
class FileTruth:
    """True position of every layer in one file.

    Attributes
    ----------
    rows
        ``{layer id: int64 [n_traces]}``: row of the layer (-1 where the table has none).
    twtt_ns
        ``{layer id: float64 [n_traces]}``: two-way travel time of the layer (ns, NaN: none).
    layers
        ``{layer id: TruthLayer}``: name and resolvability of each layer as this table gives
        them (the same as ``transect_layers.csv``).
    """

    rows: dict[int, np.ndarray]
    twtt_ns: dict[int, np.ndarray]
    layers: dict[int, TruthLayer]

    def stacked(self, ids: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
        """Rows (int64) and two-way times (ns) of the layers ``ids`` as ``[layer, trace]``."""
        return (
            np.array([self.rows[i] for i in ids], np.int64).reshape(len(ids), -1),
            np.array([self.twtt_ns[i] for i in ids], float).reshape(len(ids), -1),
        )


def _read_csv(path: Path) -> list[dict[str, str]]:
    try:
        with path.open(newline="") as fh:
            return list(csv.DictReader(fh))
    except OSError as exc:
        raise ALPSFormatError(path, f"cannot read ({exc.strerror})") from exc


def sample_files(folder: str | os.PathLike[str] | None = None) -> list[Path]:
    """The DZT files of the sample transect in ``folder`` (default: the bundled one), in order."""
    root = Path(folder) if folder is not None else sample_data_path()
    files = sorted(root.glob(FILE_PATTERN))
    if not files:
        raise ALPSFormatError(root, "no sample transect files found")
    return files


def truth_path(radargram: str | os.PathLike[str]) -> Path:
    """The ground-truth table of a sample radargram (``X.DZT`` -> ``X_truth.csv``)."""
    p = Path(radargram)
    return p.with_name(f"{p.stem}_truth.csv")


def read_truth_layers(folder: str | os.PathLike[str] | None = None) -> list[TruthLayer]:
    """The layers listed in ``transect_layers.csv`` of ``folder`` (default: the bundled one)."""
    path = (Path(folder) if folder is not None else sample_data_path()) / LAYER_TABLE
    try:
        return [
            TruthLayer(int(r["layer_id"]), r["name"], r["resolvable"] == "1")
            for r in _read_csv(path)
        ]
    except (KeyError, ValueError) as exc:
        raise ALPSFormatError(path, f"malformed layer table ({exc})") from exc


def read_truth(radargram: str | os.PathLike[str], n_traces: int | None = None) -> FileTruth:
    """The ground truth of one sample radargram (its ``*_truth.csv``).

    Parameters
    ----------
    radargram
        The sample file (``transect_001.DZT``) or its truth table itself.
    n_traces
        Length of the per-trace arrays (default: one past the largest trace in the table).
    """
    path = Path(radargram)
    if path.suffix.lower() != ".csv":
        path = truth_path(path)
    table = _read_csv(path)
    try:
        entries = [
            (int(r["layer_id"]), int(r["trace"]), int(r["row"]), float(r["twtt_ns"])) for r in table
        ]
        layers = {
            int(r["layer_id"]): TruthLayer(int(r["layer_id"]), r["name"], r["resolvable"] == "1")
            for r in table
        }
        n = n_traces if n_traces is not None else 1 + max((e[1] for e in entries), default=-1)
        rows: dict[int, np.ndarray] = {}
        twtt: dict[int, np.ndarray] = {}
        for layer_id, trace, row, t in entries:
            if layer_id not in rows:
                rows[layer_id] = np.full(n, -1, np.int64)
                twtt[layer_id] = np.full(n, np.nan)
            rows[layer_id][trace] = row
            twtt[layer_id][trace] = t
    except (KeyError, ValueError, IndexError) as exc:
        raise ALPSFormatError(path, f"malformed truth table ({exc})") from exc
    return FileTruth(rows, twtt, layers)


def truth_seeds(radargram: str | os.PathLike[str], trace: int) -> list[tuple[int, int]]:
    """Seeds ``(trace, row)`` on the resolvable layers at ``trace``; [] for a non-sample file."""
    path = Path(radargram)
    if not (truth_path(path).is_file() and (path.parent / LAYER_TABLE).is_file()):
        return []
    truth = read_truth(path)
    return [
        (trace, int(truth.rows[layer.id][trace]))
        for layer in read_truth_layers(path.parent)
        if layer.resolvable and layer.id in truth.rows and truth.rows[layer.id][trace] >= 0
    ]
