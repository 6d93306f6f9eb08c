"""The layers beside a layer added one click at a time, retraced with it in their stack.

A layer clicked into a file is traced with the layers picked before it as its stack
(:func:`~alps_app.picking.tracer.trace_layer_in_stack`), but they were traced without it. On
close firn layers (10-17 samples apart) one of them may have slid onto the new layer's
reflector, or shifted the other way by one reflector, over a long stretch, and the new layer is
then held off its own crest or left to follow a wrong one. :func:`retrace_neighbours` retraces
the layers just above and below the new one at its seed trace, each with all the others (the
new one included) as its stack. A retrace that moves a layer (:func:`moved`) is taken only if
the tracer's review flags prefer the new position (:data:`FLAG_DROP`) or the layer sat on the
crest of the layer beside it, the new one or the one retraced before it (:func:`_sat_on`), and
then the next layer beyond it on that side is retraced too, up to :data:`WALK_LAYERS` layers
on each side; a retrace that moves nothing is taken (its flags are those of the new stack) and
ends the walk on its side. A layer the user edited by hand
(:attr:`~alps_app.picking.layers.Layer.edited`), pinned by a region retrace (more than one
seed) or traced in ``alps`` mode is kept as it is and ends the walk on its side. The other
layers the new stack shows off their place (:func:`review_stack`) are retraced in it too, the
nearest first, with the same test of their flags, or else flagged there: a layer traced alone
before the stack existed is put back on its reflector, or flagged, once the stack shows it.

Measured with ``PYTHONPATH=. python benchmarks/accuracy_tracer.py --clicks --hard-seeds A:B``
(:func:`~alps_app.synthetic.synthetic_close_firn`, every layer clicked from the top down at its
visible seed; layers following a neighbour and traces within 2 samples, before -> with the
walk -> with the review of the stack too): seeds 0-3 26 -> 2 -> 1 of 117 layers, 93.8 -> 99.7
-> 99.7 %; 4-7 27 -> 7 -> 2 of 114, 93.6 -> 98.6 -> 99.5 %; 8-11 24 -> 2 -> 1 of 113, 93.8 ->
99.4 -> 99.5 %; 12-15 24 -> 6 -> 0 of 107, 93.1 -> 98.6 -> 99.9 %; 16-19 27 -> 5 -> 2 of 119,
95.3 -> 99.6 -> 99.8 %; 20-23 19 -> 1 -> 0 of 108, 94.8 -> 99.9 -> 99.9 %. All traced together
(:func:`~alps_app.picking.tracer.trace_layers`) leaves 0-4 per group. A click costs its own
trace in the stack and one more per layer retraced: on the 20,000 traces with 37 layers traced
alone of ``benchmarks/bench_click.py`` 4.0-4.4 s (3.1 s with the walk alone, same run) instead
of 0.4 s, in the window's worker.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from alps_app.picking.confidence import stack_flags
from alps_app.picking.joint_tracing import SEPARATION_ROWS
from alps_app.picking.layers import Layer
from alps_app.picking.seeded_trace import distinct_seeds
from alps_app.picking.tracer import PreparedRadargram, TraceResult, trace_layer_in_stack
from alps_app.progress import Task, ensure_task

WALK_LAYERS = 4
"""Most layers retraced on each side of a new layer."""

MOVE_ROWS = SEPARATION_ROWS
"""A retrace that changes a pick by more than this (rows) moves the layer there."""

MOVE_TRACES = 20
"""Traces a retrace must move (:data:`MOVE_ROWS`) for the walk to go on to the next layer:
a neighbour retraced with one more layer in its stack changes a few tens of picks by a row or
two without leaving its reflector."""


FLAG_DROP = 0.1
"""Least drop of the share of flagged traces over the traces a retrace moves a layer on for
the move to be taken. A layer that slid onto a neighbour's crest is flagged there nearly
everywhere and not once back on its own; a layer moved inside a noise burst, or onto the
wrong crest by a stack that is itself wrong there, is flagged as much as before: on
``synthetic_close_firn(512, 1000, seed=21)`` taking every move left 74.7 % of the traces
within 2 samples and 6 layers following a neighbour, this rule 95.3 % and 1."""


def retraceable(layer: Layer) -> bool:
    """Whether a neighbour may be retraced: ``global``, not edited by hand, one seed."""
    return layer.mode == "global" and not layer.edited and len(distinct_seeds(layer.seeds)) == 1


def seed_traces(layers: Sequence[Layer], default: int) -> list[int]:
    """The trace of each layer's first seed; ``default`` for a layer without one (imported)."""
    return [layer.seeds[0][0] if layer.seeds else default for layer in layers]


