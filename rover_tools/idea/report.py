"""Reports of replays: the JSON document and the metrics CSV of ``rover-tools idea replay``.

JSON layout::

    {"logs": [{"log": PATH, "n_samples": N,
               "detections": [{"index": I, "t_s": T, "v_mps": V, "pair": NAME}, ...],
               "metrics": {"stop_distance_m", "stop_time_s", "velocity_at_detect_mps",
                           "distance_to_stop_m", "time_to_stop_s", "early",
                           "detection_index",
                           "alarms": [{"index", "t_s", "v_mps", "distance_to_stop_m",
                                       "time_to_stop_s", "kind"}, ...]}}, ...],
     "summary": {FIELD: {"avg", "min", "max", "n"}, ...}}

``detections`` lists every detection of the log; the metrics are those of the detection that
belongs to the immobilization (``detection_index``), the others are ``alarms``
(:mod:`rover_tools.idea.metrics`). ``index`` is 0-based; undefined metrics are ``null``. The
CSV has one row per log with the same metrics, the number of detections and their 0-based
indices separated by spaces, and the alarms as ``index@speed_m_s`` separated by spaces.
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Sequence
from os import PathLike
from pathlib import Path
from typing import Any

from alps_app.atomic import atomic_write
from rover_tools.idea.metrics import METRIC_KEYS, summarize
from rover_tools.idea.replay import Replay

CSV_COLUMNS = ("log", "n_samples", "n_detections", "detections", *METRIC_KEYS)


def _names(replays: Sequence[Replay], names: Sequence[str] | None) -> list[str | None]:
    return [None] * len(replays) if names is None else [str(n) for n in names]


def _csv_cell(key: str, value: Any) -> Any:
    """A metric as its CSV cell: empty when undefined, the alarms as ``index@speed``."""
    if key == "alarms":
        return " ".join(f"{a['index']}@{a['v_mps']:.3g}" for a in value)
    return "" if value is None else value


def replay_document(replays: Sequence[Replay], names: Sequence[str] | None = None) -> dict:
    """The JSON document of several replays (layout in the module documentation).

    ``names`` are the ``"log"`` entries (the logs' paths); their sources by default.
    """
    return {
        "logs": [r.as_dict(n) for r, n in zip(replays, _names(replays, names))],
        "summary": summarize([r.metrics for r in replays]),
    }


def metrics_csv(replays: Sequence[Replay], names: Sequence[str] | None = None) -> str:
    """The metrics table of several replays as CSV text (``names`` as in
    :func:`replay_document`)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for r, name in zip(replays, _names(replays, names)):
        row = r.as_dict(name)
        m = row["metrics"]
        writer.writerow(
            [
                row["log"],
                row["n_samples"],
                len(r.detections),
                " ".join(str(i) for i in r.detection_indices),
                *(_csv_cell(k, m[k]) for k in METRIC_KEYS),
            ]
        )
    return out.getvalue()


def write_text(path: str | PathLike[str], text: str) -> Path:
    """Write text to a file atomically and return the path."""
    return atomic_write(path, lambda tmp: tmp.write_text(text, encoding="utf-8", newline="\n"))


def document_json(replays: Sequence[Replay], names: Sequence[str] | None = None) -> str:
    """:func:`replay_document` serialised as indented JSON."""
    return json.dumps(replay_document(replays, names), indent=2) + "\n"
