"""``alps`` mode against the exact oracle of the original ALPS tracer (``reference_tracer``).

Where the oracle produces a layer (status ``"ok"``) the picks must be identical; where the
original failed, every pick the oracle made before failing must be reproduced and our tracer
must not raise.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from alps_app.errors import ALPSParameterError
from alps_app.picking.tracer import PreparedRadargram, trace_layer, trace_layers

ORACLE_FAILURES = (ValueError, ZeroDivisionError, IndexError)
"""Exceptions the oracle itself raises in some of the cases where the original crashed."""

SETTINGS = settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def layered(n_samples, n_traces, rng, n_layers=6, noise=0.05):
    """Smooth undulating Gaussian-pulse layers plus white noise, float32 ``[sample, trace]``."""
    rows = np.arange(n_samples)[:, None]
    t = np.arange(n_traces)[None, :]
    data = noise * rng.standard_normal((n_samples, n_traces))
    for _ in range(n_layers):
        centre = rng.uniform(0.1, 0.9) * n_samples
        swing = rng.uniform(0, 6) * np.sin(2 * np.pi * t / rng.uniform(40, 200) + rng.uniform(0, 6))
        width = rng.uniform(1.5, 4)
        data += rng.uniform(0.3, 1.0) * np.exp(-(((rows - centre - swing) / width) ** 2))
    return data.astype(np.float32)


@st.composite
def random_case(draw):
    """A random radargram (noise, random walk or small integers with ties) and a random seed."""
    n_samples = draw(st.integers(8, 160))
    n_traces = draw(st.integers(1, 120))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    kind = draw(st.sampled_from(["noise", "walk", "ties", "layers"]))
    if kind == "ties":
        data = rng.integers(-2, 3, (n_samples, n_traces)).astype(np.float32)
    elif kind == "layers":
        data = layered(n_samples, n_traces, rng)
    else:
        data = rng.standard_normal((n_samples, n_traces)).astype(np.float32)
        if kind == "walk":
            data = np.cumsum(data, axis=0)
    n = 2 * draw(st.integers(1, n_samples // 2 + 4))
    h = 2 * draw(st.integers(1, 12))
    p = 2 * draw(st.integers(1, 5))
    seed = (draw(st.integers(0, n_traces - 1)), draw(st.integers(0, n_samples - 1)))
    return data, seed, (n, h, p)


def oracle_picks(reference_tracer, data, seed, windows):
    """The oracle's result, or None where the oracle raises (the original crashed there)."""
    try:
        return reference_tracer.trace_layer(data, *seed, *windows)
    except ORACLE_FAILURES:
        return None


def assert_agrees(ours, ref):
    if ref.status == "ok":
        np.testing.assert_array_equal(ours.picks, ref.picks)
        assert ours.status == "ok"
    else:
        traced = ref.picks >= 0
        np.testing.assert_array_equal(ours.picks[traced], ref.picks[traced])


@SETTINGS
@given(case=random_case())
def test_alps_matches_oracle_on_random_radargrams(reference_tracer, case):
    data, seed, windows = case
    ours = trace_layer(data, *seed, *windows, mode="alps")
    ref = oracle_picks(reference_tracer, data, seed, windows)
    assert ((ours.picks >= -1) & (ours.picks < data.shape[0])).all()
    if ref is not None:
        assert_agrees(ours, ref)


@st.composite
def layered_case(draw):
    """Layered radargram whose windows stay well inside the data, so the original succeeds."""
    n_traces = draw(st.integers(20, 150))
    n_samples = draw(st.integers(200, 320))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    data = layered(n_samples, n_traces, rng, n_layers=draw(st.integers(3, 10)))
    n = 2 * draw(st.integers(5, 40))
    h = 2 * draw(st.integers(1, 8))
    p = 2 * draw(st.integers(1, 4))
    margin = n // 2 + h + 30
    seed = (
        draw(st.integers(0, n_traces - 6)),
        draw(st.integers(margin, n_samples - margin)),
    )
    return data, seed, (n, h, p)


