"""Layer tracer: follow one internal reflection horizon (IRH) across a radargram from a seed.

Two modes share one interface (:func:`trace_layer`, :func:`trace_layers`, :func:`retrace`):

``"alps"``
    The original ALPS algorithm: its greedy tracer (thesis section 2.3.3, eq. 2.1), reproduced
    pick for pick. At each trace the pick is the first maximum of the 11-sample moving average
    within the peak window ``P``; the shift to the next trace is the first minimum over ``h`` in
    ``[-H/2, H/2]`` of the ASDF cost, the mean squared difference between the ``N``-sample
    search window of this trace and the next trace shifted by ``h`` (on the unsmoothed data). The
    tracer runs forward from the seed to the last trace, then backward to the first, with the
    original's conventions (window of ``N`` samples starting ``N/2`` above the centre; the
    backward shift lags one trace). Where the original failed (a window reaching the top or bottom
    of the data, rows of the smoothed trace it never fills, more traces than samples, a seed in the
    last five traces), the pass ends at that edge: the remaining traces of that direction are -1,
    ``status`` says which direction stopped and ``warnings`` says where.
``"global"`` (the default)
    A jump-free dynamic-programming (Viterbi) path through a moving band of rows, see
    :mod:`alps_app.picking.viterbi`. It is anchored at the seed and at ``extra_seeds`` and cannot
    touch or cross ``barriers`` (rows of layers already picked).

Data are ``[sample, trace]`` arrays (a :class:`~alps_app.io.radargram.Radargram` is accepted too)
or a :class:`PreparedRadargram`; samples and traces are 0-based rows and columns.
"""

from __future__ import annotations

import functools
import itertools
import numbers
import os
import threading
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.picking.confidence import (
    FLAG_JOIN_TRACES,
    join_stretches,
    review_flags,
    stack_flags,
)
from alps_app.progress import Task, ensure_task

MODES = ("alps", "global")
"""Tracing modes: ``"alps"``, the original ALPS algorithm; ``"global"``."""

DEFAULT_MODE = "global"
"""Tracing mode used unless another one is asked for (API, CLI and GUI)."""

STATUSES = ("ok", "edge_forward", "edge_backward", "edge_both")
"""Values of :attr:`TraceResult.status`.

``"ok"``: every trace of the requested range is traced. ``"edge_forward"`` /
``"edge_backward"``: the pass towards the last / first trace ended early (the window reached the
top or bottom of the data, or in ``global`` mode the band was closed by barriers); ``"edge_both"``:
both passes did.
"""

REVIEW_THRESHOLD = 0.3
"""Confidence below which :attr:`TraceResult.low_confidence` flags a traced trace."""


@dataclass(frozen=True)
class TraceResult:
    """Result of tracing one layer.

    Attributes
    ----------
    picks
        int64 ``[n_traces]``: 0-based row of the layer in every trace, -1 where not traced.
    cost
        float64 ``[n_traces]``: ``alps``: the minimum ASDF cost (data units squared, eq. 2.1) of
        the step that predicted the pick; ``global``: the path's cost of the step into the trace
        (dimensionless, see :mod:`alps_app.picking.viterbi`). NaN at seeds and untraced traces.
    margin
        float64 ``[n_traces]`` in [0, 1]: ``alps``: ``(c2 - c1) / c2`` with ``c1`` the minimum
        ASDF cost and ``c2`` the lowest competing local minimum over the shifts (the largest cost
        if there is none), 0 for a tie; ``global``: how much more the cheapest step into a row
        more than ``P`` rows from the path costs (clipped), small where another reflector matches
        as well locally. NaN at seeds and untraced traces.
    confidence
        float64 ``[n_traces]`` in [0, 1]: ``alps``: margin times the waveform similarity of the
        matched windows (``1 - cost / (mean power of both windows)``, clipped); ``global``: the
        step's coherence (best correlation of the compared windows) times ``1 - cost``
        (clipped). 1 at seeds, 0 where not traced.
    status
        One of :data:`STATUSES`.
    warnings
        Human-readable notes on where and why a pass stopped.
    review_threshold
        ``alps`` mode: confidence below which a traced trace is flagged for review.
    flags
        ``global`` mode: bool ``[n_traces]`` review flags of
        :func:`alps_app.picking.confidence.review_flags` (None in ``alps`` mode).
    """

    picks: np.ndarray
    cost: np.ndarray
    margin: np.ndarray
    confidence: np.ndarray
    status: str
    warnings: tuple[str, ...] = ()
    review_threshold: float = REVIEW_THRESHOLD
    flags: np.ndarray | None = None

    @property
    def traced(self) -> np.ndarray:
        """bool ``[n_traces]``: traces that have a pick."""
        return self.picks >= 0

    @property
    def low_confidence(self) -> np.ndarray:
        """bool ``[n_traces]``: traced traces flagged for review (``global``: :attr:`flags`;
        ``alps``: confidence below ``review_threshold``)."""
        if self.flags is not None:
            return self.traced & self.flags
        return self.traced & (self.confidence < self.review_threshold)