def moved_traces(old: np.ndarray, new: np.ndarray) -> np.ndarray:
    """bool ``[trace]``: where picks ``new`` left ``old`` (int rows, -1 untraced) by more than
    :data:`MOVE_ROWS` rows, or were traced or untraced."""
    old, new = np.asarray(old), np.asarray(new)
    return ((old >= 0) != (new >= 0)) | (np.abs(new - old) > MOVE_ROWS)


def moved(left: np.ndarray) -> bool:
    """Whether a retrace moved a layer: ``left`` (bool ``[trace]``, :func:`moved_traces`) on
    :data:`MOVE_TRACES` traces or more."""
    return int(np.count_nonzero(left)) >= MOVE_TRACES


def _clears_flags(old_flags: np.ndarray, new_flags: np.ndarray, left: np.ndarray) -> bool:
    """Whether the traces ``left`` (bool, where a retrace moves a layer) are flagged for review
    at least :data:`FLAG_DROP` less often with ``new_flags`` than with ``old_flags``: the
    tracer's own flags prefer the new position."""
    return float(np.mean(new_flags[left])) <= float(np.mean(old_flags[left])) - FLAG_DROP


SAT_ON_ROWS = 2
"""A layer within this many rows of another sits on the other's crest."""


def _sat_on(old: np.ndarray, other: np.ndarray, left: np.ndarray) -> bool:
    """Whether ``old`` picks sat on the crest of the ``other`` layer (:data:`SAT_ON_ROWS`) on
    at least half of the traces ``left`` (bool, where a retrace moves them): two layers never
    share a crest, and the one retraced with the other in its stack is the one that left it."""
    both = (old[left] >= 0) & (other[left] >= 0)
    on = both & (np.abs(old[left] - other[left]) <= SAT_ON_ROWS)
    return bool(np.mean(on) >= 0.5)


def retrace_neighbours(
    prepared: PreparedRadargram,
    layers: Sequence[Layer],
    new: int,
    task: Task | None = None,
) -> dict[int, TraceResult]:
    """Retrace the layers beside ``layers[new]`` with it in their stack (see the module).

    Parameters
    ----------
    prepared
        The file's radargram, prepared for the tracer.
    layers
        The ``global`` layers of one polarity of the file, the new one (traced) at index
        ``new``; only read.
    task
        Checked before each retrace (``Cancelled``), given the fraction of the walk done.

    Returns
    -------
    dict
        Index in ``layers`` -> the layer's new trace, for the layers retraced (a layer not
        retraced, or whose retrace failed, is absent).
    """
    task = ensure_task(task)
    picks, confidence = _stack_arrays(layers, {})
    t = layers[new].seeds[0][0]
    seeds = seed_traces(layers, t)
    at_seed = [k for k in np.argsort(picks[:, t], kind="stable") if picks[k, t] >= 0]
    if new not in at_seed:
        return {}
    here = at_seed.index(new)
    sides = [at_seed[here - 1 :: -1] if here else [], at_seed[here + 1 :]]
    walk = [side[:WALK_LAYERS] for side in sides]
    total, done = max(1, sum(map(len, walk))), 0
    results: dict[int, TraceResult] = {}
    for side in walk:
        beside = new  # the layer next to ``k`` on the new layer's side
        for k in side:
            layer = layers[k]
            if not retraceable(layer):
                break
            task.check(f"retracing {layer.name} beside the new layer")
            result = _retrace(prepared, layer, k, picks, confidence, seeds)
            done += 1
            task.progress(done / total, f"Retraced {layer.name}")
            if result is None:
                break
            left = moved_traces(picks[k], result.picks)
            went = moved(left)
            if went and not (
                _clears_flags(layer.low_confidence, result.low_confidence, left)
                or _sat_on(picks[k], picks[beside], left)
            ):
                break
            beside = k
            results[int(k)] = result
            picks[k], confidence[k] = result.picks, result.confidence
            if not went:
                break
    return results


