"""Joint tracing of the seeded layers of one file: reflectors keep their order.

Internal reflection horizons in firn are nearly conformal and never cross, and two layers never
sit on the same crest. A single ``global`` path (:mod:`alps_app.picking.viterbi`) does not know
that: where a weak layer fades beside a strong one, or a noise burst covers a steep section, its
cheapest path can slide onto the neighbour's crest and follow it to the end of the file. The
layers of a file traced together (:func:`alps_app.picking.tracer.trace_layers`):

1. each layer is traced alone;
2. each is traced again steered by the slope of the stack around it (:func:`stack_guides`)
   instead of its own: through a noise burst over the deep layers of a steep section, the
   coherent layers above carry the slope; through a burst over all depths, the shift of the
   stack from one side to the other, measured by correlating the traces on both sides
   (:func:`correlation_curve`, :func:`stack_shifts`);
3. each layer's path is trusted from its seed up to its first jump off the stack's slope
   (:func:`stack_moves`, :func:`trusted_span`), and the layers are ordered by depth from their
   seeds (:func:`depth_order`);
4. the layers whose path is not trusted everywhere are retraced, the most confident first,
   between their neighbours (:func:`joint_picks`): at least :data:`SEPARATION_ROWS` rows below
   every layer above and above every layer below (their trusted picks, or all picks of a layer
   already retraced), and on the right side of every layer's seed and pins, as barriers. A
   layer that already keeps its place is not retraced. The same again least confident
   first; each run of adjacent layers the two stacks place differently is taken from the one
   in which it jumps less (:func:`conflict_choice`);
5. where a guide bridged a noise burst, the layers that leave it off the position the guide
   carries across are retraced between their neighbours with a prior on that position
   (:func:`bridge_prior`, :func:`held_across_bridges`).

The separation and the jump test assume crests of one polarity about a period apart or more
(10 rows and more at 400 MHz and the GreenTrACS sample interval).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

SEPARATION_ROWS = 3
"""Least distance (rows) a layer keeps from its traced neighbours: more than the 2 rows within
which a pick counts as on a reflector, less than the 10 rows or so (0.8 periods at 400 MHz and
the GreenTrACS sample interval) at which two same-polarity crests are still separate."""

Bounds = tuple[np.ndarray, np.ndarray]
Retrace = Callable[[int, np.ndarray, np.ndarray], "tuple[np.ndarray, Any] | None"]

Prior = tuple[np.ndarray, np.ndarray]
"""A position prior: int64 target rows and float weights per trace (:func:`bridge_prior`)."""

PriorRetrace = Callable[[int, np.ndarray, np.ndarray, Prior], "tuple[np.ndarray, Any] | None"]


ORDER_NEIGHBOURS = 5
"""Layers (the layer itself and the nearest others) whose common shape places a seed in the
stack (:func:`depth_order`): the shape of a stack changes with depth."""


def depth_order(picks: np.ndarray, anchors: Sequence[tuple[int, int]]) -> np.ndarray:
    """Indices of the layers from the top down.

    ``picks`` int ``[layer, trace]`` (-1 untraced), ``anchors`` the (trace, row) seed of each
    layer. Each layer is placed by its seed row minus the common shape of the layers nearest
    to it (:data:`ORDER_NEIGHBOURS`, at a reference trace: the median seed trace): the median
    of their picks relative to their pick at the reference trace. So seeds clicked at
    different traces of a dipping stack are still ordered by depth.
    """
    n_layers, n_traces = picks.shape
    ref = int(np.median([t for t, _ in anchors]))
    at_ref = picks[:, ref]
    rel = np.where((picks >= 0) & (at_ref[:, None] >= 0), picks - at_ref[:, None], np.nan)
    keys = []
    for k, (trace, row) in enumerate(anchors):
        if at_ref[k] >= 0:
            distance = np.where(at_ref >= 0, np.abs(at_ref - at_ref[k]), np.iinfo(np.int64).max)
            near = np.argsort(distance, kind="stable")[:ORDER_NEIGHBOURS]
        else:
            near = np.arange(n_layers)
        shift = rel[near, trace]
        shift = shift[np.isfinite(shift)]
        keys.append(row - (float(np.median(shift)) if shift.size else 0.0))
    return np.argsort(keys, kind="stable")


def _bounds_from(
    k: int,
    order: np.ndarray,
    accepted: dict[int, np.ndarray],
    anchors: Sequence[Sequence[tuple[int, int]]],
    n_traces: int,
    n_samples: int,
) -> Bounds:
    """Row bounds of layer ``k`` from the accepted layers and the anchors of the others."""
    lo = np.zeros(n_traces, dtype=np.int64)
    hi = np.full(n_traces, n_samples - 1, dtype=np.int64)
    place = int(np.flatnonzero(order == k)[0])
    sep = SEPARATION_ROWS
    for pos, j in enumerate(order):
        if j == k:
            continue
        above = pos < place
        if j in accepted:
            rows = accepted[j]
            traced = rows >= 0
            if above:
                lo = np.where(traced, np.maximum(lo, rows + sep), lo)
            else:
                hi = np.where(traced, np.minimum(hi, rows - sep), hi)
        else:
            for t, r in anchors[j]:
                if above:
                    lo[t] = max(lo[t], r + sep)
                else:
                    hi[t] = min(hi[t], r - sep)
    return lo, hi


def _keeps(picks: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> bool:
    traced = picks >= 0
    return bool(np.all((picks[traced] >= lo[traced]) & (picks[traced] <= hi[traced])))


def _own_anchors_inside(anchors: Sequence[tuple[int, int]], lo: np.ndarray, hi: np.ndarray) -> bool:
    return all(lo[t] <= r <= hi[t] for t, r in anchors)


def place_between(
    k: int,
    picks: np.ndarray,
    order: np.ndarray,
    accepted: dict[int, np.ndarray],
    anchors: Sequence[Sequence[tuple[int, int]]],
    n_samples: int,
    retrace: Retrace,
) -> tuple[np.ndarray, Any] | None:
    """Retrace layer ``k`` (int ``picks`` ``[trace]``, -1 untraced) between its neighbours if
    it leaves its place among them.

    The bounds are :data:`SEPARATION_ROWS` rows below every layer above ``k`` in the depth
    ``order`` and above every layer below it: the picks of the ``accepted`` layers (by index),
    the ``anchors`` (per layer, its (trace, row) seed first, then its pins) of the others.
    Returns what ``retrace(k, lo, hi)`` returns, or None when the layer already keeps within
    the bounds, when its own anchors are outside them, or when ``retrace`` failed.
    """
    lo, hi = _bounds_from(k, order, accepted, anchors, picks.size, n_samples)
    if _keeps(picks, lo, hi) or not _own_anchors_inside(anchors[k], lo, hi):
        return None
    return retrace(k, lo, hi)


JUMP_ROWS = 6
"""Rows a layer moves off the stack's shape within :data:`JUMP_TRACES` traces that count as a
jump (more than the jitter of raw peaks, less than the 9-10 rows to a close neighbour)."""

JUMP_TRACES = 15
"""Traces over which a move off the stack's shape counts as sudden."""