LONE_TRACES_KEPT = 64
"""Lone traces a :class:`PreparedRadargram` keeps (about 33 bytes per trace each)."""


class PreparedRadargram:
    """A radargram converted once for the tracer: float64, trace-major, validated.

    Build it once per loaded file and pass it as ``data`` to the tracing functions so that
    repeated interactive calls skip the conversion (the 11-point smoothing of the ``alps`` peak
    search is evaluated inside the compiled loop, only at the rows it needs).

    Parameters
    ----------
    data
        ``[sample, trace]`` amplitudes (any real dtype) or a Radargram.

    Raises
    ------
    ALPSParameterError
        If the data are not a non-empty 2-D array of finite values.
    """

    def __init__(self, data: Any) -> None:
        array = np.asarray(getattr(data, "data", data))
        if array.ndim != 2 or array.size == 0:
            raise ALPSParameterError(
                f"radargram data must be a non-empty 2-D [sample, trace] array, got {array.shape}"
            )
        if not np.issubdtype(array.dtype, np.number) or np.iscomplexobj(array):
            raise ALPSParameterError(f"radargram data must be real numbers, got {array.dtype}")
        traces = np.ascontiguousarray(array.T, dtype=np.float64)
        if not np.isfinite(traces).all():
            raise ALPSParameterError("radargram data contain NaN or infinite values")
        self.traces = traces
        """float64 ``[trace, sample]`` copy of the data."""
        self.n_traces, self.n_samples = traces.shape
        self._lone: dict[tuple[int, ...], TraceResult] = {}
        self._lone_lock = threading.Lock()

    def lone_trace(
        self, seed_trace: int, seed_sample: int, N: int, H: int, P: int, polarity: int
    ) -> TraceResult:
        """The ``global`` trace of one layer alone from a seed (:func:`trace_layer`), kept for
        the next :data:`LONE_TRACES_KEPT` other seeds: a layer traced in a stack
        (:func:`trace_layer_in_stack`) starts from it, and a layer retraced beside a new one
        (:mod:`alps_app.picking.neighbour_retrace`) from the same seed again. Its arrays are
        read-only. Any thread."""
        N, H, P = validate_window_sizes(N, H, P)
        key = (int(seed_trace), int(seed_sample), N, H, P, int(polarity))
        with self._lone_lock:
            kept = self._lone.get(key)
        if kept is not None:
            return kept
        result = trace_layer(self, *key[:5], "global", polarity=polarity)
        for value in vars(result).values():
            if isinstance(value, np.ndarray):
                value.setflags(write=False)
        with self._lone_lock:
            while len(self._lone) >= LONE_TRACES_KEPT:
                self._lone.pop(next(iter(self._lone)))
            self._lone[key] = result
        return result

    @classmethod
    def of(cls, data: Any) -> PreparedRadargram:
        """``data`` itself if it is already prepared, else a new :class:`PreparedRadargram`."""
        return data if isinstance(data, cls) else cls(data)


def _even_window(name: str, value: Any) -> int:
    if (
        isinstance(value, bool)
        or not isinstance(value, numbers.Real)
        or not float(value).is_integer()
    ):
        raise ALPSParameterError(f"{name} must be an integer number of samples, got {value!r}")
    v = int(value)
    if v <= 0 or v % 2:
        raise ALPSParameterError(
            f"{name} must be a positive even number of samples (the tracer uses {name}/2), got {v}"
        )
    return v


def validate_window_sizes(N: Any, H: Any, P: Any) -> tuple[int, int, int]:
    """Check the search, shift and peak window sizes (samples) and return them as ints.

    The tracer centres its windows with ``N/2``, ``H/2`` and ``P/2`` (thesis eq. 2.1), so each
    size must be a positive even integer.

    Raises
    ------
    ALPSParameterError
        When a size is not a positive even integer.
    """
    return _even_window("N", N), _even_window("H", H), _even_window("P", P)


def _point(prep: PreparedRadargram, point: Sequence[int], what: str) -> tuple[int, int]:
    trace, sample = (int(v) for v in point)
    if not (0 <= trace < prep.n_traces and 0 <= sample < prep.n_samples):
        raise ALPSParameterError(
            f"{what} (trace {trace}, sample {sample}) is outside the data "
            f"({prep.n_traces} traces x {prep.n_samples} samples)"
        )
    return trace, sample