def _retrace(
    prepared: PreparedRadargram,
    layer: Layer,
    k: int,
    picks: np.ndarray,
    confidence: np.ndarray,
    seeds: list[int],
) -> TraceResult | None:
    """Layer ``k`` traced again from its seed with all the other layers as its stack; None
    when the tracer did not trace it (the layer is kept)."""
    t, row = layer.seeds[0]
    if picks[k, t] >= 0:
        row = int(picks[k, t])  # the row the seed snapped to
    others = np.arange(len(picks)) != k
    result = trace_layer_in_stack(
        prepared, t, row, picks[others], confidence[others],
        [s for s, keep in zip(seeds, others) if keep],
        layer.N, layer.H, layer.P, polarity=layer.polarity,
    )  # fmt: skip
    return result if result.status == "ok" else None


REVIEW_LAYERS = 2
"""Most layers a click retraces where the new stack shows them off their place
(:func:`review_stack`), those nearest the new layer first. Over the seeds 0-23 of
``benchmarks/accuracy_tracer.py --clicks``, 1 leaves 11 of 678 layers following a neighbour,
2 and 4 leave 6."""


def review_stack(
    prepared: PreparedRadargram,
    layers: Sequence[Layer],
    new: int,
    retraced: dict[int, TraceResult],
    task: Task | None = None,
) -> tuple[dict[int, TraceResult], dict[int, np.ndarray]]:
    """Retrace, or flag, the other layers where the new stack shows them off their place.

    A layer traced before the layers around it were picked (the first of a file, alone)
    follows the stack it was traced in; the stack of ``layers`` (``retraced`` ones, see
    :func:`retrace_neighbours`, at their new picks, the new one at ``new``) may now show it
    left its place (:func:`~alps_app.picking.confidence.stack_flags`, from each layer's seed),
    and a trace with them all in its stack can put it back. Of the :func:`retraceable` layers
    not retraced yet, those the stack shows off their place on at least :data:`MOVE_TRACES`
    traces, at most :data:`REVIEW_LAYERS` of them, the nearest the new one at its seed trace
    first, are retraced with all the others as their stack. A retrace is taken only if it
    moves the layer (:func:`moved`) and its flags over the moved traces are at least
    :data:`FLAG_DROP` fewer than its review flags with the stack's added: a retrace that
    moves a layer by a row or two on a few traces is not worth a change of picks the user did
    not ask for. The other layers get the stack's flags added (only added: those a retrace
    would drop stay until the layer is retraced).

    ``task`` is checked before each retrace. Returns index in ``layers`` -> the new trace of
    each layer retraced, and index -> bool ``[trace]`` flags of each layer whose flags gain a
    trace.
    """
    task = ensure_task(task)
    picks, confidence = _stack_arrays(layers, retraced)
    t = layers[new].seeds[0][0]
    seeds = seed_traces(layers, t)
    review = [
        k for k, layer in enumerate(layers) if k != new and k not in retraced and retraceable(layer)
    ]
    shown = stack_flags(picks, seeds, review)
    left = {k: shown[k] & (picks[k] >= 0) for k in review}
    flags = {k: layers[k].low_confidence | left[k] for k in review}
    depth = {int(k): n for n, k in enumerate(np.argsort(picks[:, t], kind="stable"))}
    chosen = sorted(
        (k for k in review if np.count_nonzero(left[k]) >= MOVE_TRACES),
        key=lambda k: abs(depth[k] - depth[new]) if picks[k, t] >= 0 else len(layers),
    )[:REVIEW_LAYERS]
    results: dict[int, TraceResult] = {}
    for done, k in enumerate(chosen):
        layer = layers[k]
        task.check(f"retracing {layer.name} in the new stack")
        result = _retrace(prepared, layer, k, picks, confidence, seeds)
        task.progress((done + 1) / len(chosen), f"Retraced {layer.name}")
        if result is None:
            continue
        went = moved_traces(picks[k], result.picks)
        if not (moved(went) and _clears_flags(flags[k], result.low_confidence, went)):
            continue
        results[k] = result
        picks[k], confidence[k] = result.picks, result.confidence
    gained = {
        k: f for k, f in flags.items() if k not in results and np.any(f & ~layers[k].low_confidence)
    }
    return results, gained


def _stack_arrays(
    layers: Sequence[Layer], retraced: dict[int, TraceResult]
) -> tuple[np.ndarray, np.ndarray]:
    """Picks (int64) and confidence (float) ``[layer, trace]`` of ``layers``, those of
    ``retraced`` (index -> new trace) at their new values: copies, changed as the walk goes."""
    latest = [retraced.get(k, layer) for k, layer in enumerate(layers)]
    return (
        np.array([x.picks for x in latest], np.int64),
        np.array([x.confidence for x in latest], float),
    )
