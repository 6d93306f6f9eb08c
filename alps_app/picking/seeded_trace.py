"""Tracing a layer again from every seed it was traced from (retrace with new settings).

A layer's :attr:`~alps_app.picking.layers.Layer.seeds` are the points it was traced from: the
first seeds the whole file, each later one comes from a region retrace that fixed a stretch.
Retracing the layer with new N/H/P/mode/polarity from its first seed alone would undo those
fixes, so :func:`trace_from_seeds` honours them all, as far as each mode can:

* ``global``: one path through the first seed with the later ones pinned
  (``extra_seeds`` of :func:`~alps_app.picking.tracer.trace_layer`), so every seed is on it;
* ``alps`` (no pins in the original algorithm): the file is split halfway between
  consecutive seeds (in trace order) and each part is traced from its own seed, as a region
  retrace around each later seed would.

A trace seeded twice keeps its latest seed (the latest fix of it).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.picking.tracer import PreparedRadargram, TraceResult, trace_layer
from alps_app.progress import Task, ensure_task


def distinct_seeds(seeds: Sequence[tuple[int, int]]) -> list[tuple[int, int]]:
    """``seeds`` in their order with only the latest seed of each trace kept."""
    latest = {int(t): k for k, (t, _) in enumerate(seeds)}
    return [(int(t), int(r)) for k, (t, r) in enumerate(seeds) if latest[int(t)] == k]


def trace_from_seeds(
    prepared: PreparedRadargram,
    seeds: Sequence[tuple[int, int]],
    N: int,
    H: int,
    P: int,
    mode: str,
    *,
    polarity: int = 1,
    task: Task | None = None,
) -> TraceResult:
    """Trace a layer over the whole file through all its ``seeds`` ((trace, row), first the
    seed of the layer, then those of its region retraces).

    N, H, P are the search, shift and peak windows in samples (thesis eq. 2.1). Any thread
    (nothing but ``prepared`` is read); ``task`` gets the fraction of the parts traced and is
    checked between them.

    Raises
    ------
    ALPSParameterError
        No seed, or seeds the tracer refuses (``global``: consecutive seeds more than H/2 rows
        per trace apart).
    Cancelled
        ``task`` was cancelled.
    """
    task = ensure_task(task)
    points = distinct_seeds(seeds)
    if not points:
        raise ALPSParameterError("a layer without seeds cannot be retraced")
    task.check("retrace")
    kw: dict[str, Any] = {"N": N, "H": H, "P": P, "mode": mode}
    kw.update(polarity=polarity, prepared=prepared)
    if mode == "global" or len(points) == 1:
        (t0, r0), *pins = points
        result = trace_layer(prepared, t0, r0, extra_seeds=pins, **kw)
        task.progress(1.0, "Retraced")
        return result
    return _trace_parts(prepared, sorted(points), kw, task)


def _trace_parts(
    prepared: PreparedRadargram,
    points: list[tuple[int, int]],
    kw: dict[str, Any],
    task: Task,
) -> TraceResult:
    """Each seed traces the traces nearer to it than to its neighbours (``alps`` mode)."""
    traces = [t for t, _ in points]
    cuts = [0, *((a + b + 1) // 2 for a, b in zip(traces[:-1], traces[1:])), prepared.n_traces]
    parts = []
    for k, (t, r) in enumerate(points):
        task.check("retrace")
        parts.append(trace_layer(prepared, t, r, start=cuts[k], stop=cuts[k + 1] - 1, **kw))
        task.progress((k + 1) / len(points), f"Retraced {k + 1} of {len(points)} parts")
    owner = np.repeat(np.arange(len(points)), np.diff(cuts))

    def joined(name: str) -> np.ndarray:
        stacked = np.stack([np.asarray(getattr(p, name)) for p in parts])
        return stacked[owner, np.arange(owner.size)]

    warnings = tuple(w for p in parts for w in p.warnings)
    return TraceResult(
        picks=joined("picks"),
        cost=joined("cost"),
        margin=joined("margin"),
        confidence=joined("confidence"),
        status=_joined_status([p.status for p in parts]),
        warnings=warnings,
        flags=joined("low_confidence"),
    )


def _joined_status(statuses: list[str]) -> str:
    """The status of the parts together: the first part's backward end, the last's forward."""
    backward = statuses[0] in ("edge_backward", "edge_both")
    forward = statuses[-1] in ("edge_forward", "edge_both")
    if backward and forward:
        return "edge_both"
    return "edge_backward" if backward else "edge_forward" if forward else "ok"