def _range(prep: PreparedRadargram, start: int | None, stop: int | None) -> tuple[int, int]:
    first = 0 if start is None else int(start)
    last = prep.n_traces - 1 if stop is None else int(stop)
    if not 0 <= first <= last < prep.n_traces:
        raise ALPSParameterError(
            f"trace range {first}..{last} is not inside 0..{prep.n_traces - 1}"
        )
    return first, last


def _unbounded(prep: PreparedRadargram) -> tuple[np.ndarray, np.ndarray]:
    """Row bounds that allow every row of every trace: ``(lo, hi)`` int ``[trace]``."""
    lo = np.zeros(prep.n_traces, dtype=np.int64)
    return lo, np.full(prep.n_traces, prep.n_samples - 1, dtype=np.int64)


def _row_bounds(
    prep: PreparedRadargram, barriers: Any, seed: tuple[int, int]
) -> tuple[np.ndarray, np.ndarray]:
    """Per-trace lowest and highest allowed row given barrier layers (rows, -1 = none).

    Each barrier keeps the layer on the side where the seed is; a barrier without a pick at the
    seed trace is judged at its pick nearest to the seed trace.
    """
    lo, hi = _unbounded(prep)
    if barriers is None:
        return lo, hi
    rows = np.atleast_2d(np.asarray(barriers))
    if rows.size == 0:
        return lo, hi
    if rows.ndim != 2 or rows.shape[1] != prep.n_traces:
        raise ALPSParameterError(
            f"barriers must be an array [n_barriers, {prep.n_traces}] of rows, got {rows.shape}"
        )
    rows = rows.astype(np.int64)
    seed_trace, seed_row = seed
    for k, row in enumerate(rows):
        defined = np.flatnonzero(row >= 0)
        if defined.size == 0:
            continue
        ref = row[defined[np.argmin(np.abs(defined - seed_trace))]]
        if ref == seed_row:
            raise ALPSParameterError(f"the seed lies on barrier {k} (row {ref})")
        if ref < seed_row:
            lo = np.where(row >= 0, np.maximum(lo, row + 1), lo)
        else:
            hi = np.where(row >= 0, np.minimum(hi, row - 1), hi)
    return lo, hi


def _status(forward_stopped: bool, backward_stopped: bool) -> str:
    if forward_stopped and backward_stopped:
        return "edge_both"
    if forward_stopped:
        return "edge_forward"
    if backward_stopped:
        return "edge_backward"
    return "ok"


def _cut_at_barriers(
    picks: np.ndarray, seed_trace: int, lo: np.ndarray, hi: np.ndarray
) -> tuple[bool, bool]:
    """Untrace everything beyond the first pick (outward from the seed) outside ``lo..hi``."""
    bad = (picks >= 0) & ((picks < lo) | (picks > hi))
    after = np.flatnonzero(bad[seed_trace:])
    before = np.flatnonzero(bad[: seed_trace + 1])
    if after.size:
        picks[seed_trace + after[0] :] = -1
    if before.size:
        picks[: before[-1] + 1] = -1
    return bool(after.size), bool(before.size)


def _alps_confidence(margin: np.ndarray, similarity: np.ndarray, picks: np.ndarray) -> np.ndarray:
    conf = np.where(np.isnan(margin), 1.0, margin * similarity)
    return np.where(picks >= 0, conf, 0.0)


def _trace_alps(
    prep: PreparedRadargram,
    seed: tuple[int, int],
    windows: tuple[int, int, int],
    first: int,
    last: int,
    polarity: int,
    lo: np.ndarray,
    hi: np.ndarray,
) -> TraceResult:
    n, h, p = windows
    m = prep.n_traces
    picks = np.full(m, -1, dtype=np.int64)
    cost = np.full(m, np.nan)
    margin = np.full(m, np.nan)
    sim = np.full(m, np.nan)
    seed_trace, seed_row = seed
    args = (n, h, p)
    from alps_app.picking import _asdf_kernels as kern  # numba: imported when first traced

    fw = kern.forward_pass(
        prep.traces, seed_trace, seed_row, *args, last, polarity, picks, cost, margin, sim
    )
    bw = kern.backward_pass(
        prep.traces, seed_trace, seed_row, *args, first, polarity, picks, cost, margin, sim
    )
    fw_stop, bw_stop = fw == kern.PASS_STOPPED, bw == kern.PASS_STOPPED
    fw_bar, bw_bar = _cut_at_barriers(picks, seed_trace, lo, hi)
    untraced = picks < 0
    cost[untraced] = np.nan
    margin[untraced] = np.nan
    warnings = _edge_warnings(picks, seed_trace, first, last, fw_stop, bw_stop, fw_bar, bw_bar)
    return TraceResult(
        picks=picks,
        cost=cost,
        margin=margin,
        confidence=_alps_confidence(margin, sim, picks),
        status=_status(fw_stop or fw_bar, bw_stop or bw_bar),
        warnings=warnings,
    )


