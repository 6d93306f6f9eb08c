"""Properties of both tracing modes on random and synthetic radargrams."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from alps_app.picking.tracer import PreparedRadargram, trace_layer
from alps_app.processing import envelope
from alps_app.synthetic import synthetic_firn

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def layered(n_samples, n_traces, rng, n_layers=6, noise=0.05, centres=None):
    """Smooth undulating Gaussian-pulse layers plus white noise, float32 ``[sample, trace]``.

    Layers are centred (on average) on ``centres`` rows, or on random rows.
    """
    rows = np.arange(n_samples)[:, None]
    t = np.arange(n_traces)[None, :]
    data = noise * rng.standard_normal((n_samples, n_traces))
    if centres is None:
        centres = rng.uniform(0.1, 0.9, n_layers) * n_samples
    for centre in centres:
        swing = rng.uniform(0, 6) * np.sin(2 * np.pi * t / rng.uniform(40, 200) + rng.uniform(0, 6))
        width = rng.uniform(1.5, 4)
        data += rng.uniform(0.3, 1.0) * np.exp(-(((rows - centre - swing) / width) ** 2))
    return data.astype(np.float32)


@st.composite
def any_case(draw, max_samples=120, max_traces=80):
    """Random data (noise or layers), any seed inside it and any even window sizes."""
    n_samples = draw(st.integers(1, max_samples))
    n_traces = draw(st.integers(1, max_traces))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    if draw(st.booleans()):
        data = rng.standard_normal((n_samples, n_traces)).astype(np.float32)
    else:
        data = layered(n_samples, n_traces, rng)
    windows = tuple(2 * draw(st.integers(1, m)) for m in (80, 30, 10))
    seed = (draw(st.integers(0, n_traces - 1)), draw(st.integers(0, n_samples - 1)))
    return data, seed, windows


@SETTINGS
@given(case=any_case(), mode=st.sampled_from(["alps", "global"]), polarity=st.sampled_from([1, -1]))
def test_picks_inside_data_and_never_raises(case, mode, polarity):
    data, seed, windows = case
    res = trace_layer(data, *seed, *windows, mode=mode, polarity=polarity)
    traced = res.picks >= 0
    assert ((res.picks == -1) | (traced & (res.picks < data.shape[0]))).all()
    assert res.status in ("ok", "edge_forward", "edge_backward", "edge_both")
    assert ((res.confidence >= 0) & (res.confidence <= 1)).all()
    assert (res.confidence[~traced] == 0).all() and np.isnan(res.cost[~traced]).all()
    if res.status == "ok":
        assert traced.all()


@SETTINGS
@given(case=any_case())
def test_alps_range_restriction_is_a_truncation(case):
    """Each pass only looks ahead of itself, so restricting the range truncates the layer."""
    data, seed, windows = case
    n_traces = data.shape[1]
    start, stop = max(seed[0] - 7, 0), min(seed[0] + 5, n_traces - 1)
    full = trace_layer(data, *seed, *windows, mode="alps")
    part = trace_layer(data, *seed, *windows, mode="alps", start=start, stop=stop)
    inside = np.zeros(n_traces, bool)
    inside[start : stop + 1] = True
    np.testing.assert_array_equal(part.picks[inside], full.picks[inside])
    assert (part.picks[~inside] == -1).all()


@SETTINGS
@given(case=any_case(max_samples=200, max_traces=150))
def test_global_path_is_mirror_symmetric(case):
    """Forward and backward passes are the same computation: a trace-reversed radargram gives
    the reversed layer."""
    data, (x, y), windows = case
    res = trace_layer(data, x, y, *windows, mode="global")
    mirrored = trace_layer(data[:, ::-1], data.shape[1] - 1 - x, y, *windows, mode="global")
    np.testing.assert_array_equal(mirrored.picks, res.picks[::-1])


@pytest.mark.parametrize("mode", ["alps", "global"])
def test_forward_then_backward_is_consistent(mode):
    """Re-seeding a traced layer at its far end and tracing back gives the same layer."""
    rng = np.random.default_rng(21)
    centres = (90, 150, 210)
    data = layered(300, 400, rng, noise=0.002, centres=centres)
    prep = PreparedRadargram(data)
    for row in centres:
        start = int(np.argmax(data[row - 8 : row + 9, 0])) + row - 8
        there = trace_layer(prep, 0, start, 40, 10, 4, mode=mode)
        assert there.status == "ok"
        back = trace_layer(prep, 399, there.picks[399], 40, 10, 4, mode=mode)
        diff = np.abs(back.picks - there.picks)
        assert diff.max() <= 2 and np.mean(diff <= 1) >= 0.95


@SETTINGS
@given(
    seed=st.integers(0, 2**32 - 1),
    shift=st.integers(1, 40),
    mode=st.sampled_from(["alps", "global"]),
)
def test_shifted_radargram_gives_shifted_picks(seed, shift, mode):
    rng = np.random.default_rng(seed)
    data = layered(360, 60, rng, n_layers=8)
    x, y = int(rng.integers(0, 55)), int(rng.integers(150, 210))
    res = trace_layer(data, x, y, 40, 10, 4, mode=mode)
    assume(res.status == "ok")
    padded = np.concatenate([np.zeros((shift, 60), np.float32), data], axis=0)
    moved = trace_layer(padded, x, y + shift, 40, 10, 4, mode=mode)
    assert moved.status == "ok"
    np.testing.assert_array_equal(moved.picks, res.picks + shift)


@SETTINGS
@given(seed=st.integers(0, 2**32 - 1), mode=st.sampled_from(["alps", "global"]))
def test_flat_layer_gives_flat_trace(seed, mode):
    """Identical traces: the layer through a local maximum of the trace the mode peaks on (the
    11-sample moving average in ``alps``, the raw trace in ``global``) stays there."""
    rng = np.random.default_rng(seed)
    profile = np.convolve(rng.standard_normal(300), np.ones(5) / 5, mode="same")
    data = np.repeat(profile[:, None], 50, axis=1).astype(np.float32)
    width = 11 if mode == "alps" else 1
    smooth = np.convolve(data[:, 0].astype(np.float64), np.ones(width) / width, mode="same")
    row = 120 + int(np.argmax(smooth[120:180]))
    assume(smooth[row] > max(smooth[row - 3 : row].max(), smooth[row + 1 : row + 4].max()))
    x = int(rng.integers(0, 50))
    res = trace_layer(data, x, row, 40, 10, 4, mode=mode)
    assert res.status == "ok"
    assert (res.picks == row).all()


def _errors(picks, truth):
    traced = picks >= 0
    return np.abs(picks[traced] - truth[traced]), traced


def test_global_does_not_jump_where_alps_does():
    """Tight layer pairs, noise bursts and diffractions: the greedy tracer hops to neighbouring
    reflectors, the global path stays on every resolvable layer it was seeded on."""
    rg, truth = synthetic_firn(
        1024, 1000, seed=3, layers=10, pairs=2, noise=0.05, bursts=2, diffractions=2
    )
    prep = PreparedRadargram(envelope(rg))
    jumped = 0
    for k in np.flatnonzero(truth.resolvable):
        rows = np.rint(truth.rows[k]).astype(int)
        alps = trace_layer(prep, 500, rows[500], 200, 20, 4, mode="alps")
        err, _ = _errors(alps.picks, rows)
        if err.max() <= 10:
            continue
        jumped += 1
        glob = trace_layer(prep, 500, rows[500], 200, 20, 4, mode="global")
        err, traced = _errors(glob.picks, rows)
        assert traced.all()
        assert err.max() <= 8, f"layer {k}: global path left the layer by {err.max()} rows"
        assert np.mean(err <= 2) >= 0.9, f"layer {k}: {np.mean(err <= 2):.2f} within 2 rows"
    assert jumped >= 3, "the synthetic case no longer makes the greedy tracer jump"


@pytest.mark.parametrize("memo_bytes", [0, 200_000])
def test_global_reuse_of_dissimilarity_changes_nothing(monkeypatch, memo_bytes):
    """The second pass and overlapping chunks reuse stored dissimilarities (every trace, or a
    ring of a few slots here); computing every step afresh (no store) gives the same path (the
    costs to rounding: a step reused was computed for a band a row or two away)."""
    from alps_app.picking import viterbi

    rng = np.random.default_rng(5)
    prep = PreparedRadargram(layered(300, 700, rng, noise=0.2))
    lo = np.zeros(700, dtype=np.int64)
    hi = np.full(700, 299, dtype=np.int64)
    seed = (350, int(np.argmax(prep.traces[350])))
    pins = [(40, viterbi.snap_row(prep.traces[40], seed[1], 40, 0, 299, 1))]

    def path() -> viterbi.Path:
        return viterbi.trace_path(prep.traces, seed, pins, 60, 10, 4, 0, 699, 1, lo, hi)

    stored = path()
    monkeypatch.setattr(viterbi, "MEMO_BYTES", memo_bytes)
    afresh = path()
    for name in ("picks", "deviation"):
        np.testing.assert_array_equal(getattr(afresh, name), getattr(stored, name))
    for name in ("cost", "margin", "coherence"):
        np.testing.assert_allclose(getattr(afresh, name), getattr(stored, name), rtol=1e-9)


def threaded_case() -> tuple[PreparedRadargram, tuple[int, int], list[tuple[int, int]]]:
    """Noisy layers over 1500 traces, a seed and a pin: three segments of 200-800 steps."""
    rng = np.random.default_rng(7)
    prep = PreparedRadargram(layered(300, 1500, rng, noise=0.2))
    seed = (700, int(np.argmax(prep.traces[700])))
    return (
        prep,
        seed,
        [(500, int(np.argmax(prep.traces[500, seed[1] - 2 : seed[1] + 3])) + seed[1] - 2)],
    )


@pytest.mark.parametrize("ring", [None, 300])
def test_global_threads_change_nothing(monkeypatch, ring):
    """Segments run in parallel threads and each second pass a few chunks behind its first
    pass (here also with a memo ring of 300 slots, shorter than the 800-step segment, so that
    its first pass waits for its second pass); one segment and one pass after the other gives
    the same path, bit for bit."""
    from alps_app.picking import viterbi

    if ring is not None:
        monkeypatch.setattr(viterbi, "RING_SLOTS", ring)
    prep, seed, pins = threaded_case()
    lo = np.zeros(1500, dtype=np.int64)
    hi = np.full(1500, 299, dtype=np.int64)

    def path() -> viterbi.Path:
        return viterbi.trace_path(prep.traces, seed, pins, 60, 10, 4, 0, 1499, 1, lo, hi)

    monkeypatch.setattr(viterbi, "PIPELINE_STEPS", 1)
    threaded = path()
    monkeypatch.setattr(viterbi, "PIPELINE_STEPS", 10**9)
    alone = path()
    assert np.all(threaded.picks >= 0)
    for name in ("picks", "cost", "margin", "coherence", "deviation"):
        np.testing.assert_array_equal(getattr(threaded, name), getattr(alone, name))


def test_a_failing_first_pass_is_raised_not_waited_for(monkeypatch):
    """An error in the first pass of a segment, running in its own thread, reaches the caller
    (the second pass waiting for its guide is released)."""
    from alps_app.picking import viterbi

    prep, seed, pins = threaded_case()
    lo = np.zeros(1500, dtype=np.int64)
    hi = np.full(1500, 299, dtype=np.int64)
    segment = viterbi._segment

    def failing(*args, committed=None, **kw):
        if committed is not None:
            raise MemoryError("first pass")
        return segment(*args, committed=committed, **kw)

    monkeypatch.setattr(viterbi, "PIPELINE_STEPS", 1)
    monkeypatch.setattr(viterbi, "_segment", failing)
    with pytest.raises(MemoryError, match="first pass"):
        viterbi.trace_path(prep.traces, seed, pins, 60, 10, 4, 0, 1499, 1, lo, hi)