@SETTINGS
@given(case=layered_case())
def test_alps_matches_oracle_on_layered_radargrams(reference_tracer, case):
    data, seed, windows = case
    ref = oracle_picks(reference_tracer, data, seed, windows)
    assume(ref is not None and ref.status == "ok")
    ours = trace_layer(data, *seed, *windows, mode="alps")
    np.testing.assert_array_equal(ours.picks, ref.picks)
    assert ours.status == "ok" and ours.warnings == ()


def test_batch_matches_oracle_batch(reference_tracer):
    rng = np.random.default_rng(4)
    data = layered(300, 400, rng, n_layers=12)
    seeds = [(0, 100), (0, 150), (37, 120), (200, 180), (399 - 6, 200)]
    windows = ([40, 60, 40, 80, 20], [10, 10, 6, 20, 4], [4, 2, 6, 4, 2])
    ours = trace_layers(data, seeds, *windows, mode="alps", workers=2)
    xs, ys = zip(*seeds)
    refs = reference_tracer.trace_layers(data, xs, ys, *windows)
    for o, r in zip(ours, refs):
        assert_agrees(o, r)
    for k, (o, s) in enumerate(zip(ours, seeds)):
        single = trace_layer(data, *s, *(w[k] for w in windows), mode="alps")
        np.testing.assert_array_equal(o.picks, single.picks)


def test_more_traces_than_samples_does_not_crash(reference_tracer):
    rng = np.random.default_rng(5)
    data = layered(64, 300, rng)
    prep = PreparedRadargram(data)
    failed = 0
    for y in range(30, 60, 3):
        ref = reference_tracer.trace_layer(data, 150, y, 40, 6, 4)
        ours = trace_layer(prep, 150, y, 40, 6, 4, mode="alps")
        assert_agrees(ours, ref)
        if ref.status != "ok":
            failed += 1
            assert ours.status != "ok" and ours.warnings
    assert failed >= 3


@pytest.mark.parametrize("offset", [2, 3, 4, 5])
def test_seed_in_last_five_traces_is_traced(reference_tracer, offset):
    """The original crashed there; extending the data by traces the passes never read must not
    change the picks, so the oracle on the extended data is the reference."""
    rng = np.random.default_rng(offset)
    data = layered(260, 120, rng)
    seed = (data.shape[1] - offset, 130)
    original = oracle_picks(reference_tracer, data, seed, (40, 10, 4))
    assert original is None or original.status != "ok"
    ours = trace_layer(data, *seed, 40, 10, 4, mode="alps")
    extended = np.concatenate([data, layered(260, 10, rng)], axis=1)
    ref = reference_tracer.trace_layer(extended, *seed, 40, 10, 4)
    assert ref.status == "ok"
    np.testing.assert_array_equal(ours.picks, ref.picks[: data.shape[1]])
    assert ours.status == "ok"


def test_seed_on_last_trace_is_traced_backward():
    rng = np.random.default_rng(9)
    data = layered(260, 80, rng)
    res = trace_layer(data, 79, 130, 40, 10, 4, mode="alps")
    assert res.status == "ok"
    assert (res.picks >= 0).all()


def test_window_reaching_the_top_ends_the_layer(reference_tracer):
    rng = np.random.default_rng(11)
    data = layered(200, 100, rng)
    ref = reference_tracer.trace_layer(data, 50, 30, 100, 10, 4)
    assert ref.status.startswith("oob")
    ours = trace_layer(data, 50, 30, 100, 10, 4, mode="alps")
    assert_agrees(ours, ref)
    assert ours.status.startswith("edge") and ours.warnings


@pytest.mark.parametrize("windows", [(199, 20, 4), (200, 21, 4), (200, 20, 3), (0, 20, 4)])
def test_odd_or_empty_windows_are_rejected(windows):
    data = np.zeros((300, 10), dtype=np.float32)
    with pytest.raises(ALPSParameterError):
        trace_layer(data, 5, 150, *windows, mode="alps")