def _edge_warnings(
    picks: np.ndarray,
    seed_trace: int,
    first: int,
    last: int,
    fw_stop: bool,
    bw_stop: bool,
    fw_bar: bool = False,
    bw_bar: bool = False,
) -> tuple[str, ...]:
    traced = np.flatnonzero(picks >= 0)
    notes = []
    if fw_stop or fw_bar:
        end = traced.max() if traced.size else seed_trace - 1
        why = "would touch a barrier layer" if fw_bar else "reached the edge of the data"
        notes.append(f"forward pass {why} after trace {end}; traces {end + 1}..{last} untraced")
    if bw_stop or bw_bar:
        end = traced.min() if traced.size else seed_trace + 1
        why = "would touch a barrier layer" if bw_bar else "reached the edge of the data"
        notes.append(f"backward pass {why} before trace {end}; traces {first}..{end - 1} untraced")
    return tuple(notes)


def trace_layer(
    data: Any,
    seed_trace: int,
    seed_sample: int,
    N: int = 200,
    H: int = 20,
    P: int = 4,
    mode: str = DEFAULT_MODE,
    start: int | None = None,
    stop: int | None = None,
    *,
    polarity: int = 1,
    extra_seeds: Sequence[tuple[int, int]] = (),
    barriers: np.ndarray | None = None,
    prepared: PreparedRadargram | None = None,
    snap_seeds: bool = True,
) -> TraceResult:
    """Trace one layer from a seed point.

    Parameters
    ----------
    data
        ``[sample, trace]`` array, Radargram or :class:`PreparedRadargram`.
    seed_trace, seed_sample
        0-based trace and row of the seed click (the pick there is the peak of the smoothed trace
        within ``P/2`` rows of it).
    N, H, P
        Search window, shift window and peak window (samples, positive even integers; thesis
        section 2.3.3).
    mode
        ``"global"`` (default: jump-free Viterbi path, picks on the raw peak) or ``"alps"``
        (the original ALPS algorithm, pick for pick).
    start, stop
        First and last trace (inclusive) to trace; the others stay -1. The seed must be inside.
    polarity
        1 to follow maxima of the trace, -1 to follow minima (peak search only; the ASDF cost does
        not depend on polarity).
    extra_seeds
        ``global`` mode: further (trace, sample) points the path must pass through.
    barriers
        ``[n_barriers, n_traces]`` rows of layers already picked (-1 = no pick). ``global``: the
        path stays strictly on the seed's side of each one; ``alps``: a pass ends before the
        first pick that would touch or cross one.
    prepared
        A cache of ``data`` built earlier (used instead of converting ``data`` again).
    snap_seeds
        ``global`` mode: move the seed and extra seeds to the peak of the smoothed trace within
        ``P/2`` rows (default), or use them as given, e.g. to continue a layer already picked on
        the previous file of a transect where that file ends in noise. ``alps`` mode always
        searches the peak, as the original did.

    Returns
    -------
    TraceResult

    Raises
    ------
    ALPSParameterError
        For odd or non-positive windows, an unknown mode or polarity, seeds or a trace range
        outside the data, or a seed lying on a barrier.
    """
    prep = prepared if prepared is not None else PreparedRadargram.of(data)
    windows = validate_window_sizes(N, H, P)
    if mode not in MODES:
        raise ALPSParameterError(f"mode must be one of {MODES}, got {mode!r}")
    if polarity not in (1, -1):
        raise ALPSParameterError(f"polarity must be 1 (maxima) or -1 (minima), got {polarity!r}")
    seed = _point(prep, (seed_trace, seed_sample), "the seed")
    first, last = _range(prep, start, stop)
    if not first <= seed[0] <= last:
        raise ALPSParameterError(f"the seed trace {seed[0]} is outside the range {first}..{last}")
    pins = [_point(prep, s, "an extra seed") for s in extra_seeds]
    if pins and mode != "global":
        raise ALPSParameterError("extra seeds (pinned points) need mode='global'")
    if any(not first <= t <= last for t, _ in pins):
        raise ALPSParameterError(f"extra seeds must lie in the trace range {first}..{last}")
    if not snap_seeds and mode != "global":
        raise ALPSParameterError("snap_seeds=False needs mode='global'")
    lo, hi = _row_bounds(prep, barriers, seed)
    if mode == "alps":
        return _trace_alps(prep, seed, windows, first, last, polarity, lo, hi)
    return _trace_global(prep, seed, pins, windows, first, last, polarity, lo, hi, snap_seeds)