def stack_moves(picks: np.ndarray) -> np.ndarray:
    """float ``[layer, trace]``: how far each layer moved over the :data:`JUMP_TRACES` traces
    up to each trace beyond the median move of the other layers traced at both ends.

    The stack's median move follows the common slope (steep sections included), which one
    layer leaving its reflector does not shift. NaN where the window is not traced or no
    other layer is.
    """
    n_layers, n_traces = picks.shape
    w = JUMP_TRACES
    out = np.full((n_layers, n_traces), np.nan)
    if n_traces <= w:
        return out
    ends = (picks[:, w:] >= 0) & (picks[:, :-w] >= 0)
    moves = np.where(ends, picks[:, w:] - picks[:, :-w], np.nan)
    if n_layers > 1:
        out[:, w:] = moves - _median_of_others(moves)
    return out


def _median_of_others(values: np.ndarray) -> np.ndarray:
    """float ``[layer, trace]``: per layer, the median over the other layers of ``values``
    (``[layer, trace]``, NaN ignored; NaN where no other layer has a value), from one sort: the
    middle of the sorted column with the layer's own value taken out."""
    n_layers, n = values.shape
    valid = ~np.isnan(values)
    ordered = np.sort(values, axis=0)  # NaN last
    count = valid.sum(axis=0)
    columns = np.arange(n)
    out = np.full((n_layers, n), np.nan)
    for k in range(n_layers):
        own = valid[k]
        others = count - own
        rank = np.where(own, (ordered < values[k]).sum(axis=0), n_layers)
        lower, upper = (others - 1) // 2, others // 2
        lower = np.clip(lower + (lower >= rank), 0, n_layers - 1)
        upper = np.clip(upper + (upper >= rank), 0, n_layers - 1)
        middle = (ordered[lower, columns] + ordered[upper, columns]) / 2
        out[k] = np.where(others > 0, middle, np.nan)
    return out