def _trace_global(
    prep: PreparedRadargram,
    seed: tuple[int, int],
    pins: list[tuple[int, int]],
    windows: tuple[int, int, int],
    first: int,
    last: int,
    polarity: int,
    lo: np.ndarray,
    hi: np.ndarray,
    snap: bool,
    guide: np.ndarray | None = None,
    prior: tuple[np.ndarray, np.ndarray] | None = None,
) -> TraceResult:
    for t, r in [seed, *pins]:
        if not lo[t] <= r <= hi[t]:
            raise ALPSParameterError(f"seed (trace {t}, sample {r}) is across a barrier")
    from alps_app.picking import viterbi  # numba: imported when first traced

    path = viterbi.trace_path(
        prep.traces, seed, pins, *windows, first, last, polarity, lo, hi, snap, guide, prior
    )
    traced = path.picks >= 0
    conf = np.where(np.isnan(path.cost), 1.0, path.coherence * np.clip(1.0 - path.cost, 0, 1))
    return TraceResult(
        picks=path.picks,
        cost=path.cost,
        margin=path.margin,
        confidence=np.where(traced, conf, 0.0),
        status=_status(path.forward_stopped, path.backward_stopped),
        warnings=path.warnings,
        flags=review_flags(
            prep.traces,
            path.picks,
            path.coherence,
            polarity,
            path.deviation,
            path.anchors,
        ),
    )


def _per_layer(name: str, value: Any, count: int) -> list[Any]:
    if np.ndim(value) == 0:
        return [value] * count
    values = list(value)
    if len(values) != count:
        raise ALPSParameterError(f"{name} has {len(values)} values for {count} seeds")
    return values


def trace_layers(
    data: Any,
    seeds: Sequence[tuple[int, int]],
    N: int | Sequence[int] = 200,
    H: int | Sequence[int] = 20,
    P: int | Sequence[int] = 4,
    mode: str | Sequence[str] = DEFAULT_MODE,
    start: int | None = None,
    stop: int | None = None,
    *,
    polarity: int | Sequence[int] = 1,
    extra_seeds: Sequence[Sequence[tuple[int, int]]] | None = None,
    barriers: np.ndarray | None = None,
    prepared: PreparedRadargram | None = None,
    workers: int | None = None,
    joint: bool = True,
    task: Task | None = None,
) -> list[TraceResult]:
    """Trace one layer per seed; same semantics as :func:`trace_layer`.

    The data are prepared once and the layers run in parallel threads (the compiled loops release
    the GIL). With ``joint`` (the default), the ``global`` layers of each polarity are traced
    together as a stack (:mod:`alps_app.picking.joint_tracing`): each is steered by the slope
    of the layers around it, and a layer that leaves its place in the stack (onto or across a
    neighbour) is retraced between its neighbours. ``alps`` layers are traced alone, as the
    original did.

    Parameters
    ----------
    seeds
        (trace, sample) of every layer.
    N, H, P, mode, polarity
        One value for all layers or one per layer.
    extra_seeds
        One sequence of pinned (trace, sample) points per layer (``global`` layers only).
    barriers
        Rows of layers already picked, for every layer (see :func:`trace_layer`).
    workers
        Number of threads (default: the number of CPUs, at most the number of layers).
    joint
        Trace the ``global`` layers together (False: each alone, as :func:`trace_layer`).
    task
        Progress (the fraction of the layers traced alone, then of the stack's retraces) and
        cancellation, checked before each layer's trace
        (:class:`~alps_app.progress.Cancelled`).

    Returns
    -------
    list of TraceResult, in the order of ``seeds``. The review flags of the ``global`` layers
    also mark where a layer left its place in the stack of the layers traced together
    (:func:`~alps_app.picking.confidence.stack_flags`).
    """
    prep = prepared if prepared is not None else PreparedRadargram.of(data)
    seeds = [tuple(s) for s in seeds]
    k = len(seeds)
    per = {
        name: _per_layer(name, value, k)
        for name, value in (("N", N), ("H", H), ("P", P), ("mode", mode), ("polarity", polarity))
    }
    pins = [[]] * k if extra_seeds is None else list(extra_seeds)
    if len(pins) != k:
        raise ALPSParameterError(f"extra_seeds has {len(pins)} lists for {k} seeds")
    per["pins"] = [[tuple(int(v) for v in p) for p in layer_pins] for layer_pins in pins]
    for i in range(k):
        validate_window_sizes(per["N"][i], per["H"][i], per["P"][i])

    task = ensure_task(task)
    done = itertools.count(1)

    def one(i: int) -> TraceResult:
        task.check("tracing the layers")
        result = trace_layer(
            prep,
            seeds[i][0],
            seeds[i][1],
            per["N"][i],
            per["H"][i],
            per["P"][i],
            per["mode"][i],
            start,
            stop,
            polarity=per["polarity"][i],
            extra_seeds=per["pins"][i],
            barriers=barriers,
        )
        task.progress(0.5 * next(done) / k, "Tracing each layer")
        return result

    if k == 0:
        return []
    results = _map(one, range(k), workers)
    if joint:
        first, last = _range(prep, start, stop)
        for sign in (1, -1):
            group = [
                i for i in range(k) if per["mode"][i] == "global" and per["polarity"][i] == sign
            ]
            if len(group) > 1:
                _trace_stack(
                    prep, group, seeds, per, (first, last), barriers, results, workers, task
                )
    return _with_stack_flags(results, [int(s[0]) for s in seeds])


def _trace_stack(
    prep: PreparedRadargram,
    group: list[int],
    seeds: list[tuple[int, ...]],
    per: dict[str, list[Any]],
    span: tuple[int, int],
    barriers: np.ndarray | None,
    results: list[TraceResult],
    workers: int | None,
    task: Task,
) -> None:
    """Retrace, in ``results``, the ``global`` layers ``group`` of one polarity as a stack:
    first each along the stack's slope, then those that leave their place between their
    neighbours (:mod:`alps_app.picking.joint_tracing`); ``task`` is checked before each
    retrace. Then the layers that leave a noise burst their guide bridges off the position the
    guide carries are retraced between their neighbours with that position as a prior
    (:func:`~alps_app.picking.joint_tracing.held_across_bridges`)."""
    from alps_app.picking.joint_tracing import (
        Prior,
        bridge_priors,
        held_across_bridges,
        joint_picks,
        stack_guides,
    )

    alone = np.array([results[i].picks for i in group])
    bridges: dict[int, list[tuple[int, int]]] = {}
    depth_scale = float(np.median([per["N"][i] for i in group]))
    guides = stack_guides(
        alone,
        np.array([results[i].confidence for i in group]),
        depth_scale,
        prep.traces,
        bridges=bridges,
    )
    # the anchors as the lone traces snapped them: kept exactly when retracing
    anchors = [
        [(t, int(results[i].picks[t])) for t, _ in [seeds[i], *per["pins"][i]]] for i in group
    ]

    def bounded(
        j: int, lo: np.ndarray, hi: np.ndarray, prior: Prior | None = None
    ) -> tuple[np.ndarray, TraceResult] | None:
        task.check("tracing the layers together")
        i = group[j]
        (seed, *pins), alone = anchors[j], results[i]
        b_lo, b_hi = _row_bounds(prep, barriers, seed)
        windows = (per["N"][i], per["H"][i], per["P"][i])
        result = _trace_global(prep, seed, pins, windows, *span, per["polarity"][i],
                               np.maximum(lo, b_lo), np.minimum(hi, b_hi), False,
                               guides[j], prior)  # fmt: skip
        if result.status != "ok" and alone.status == "ok":
            return None
        return result.picks, result

    free = _unbounded(prep)
    task.progress(0.6, "Tracing the layers together")
    for j, steered in enumerate(_map(lambda j: bounded(j, *free), range(len(group)), workers)):
        if steered is not None:
            results[group[j]] = steered[1]
    picks = np.array([results[i].picks for i in group])
    score = np.array([np.mean(results[i].confidence[results[i].traced]) for i in group])
    for j, result in joint_picks(picks, anchors, score, prep.n_samples, bounded).items():
        results[group[j]] = result
    priors = bridge_priors(picks, guides, bridges, anchors, prep.traces, depth_scale)
    for j, result in held_across_bridges(picks, anchors, priors, prep.n_samples, bounded).items():
        results[group[j]] = result