def trusted_span(moves: np.ndarray, traced: np.ndarray, seed_trace: int) -> tuple[int, int]:
    """First and last trace of the stretch around the seed before the layer's first jump off
    the stack's slope (a move of :data:`JUMP_ROWS` beyond the others' within
    :data:`JUMP_TRACES`, see :func:`stack_moves`) or its first untraced trace, each way."""
    n = moves.size
    w = JUMP_TRACES
    jumpy = np.abs(np.nan_to_num(moves)) >= JUMP_ROWS
    ahead = np.arange(seed_trace + 1, n)
    stops = np.flatnonzero(~traced[ahead] | jumpy[ahead])
    last = n - 1
    if stops.size:
        t = int(ahead[stops[0]])
        last = t - 1 if not traced[t] else max(t - w, seed_trace)
    behind = np.arange(seed_trace - 1, -1, -1)
    after = behind + w
    jump_after = np.zeros(behind.size, dtype=bool)
    inside = after < n
    jump_after[inside] = jumpy[after[inside]]
    stops = np.flatnonzero(~traced[behind] | jump_after)
    first = 0
    if stops.size:
        t = int(behind[stops[0]])
        first = t + 1 if not traced[t] else min(t + w, seed_trace)
    return first, last


GUIDE_SIGMA = 10.0
"""Gaussian width (traces) over which the stack guide averages the layers' slopes."""

GUIDE_CONFIDENCE = (0.3, 0.8)
"""Confidence of a pick from which its slope counts in the stack guide, and from which it
counts fully (the weight rises as the square in between)."""


BLIND_FRACTION = 0.05
"""Fraction of a layer's median stack weight (see :func:`stack_guides`) below which a trace
tells nothing of its slope."""

BRIDGE_TRACES = 2 * int(GUIDE_SIGMA)
"""Blind stretches at least this long are bridged by correlating the traces on both sides
(shorter ones are spanned by the along-track average)."""

BRIDGE_TRACES_AVERAGED = 5
"""Traces averaged on each side of a blind stretch before correlating them."""


def correlation_curve(
    traces: np.ndarray, a: int, b: int, row: int, half: int, reach: int
) -> np.ndarray:
    """float ``[2 reach + 1]``: correlation coefficient, for each shift ``-reach..reach``
    (rows), of the mean of the traces up to ``a`` and the mean of the traces from ``b``
    (:data:`BRIDGE_TRACES_AVERAGED` each, ``traces`` float ``[trace, sample]``) over rows
    ``row +- half`` (0 for a shift that leaves the data)."""
    m = BRIDGE_TRACES_AVERAGED
    left = traces[max(a - m + 1, 0) : a + 1].mean(axis=0)
    right = traces[b : b + m].mean(axis=0)
    n = left.size
    r0, r1 = max(row - half, 0), min(row + half + 1, n)
    x = left[r0:r1] - left[r0:r1].mean()
    out = np.zeros(2 * reach + 1)
    for i, shift in enumerate(range(-reach, reach + 1)):
        if r0 + shift < 0 or r1 + shift > n:
            continue
        y = right[r0 + shift : r1 + shift]
        y = y - y.mean()
        norm = float(np.sqrt((x * x).sum() * (y * y).sum()))
        out[i] = float((x * y).sum()) / norm if norm > 0 else 0.0
    return out