def trace_layer_in_stack(
    data: Any,
    seed_trace: int,
    seed_sample: int,
    stack: np.ndarray,
    stack_confidence: np.ndarray,
    stack_seed_traces: Sequence[int],
    N: int = 200,
    H: int = 20,
    P: int = 4,
    *,
    polarity: int = 1,
    prepared: PreparedRadargram | None = None,
) -> TraceResult:
    """Trace one new ``global`` layer with layers already picked as its stack.

    The layers of ``stack`` (int rows ``[layer, trace]``, -1 untraced; the same polarity) stay
    as they are; the new layer is traced as :func:`trace_layers` traces a layer of a stack
    (:mod:`alps_app.picking.joint_tracing`): alone, then steered by the slope of the stack
    around it (:func:`~alps_app.picking.joint_tracing.stack_guides`, weighted by
    ``stack_confidence``, float ``[layer, trace]``, NaN for none), then, if it leaves its place,
    retraced at least :data:`~alps_app.picking.joint_tracing.SEPARATION_ROWS` rows from the
    layers above and below its seed (:func:`~alps_app.picking.joint_tracing.place_between`),
    each over its trusted stretch around its seed trace (``stack_seed_traces``,
    :func:`~alps_app.picking.joint_tracing.trusted_picks`): a layer of the stack that jumped
    onto a neighbour's crest does not push the new layer off its own; if it leaves a noise
    burst the stack's guide bridges off the position the guide carries it to, it is retraced
    there with that position as a prior (:func:`~alps_app.picking.joint_tracing.bridge_prior`,
    as :func:`trace_layers` does). Layers not picked at the seed trace are left out of the
    stack. Other parameters as :func:`trace_layer` in ``global`` mode.
    """
    from alps_app.picking.joint_tracing import (
        Prior,
        bridge_priors,
        depth_order,
        held_across_bridges,
        place_between,
        stack_guides,
        trusted_picks,
    )

    prep = prepared if prepared is not None else PreparedRadargram.of(data)
    alone = prep.lone_trace(seed_trace, seed_sample, N, H, P, polarity)
    t = int(seed_trace)
    keep = np.asarray(stack)[:, t] >= 0 if np.ndim(stack) == 2 else np.zeros(0, bool)
    if not np.any(keep):
        return alone
    fixed = np.asarray(stack, np.int64)[keep]
    picks = np.vstack([fixed, alone.picks[None]])
    confidence = np.vstack([np.asarray(stack_confidence, float)[keep], alone.confidence[None]])
    new = len(fixed)
    bridges: dict[int, list[tuple[int, int]]] = {}
    guides = stack_guides(picks, confidence, float(N), prep.traces, [new], bridges)
    guide = guides[new]
    windows = validate_window_sizes(N, H, P)
    seed = (t, int(alone.picks[t]))
    span = (0, prep.n_traces - 1)

    def steered(lo: np.ndarray, hi: np.ndarray, prior: Prior | None = None) -> TraceResult | None:
        result = _trace_global(
            prep, seed, [], windows, *span, polarity, lo, hi, False, guide, prior
        )
        return None if result.status != "ok" and alone.status == "ok" else result

    free = _unbounded(prep)
    result = steered(*free) or alone
    picks[new] = result.picks
    anchors = [[(t, int(row))] for row in fixed[:, t]] + [[seed]]

    def bounded(
        k: int, lo: np.ndarray, hi: np.ndarray, prior: Prior | None = None
    ) -> tuple[np.ndarray, TraceResult] | None:
        retraced = steered(lo, hi, prior)
        return None if retraced is None else (retraced.picks, retraced)

    order = depth_order(picks, [a[0] for a in anchors])
    seed_traces = [int(s) for s, k in zip(stack_seed_traces, keep) if k]
    trusted = trusted_picks(picks, [*seed_traces, t])[:new]
    placed = place_between(
        new, result.picks, order, dict(enumerate(trusted)), anchors, prep.n_samples, bounded
    )
    if placed is not None:
        result = placed[1]
        picks[new] = result.picks
    priors = bridge_priors(picks, guides, bridges, anchors, prep.traces, float(N))
    result = held_across_bridges(picks, anchors, priors, prep.n_samples, bounded).get(new, result)
    if result.flags is None:
        return result
    left = stack_flags(picks, [t] * len(picks), [new])[new]
    return replace(result, flags=join_stretches(result.flags | left, FLAG_JOIN_TRACES))


def _map(fn: Callable[[int], Any], items: Sequence[int] | range, workers: int | None) -> list[Any]:
    """``[fn(i) for i in items]`` in threads (the compiled loops release the GIL)."""
    n_workers = min(len(items), workers if workers is not None else _cpu_count())
    if n_workers <= 1:
        return [fn(i) for i in items]
    with ThreadPoolExecutor(max_workers=n_workers) as pool:
        return list(pool.map(fn, items))


def _with_stack_flags(results: list[TraceResult], anchors: list[int]) -> list[TraceResult]:
    """The ``global`` results with the flags of the layers that left their place in the stack
    of all the layers traced (:func:`~alps_app.picking.confidence.stack_flags`) added."""
    stack = stack_flags(np.array([r.picks for r in results]), anchors)
    return [
        r if r.flags is None else replace(r, flags=join_stretches(r.flags | f, FLAG_JOIN_TRACES))
        for r, f in zip(results, stack)
    ]