SHIFT_CHANGE_ROWS = 2.0
"""Rows by which the shift across a blind stretch may change between two layers, on top of
:data:`SHIFT_CHANGE_PER_ROW` times the rows between them."""

SHIFT_CHANGE_PER_ROW = 0.2
"""Change of the shift across a blind stretch per row of depth between two layers."""

SHIFT_CHANGE_COST = 0.5
"""What the largest change of the shift allowed between adjacent layers costs in
:func:`stack_shifts` (less in proportion), in units of a clear layer's correlation: a stack
of conformal layers keeps its shift from layer to layer, so layers whose correlation is weak
take the shift of the clear ones instead of drifting from noise peak to noise peak within
the allowed change, while a clear layer far from the others keeps its own."""


def stack_shifts(curves: np.ndarray, rows: np.ndarray, reach: int) -> np.ndarray:
    """int ``[layer]``: the shifts (rows) of layers at ``rows`` (sorted from the top) that
    maximise the sum of their correlation ``curves`` (``[layer, 2 reach + 1]``) while the
    shift changes by at most :data:`SHIFT_CHANGE_ROWS` plus :data:`SHIFT_CHANGE_PER_ROW` per
    row from one layer to the next (dynamic programming over the stack): a steep section
    moves neighbouring layers alike, so one window matching a wrong crest is outvoted. Each
    curve counts with its clarity ``c`` (the square of its peak, clipped to [0, 1]); a change
    of the shift costs :data:`SHIFT_CHANGE_COST` times its fraction of the change allowed
    times ``1 - c`` of the less clear of the two layers: a layer whose correlation is weak
    takes the shift of its neighbours, a clear one keeps its own."""
    n, width = curves.shape
    clarity = np.clip(curves.max(axis=1), 0.0, 1.0) ** 2
    curves = curves * clarity[:, None]
    score = curves[0].copy()
    back = np.zeros((n, width), dtype=np.int64)
    idx = np.arange(width)
    for j in range(1, n):
        allowed = int(SHIFT_CHANGE_ROWS + SHIFT_CHANGE_PER_ROW * abs(rows[j] - rows[j - 1]))
        price = SHIFT_CHANGE_COST * (1.0 - min(clarity[j], clarity[j - 1])) / allowed
        best = np.full(width, -np.inf)
        arg = np.zeros(width, dtype=np.int64)
        for d in range(-allowed, allowed + 1):
            src = idx - d
            ok = (src >= 0) & (src < width)
            cand = np.where(ok, score[np.clip(src, 0, width - 1)], -np.inf)
            cand -= price * abs(d)
            better = cand > best
            best = np.where(better, cand, best)
            arg = np.where(better, np.clip(src, 0, width - 1), arg)
        back[j] = arg
        score = best + curves[j]
    out = np.zeros(n, dtype=np.int64)
    out[-1] = int(np.argmax(score))
    for j in range(n - 1, 0, -1):
        out[j - 1] = back[j, out[j]]
    return out - reach


CONFIRM_ROWS = 2
"""Rows within which the peak of a layer's own correlation across a bridged stretch confirms
the shift its guide carries it by (:func:`bridge_prior`)."""