def _cpu_count() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def retrace(
    data: Any,
    picks: np.ndarray,
    region: tuple[int, int],
    seed: tuple[int, int],
    N: int = 200,
    H: int = 20,
    P: int = 4,
    mode: str = DEFAULT_MODE,
    *,
    confidence: np.ndarray | None = None,
    **kw: Any,
) -> TraceResult:
    """Re-trace traces ``region[0]..region[1]`` (inclusive) of a layer from a seed inside them.

    As ALPS' local modification (thesis section 2.3.3): the region is traced from the seed with
    :func:`trace_layer` restricted to it, and the new picks replace the old ones there in a copy
    of ``picks``.

    Parameters
    ----------
    data
        As for :func:`trace_layer`.
    picks
        int ``[n_traces]`` current rows of the layer (-1 = no pick).
    region
        First and last trace (inclusive) to re-trace.
    seed
        (trace, sample) of the new seed, inside the region.
    N, H, P, mode
        As for :func:`trace_layer`.
    confidence
        The layer's current confidence, kept outside the region (default: 1 where there is an
        old pick, the picks being the user's to keep, 0 elsewhere).
    **kw
        Further keyword arguments of :func:`trace_layer` (``polarity``, ``barriers``...).

    Returns
    -------
    TraceResult
        For the whole layer (cost and margin NaN outside the region); ``status`` and
        ``warnings`` describe the re-traced region.
    """
    prep = kw.pop("prepared", None) or PreparedRadargram.of(data)
    old = np.asarray(picks, dtype=np.int64)
    if old.shape != (prep.n_traces,):
        raise ALPSParameterError(
            f"picks must have one row per trace ({prep.n_traces}), got {old.shape}"
        )
    if confidence is None:
        old_conf = np.where(old >= 0, 1.0, 0.0)
    else:
        old_conf = np.asarray(confidence, dtype=np.float64)
        if old_conf.shape != old.shape:
            raise ALPSParameterError(
                f"confidence must have one value per trace ({prep.n_traces}), got {old_conf.shape}"
            )
    t0, t1 = (int(v) for v in region)
    if not t0 <= int(seed[0]) <= t1:
        raise ALPSParameterError(f"the seed trace {seed[0]} is outside the region {t0}..{t1}")
    if mode == "global":
        new = _retrace_pinned(prep, old, (t0, t1), seed, (N, H, P), kw)
    else:
        new = trace_layer(prep, seed[0], seed[1], N, H, P, mode, t0, t1, **kw)
    inside = np.zeros(prep.n_traces, dtype=bool)
    inside[t0 : t1 + 1] = True
    return TraceResult(
        picks=np.where(inside, new.picks, old),
        cost=np.where(inside, new.cost, np.nan),
        margin=np.where(inside, new.margin, np.nan),
        confidence=np.where(inside, new.confidence, np.where(old >= 0, old_conf, 0.0)),
        status=new.status,
        warnings=new.warnings,
        flags=None if new.flags is None else inside & new.low_confidence,
    )


def _retrace_pinned(
    prep: PreparedRadargram,
    old: np.ndarray,
    region: tuple[int, int],
    seed: tuple[int, int],
    windows: tuple[int, int, int],
    kw: dict[str, Any],
) -> TraceResult:
    """``global`` retrace of ``region`` pinned to the old picks just outside it.

    The traced range is widened by one trace on each side that has an old pick, and that pick
    is pinned, so the new picks join the old ones without a step at the box edges. The seed is
    moved to its raw peak within ``P/2`` rows first (the pins are kept as they are).
    """
    from alps_app.picking import viterbi  # numba: imported when first traced

    t0, t1 = region
    polarity = kw.get("polarity", 1)
    trace, row = _point(prep, seed, "the seed")
    lo, hi = _row_bounds(prep, kw.get("barriers"), (trace, row))
    row = int(viterbi.snap_row(prep.traces[trace], row, windows[2] // 2, lo[trace], hi[trace],
                               polarity))  # fmt: skip
    pins = list(kw.pop("extra_seeds", ()))
    first, last = t0, t1
    for edge in (t0 - 1, t1 + 1):
        if 0 <= edge < prep.n_traces and old[edge] >= 0 and edge != trace:
            reach = abs(int(old[edge]) - row) <= (windows[1] // 2) * abs(edge - trace)
            if reach and lo[edge] <= old[edge] <= hi[edge]:
                pins.append((edge, int(old[edge])))
                first, last = min(first, edge), max(last, edge)
    kw = {**kw, "snap_seeds": False, "extra_seeds": pins}
    return trace_layer(prep, trace, row, *windows, "global", first, last, **kw)


@functools.cache
def warm_up() -> None:
    """Trace a tiny random radargram once in every mode, once per process.

    The compiled kernels of the tracer are loaded (or compiled) on their first call, which
    takes seconds. An application calls this on a worker thread before the user's first pick
    so that pick returns at once; later calls do nothing.
    """
    data = np.random.default_rng(0).standard_normal((64, 32))
    for mode in MODES:
        trace_layer(data, 16, 32, N=8, H=4, P=2, mode=mode)