def _blind_stretches(blind: np.ndarray) -> list[tuple[int, int]]:
    """(a, b) of every run of ``blind`` traces at least :data:`BRIDGE_TRACES` long with a
    seeing trace ``a`` before and ``b`` after it."""
    edges = np.diff(np.concatenate([[0], blind.astype(np.int8), [0]]))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    return [
        (int(s) - 1, int(e))
        for s, e in zip(starts, stops)
        if e - s >= BRIDGE_TRACES and s > 0 and e < blind.size
    ]


def stack_guides(
    picks: np.ndarray,
    confidence: np.ndarray,
    depth_scale: float,
    traces: np.ndarray | None = None,
    layers: Sequence[int] | None = None,
    bridges: dict[int, list[tuple[int, int]]] | None = None,
) -> np.ndarray:
    """int64 ``[layer, trace]``: per layer, a guide curve from the slope of the whole stack
    (only for ``layers`` if given, 0 for the others).

    The slope of every traced layer (rows per trace, from its picks; not where it jumps off
    the stack's slope, see :func:`stack_moves`) is weighted by the confidence of its picks and
    by a Gaussian of the depth difference to the layer (width ``depth_scale`` rows), averaged
    along track over :data:`GUIDE_SIGMA` traces, and summed into a curve: where a noise burst
    covers a steep section of deep layers, their guide carries the slope the coherent layers
    above or below have there (firn layers are nearly conformal). Where no layer near it is
    coherent over at least :data:`BRIDGE_TRACES` traces (a noise burst over all depths), the
    guide crosses the stretch with the shift of the stack from one side to the other
    (:func:`correlation_curve` on ``traces``, float ``[trace, sample]``, over
    ``depth_scale / 4`` rows around each layer, :func:`stack_shifts`), so a steep section
    under the burst is not crossed flat. ``bridges``, if given, receives per layer the
    stretches ``(a, b)`` crossed so (for :func:`bridge_prior`).
    """
    from scipy.ndimage import gaussian_filter1d, maximum_filter1d

    n_layers, n_traces = picks.shape
    traced = picks >= 0
    rows = picks.astype(float)
    step = np.zeros((n_layers, n_traces))
    both = traced[:, 1:] & traced[:, :-1]
    step[:, 1:] = np.where(both, np.diff(rows, axis=1), 0.0)
    lo, full = GUIDE_CONFIDENCE
    weight = np.clip((np.nan_to_num(confidence) - lo) / (full - lo), 0.0, 1.0) ** 2
    weight[:, 1:] *= both
    weight[:, 0] = 0.0
    # the steps of a jump off the stack's slope (onto a neighbour) do not count
    jumps = np.abs(np.nan_to_num(stack_moves(picks))) >= JUMP_ROWS
    # moves[t] spans traces t - JUMP_TRACES..t
    weight[maximum_filter1d(jumps, JUMP_TRACES + 1, axis=1, origin=-(JUMP_TRACES + 1) // 2)] = 0.0
    num = gaussian_filter1d(step * weight, GUIDE_SIGMA, axis=1, mode="constant")
    den = gaussian_filter1d(weight, GUIDE_SIGMA, axis=1, mode="constant")
    position = np.where(traced, rows, np.nan)
    guides = np.zeros((n_layers, n_traces), dtype=np.int64)
    half = max(int(depth_scale // 4), 1)
    reach = 2 * half
    bridged: dict[tuple[int, int], np.ndarray] = {}

    def bridge(a: int, b: int, k: int) -> float:
        """Shift of layer ``k`` across ``a..b`` from the stack's shifts there."""
        assert traces is not None
        if (a, b) not in bridged:
            layers = np.flatnonzero(traced[:, a])
            layers = layers[np.argsort(picks[layers, a], kind="stable")]
            curves = np.array(
                [correlation_curve(traces, a, b, int(picks[j, a]), half, reach) for j in layers]
            )
            shift = np.zeros(n_layers)
            shift[layers] = stack_shifts(curves, picks[layers, a], reach)
            bridged[a, b] = shift
        return float(bridged[a, b][k])

    for k in range(n_layers) if layers is None else layers:
        gap = position - position[k]
        near = np.exp(-0.5 * (np.nan_to_num(gap, nan=np.inf) / depth_scale) ** 2)
        near[:, ~traced[k]] = 1.0
        total = (near * den).sum(axis=0)
        slope = np.where(total > 1e-3, (near * num).sum(axis=0) / np.maximum(total, 1e-3), 0.0)
        if traces is not None:
            seen = (near * weight).sum(axis=0)
            blind = seen < BLIND_FRACTION * np.median(seen)
            crossed = [(a, b) for a, b in _blind_stretches(blind) if traced[k, a]]
            for a, b in crossed:
                slope[a + 1 : b + 1] = bridge(a, b, k) / (b - a)
            if bridges is not None:
                bridges[k] = crossed
        guides[k] = np.round(np.cumsum(slope)).astype(np.int64)
    return guides


PRIOR_TRACES = 80
"""Traces beyond the far end of a bridged stretch over which the position prior holds a layer
(:func:`bridge_prior`), its weight falling linearly to 0: past a burst, a layer fading right
after it is held until it shows again."""

PRIOR_EDGE_TRACES = 10
"""Traces at the far end of a bridged stretch over which the offset of a path from the
position carried across is measured (:func:`bridge_prior`)."""

PRIOR_WEIGHT = 0.5
"""Weight of the position prior at the far end of a bridged stretch (see
:func:`alps_app.picking.viterbi.trace_path`): with H = 20, a path one crest (10 rows) off its
target pays per trace half what a step of 10 rows costs, more than the data terms of a faint
layer tell two crests apart."""


def bridge_prior(
    picks: np.ndarray,
    guide: np.ndarray,
    stretches: Sequence[tuple[int, int]],
    anchor_traces: Sequence[int],
    traces: np.ndarray,
    depth_scale: float,
) -> Prior:
    """Position prior (int64 target rows, float weights, ``[trace]``) of a layer past the
    stretches its stack guide bridged (:func:`stack_guides`).

    The guide prices only the slope, so a path crossing a noise burst over a steep section
    can drift by a crest inside it and follow the neighbour from there. Its position is
    known on both sides: a path from its anchors enters a bridged stretch ``(a, b)`` on the
    seed's side on its own reflector (``picks`` there, int rows, -1 untraced), and the layer
    leaves it where the guide (``guide``, int rows) carries that pick: shifted as the stack
    from one side to the other. The path's offset from that carried row over the first
    :data:`PRIOR_EDGE_TRACES` traces beyond the far end (rounded median) says how far it
    drifted; the target beyond the far end is the path shifted back by it (the carried row
    where untraced): parallel to the path (conformal layers: a path on a neighbour has the
    layer's shape) rather than to the guide, whose slope, averaged over the depths around
    the layer, drifts from the layer's own by a few rows over tens of traces. The weight is
    :data:`PRIOR_WEIGHT` at the far end, falling linearly to 0 over :data:`PRIOR_TRACES`
    traces (0 elsewhere). Only where the layer's own correlation across the stretch
    (:func:`correlation_curve` on ``traces``, float ``[trace, sample]``, over
    ``depth_scale / 4`` rows around the layer) peaks within :data:`CONFIRM_ROWS` of the
    guide's shift: the stack's shift, where the clear layers outvote a faint one, need not be
    the layer's own. ``anchor_traces``: the traces of the seed and the pins; a stretch with
    anchors on both sides (or inside) is left alone.
    """
    n = picks.size
    rows = np.zeros(n, dtype=np.int64)
    weight = np.zeros(n)
    for a, b in stretches:
        if min(anchor_traces) >= b:
            entry, far = b, np.arange(a, max(a - PRIOR_TRACES, -1), -1)
        elif max(anchor_traces) <= a:
            entry, far = a, np.arange(b, min(b + PRIOR_TRACES, n))
        else:
            continue
        if picks[entry] < 0:
            continue
        shift = int(guide[b] - guide[a])
        row = int(picks[a]) if entry == a else int(picks[b]) - shift
        half = max(int(depth_scale // 4), 1)
        curve = correlation_curve(traces, a, b, row, half, 2 * half)
        if abs(int(np.argmax(curve)) - 2 * half - shift) > CONFIRM_ROWS:
            continue
        carried = picks[entry] + guide[far] - guide[entry]
        edge = (np.arange(far.size) < PRIOR_EDGE_TRACES) & (picks[far] >= 0)
        if not edge.any():
            continue
        offset = int(np.round(np.median(carried[edge] - picks[far][edge])))
        rows[far] = np.where(picks[far] >= 0, picks[far] + offset, carried)
        weight[far] = PRIOR_WEIGHT * (1.0 - np.arange(far.size) / PRIOR_TRACES)
    return rows, weight


def bridge_priors(
    picks: np.ndarray,
    guides: np.ndarray,
    bridges: dict[int, list[tuple[int, int]]],
    anchors: Sequence[Sequence[tuple[int, int]]],
    traces: np.ndarray,
    depth_scale: float,
) -> list[Prior | None]:
    """Per layer of ``picks`` (int ``[layer, trace]``), its :func:`bridge_prior` over the
    stretches ``bridges`` its guide (``guides``, int ``[layer, trace]``) bridged, with the
    traces of its ``anchors`` (seed and pins); None for a layer without such stretches."""
    return [
        bridge_prior(
            picks[k], guides[k], stretches, [t for t, _ in anchors[k]], traces, depth_scale
        )
        if (stretches := bridges.get(k))
        else None
        for k in range(len(picks))
    ]


def prior_distance(picks: np.ndarray, prior: Prior) -> float:
    """Mean distance (rows) of ``picks`` (int rows, -1 untraced) from the target rows of a
    position ``prior`` (:func:`bridge_prior`) where it holds (0 where it holds nowhere)."""
    rows, weight = prior
    held = (weight > 0) & (picks >= 0)
    return float(np.mean(np.abs(picks[held] - rows[held]))) if held.any() else 0.0


def held_across_bridges(
    picks: np.ndarray,
    anchors: Sequence[Sequence[tuple[int, int]]],
    priors: Sequence[Prior | None],
    n_samples: int,
    retrace: PriorRetrace,
) -> dict[int, Any]:
    """Retrace the layers that leave a bridged noise burst off their position ``priors``
    (:func:`bridge_prior`, None for none): more than :data:`SEPARATION_ROWS` rows from it on
    average (:func:`prior_distance`), one after the other, between their neighbours (the
    bounds of :func:`place_between` from all other layers' ``picks``, int ``[layer, trace]``,
    replaced in place). ``retrace(k, lo, hi, prior)`` traces layer ``k`` with its prior (as
    in :func:`joint_picks`); a retrace no nearer its prior is dropped. Returns the objects of
    the layers retraced, by layer."""
    done: dict[int, Any] = {}
    if all(prior is None for prior in priors):
        return done
    order = depth_order(picks, [a[0] for a in anchors])
    n_traces = picks.shape[1]
    for k, prior in enumerate(priors):
        if prior is None or (before := prior_distance(picks[k], prior)) <= SEPARATION_ROWS:
            continue
        others = {j: picks[j] for j in range(len(picks)) if j != k}
        lo, hi = _bounds_from(k, order, others, anchors, n_traces, n_samples)
        if not _own_anchors_inside(anchors[k], lo, hi):
            continue
        new = retrace(k, lo, hi, prior)
        if new is not None and prior_distance(new[0], prior) < before:
            picks[k], done[k] = new
    return done


def trusted_picks(picks: np.ndarray, seed_traces: Sequence[int]) -> np.ndarray:
    """int64 ``[layer, trace]``: each layer's picks within its :func:`trusted_span`, -1
    elsewhere."""
    moves = stack_moves(picks)
    out = np.full(picks.shape, -1, dtype=np.int64)
    for k, seed_trace in enumerate(seed_traces):
        first, last = trusted_span(moves[k], picks[k] >= 0, seed_trace)
        out[k, first : last + 1] = picks[k, first : last + 1]
    return out


def joint_picks(
    picks: np.ndarray,
    anchors: Sequence[Sequence[tuple[int, int]]],
    score: np.ndarray,
    n_samples: int,
    retrace: Retrace,
) -> dict[int, Any]:
    """Keep each layer's lone trace up to its first jump off the stack's shape, then retrace
    the layers that leave their place in the stack beyond it, one after the other.

    The layers are retraced most confident first, and again least confident first: where two
    layers compete for one crest beyond their trusted stretches, the one retraced first takes
    it, and the wrong choice leaves the other one jumping. Each run of layers (adjacent in
    depth) that the two stacks place differently is taken from the stack in which it jumps
    less off the stack's slope (:func:`conflict_choice`): the competitions in different
    parts of a file are decided each on its own.

    Parameters
    ----------
    picks
        int ``[layer, trace]`` picks of each layer traced alone (-1 untraced); rows of the
        retraced layers are replaced in place.
    anchors
        Per layer, its (trace, row) seed first, then its pins.
    score
        Per layer, how confident its lone trace is.
    n_samples
        Rows of the data.
    retrace
        ``retrace(k, lo, hi)``: the picks of layer ``k`` traced within rows ``lo..hi`` per
        trace and an object describing that trace, or None if that failed (then its lone trace
        is kept).

    Returns
    -------
    dict
        The objects of the layers retraced, by layer.
    """
    n_layers, n_traces = picks.shape
    order = depth_order(picks, [a[0] for a in anchors])
    trusted = trusted_picks(picks, [a[0][0] for a in anchors])
    todo = [k for k in range(n_layers) if np.any(trusted[k] != picks[k])]
    stacks: list[tuple[np.ndarray, dict[int, Any]]] = []
    for sign in (-1.0, 1.0):
        current = picks.copy()
        accepted = dict(enumerate(trusted))
        done: dict[int, Any] = {}
        for k in sorted(todo, key=lambda k: sign * score[k]):
            del accepted[k]
            new = place_between(k, current[k], order, accepted, anchors, n_samples, retrace)
            if new is not None:
                current[k], done[k] = new
            accepted[k] = current[k]
        stacks.append((current, done))
        if not done:
            break
    first, first_done = stacks[0]
    chosen, chosen_done = first.copy(), dict(first_done)
    if len(stacks) == 2:
        second, second_done = stacks[1]
        for run in conflict_choice(first, second, order):
            for k in run:
                chosen[k] = second[k]
                chosen_done.pop(k, None)
                if k in second_done:
                    chosen_done[k] = second_done[k]
    picks[:] = chosen
    return chosen_done


def conflict_choice(first: np.ndarray, second: np.ndarray, order: np.ndarray) -> list[list[int]]:
    """The runs of layers (consecutive in depth ``order``) whose picks differ between two
    stacks ``first`` and ``second`` (int ``[layer, trace]``) and that jump less off the
    stack's slope in ``second`` (fewer traces where a layer of the run moved
    :data:`JUMP_ROWS` or more within :data:`JUMP_TRACES` beyond the others, see
    :func:`stack_moves`; a tie keeps ``first``). A layer placed alike in both bounds the
    layers above and below it alike, so the runs between such layers are independent."""
    differ = np.any(first != second, axis=1)
    jumps = [np.abs(np.nan_to_num(stack_moves(s))) >= JUMP_ROWS for s in (first, second)]
    runs: list[list[int]] = []
    run: list[int] = []
    for k in [*order.tolist(), -1]:
        if k >= 0 and differ[k]:
            run.append(k)
            continue
        if run and jumps[1][run].sum() < jumps[0][run].sum():
            runs.append(run)
        run = []
    return runs
