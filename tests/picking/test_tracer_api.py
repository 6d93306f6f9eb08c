"""Interface of the tracer: validation, inputs, polarity, batches, retrace, barriers, pins and
review flags."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import Radargram
from alps_app.picking.tracer import PreparedRadargram, retrace, trace_layer, trace_layers

MODES = ["alps", "global"]


def pulses(n_samples, n_traces, centres, width=2.0, amplitudes=None, noise=0.0, seed=0):
    """Gaussian pulses on the given row paths (``centres``: one [n_traces] array per layer)."""
    rng = np.random.default_rng(seed)
    rows = np.arange(n_samples)[:, None]
    data = noise * rng.standard_normal((n_samples, n_traces))
    amplitudes = amplitudes if amplitudes is not None else [1.0] * len(centres)
    for path, amp in zip(centres, amplitudes):
        data += amp * np.exp(-(((rows - np.asarray(path)[None, :]) / width) ** 2))
    return data.astype(np.float32)


@pytest.fixture(scope="module")
def two_layers():
    """A weaker layer 18 rows below a strong one, both undulating, mild noise."""
    t = np.arange(300)
    upper = 140 + 6 * np.sin(2 * np.pi * t / 150)
    lower = upper + 18
    data = pulses(320, 300, [upper, lower], width=4.0, amplitudes=[1.0, 0.6], noise=0.02, seed=1)
    return data, np.rint(upper).astype(int), np.rint(lower).astype(int)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"N": 0},
        {"N": -4},
        {"H": 7},
        {"P": 2.5},
        {"N": True},
        {"N": "200"},
        {"H": None},
        {"P": float("inf")},
        {"mode": "greedy"},
        {"polarity": 0},
        {"start": 50, "stop": 40},
        {"start": 200},
        {"stop": 300},
    ],
)
def test_invalid_parameters_raise(two_layers, kwargs):
    data = two_layers[0]
    with pytest.raises(ALPSParameterError):
        trace_layer(data, 100, 150, **kwargs)


@pytest.mark.parametrize("seed", [(-1, 10), (300, 10), (10, -1), (10, 320)])
def test_seed_outside_data_raises(two_layers, seed):
    with pytest.raises(ALPSParameterError):
        trace_layer(two_layers[0], *seed)


@pytest.mark.parametrize(
    "bad", [np.zeros(10), np.zeros((0, 5)), np.full((20, 5), np.nan), np.array([["a"]])]
)
def test_invalid_data_raise(bad):
    with pytest.raises(ALPSParameterError):
        PreparedRadargram(bad)


def test_radargram_and_prepared_inputs_agree(two_layers):
    data = two_layers[0]
    rg = Radargram(data, sample_interval_ns=0.2)
    ref = trace_layer(data, 100, 140, 40, 10, 4)
    for source in (rg, PreparedRadargram(data), PreparedRadargram(rg)):
        np.testing.assert_array_equal(trace_layer(source, 100, 140, 40, 10, 4).picks, ref.picks)
    prepared = trace_layer(None, 100, 140, 40, 10, 4, prepared=PreparedRadargram(data))
    np.testing.assert_array_equal(prepared.picks, ref.picks)


@pytest.mark.parametrize("mode", MODES)
def test_minima_of_negated_data_are_the_maxima(two_layers, mode):
    data = two_layers[0]
    pos = trace_layer(data, 100, 155, 40, 10, 4, mode=mode)
    neg = trace_layer(-data, 100, 155, 40, 10, 4, mode=mode, polarity=-1)
    np.testing.assert_array_equal(neg.picks, pos.picks)


def test_trace_layers_matches_single_calls(two_layers):
    data = two_layers[0]
    seeds = [(10, 140), (150, 150), (290, 160)]
    modes = ["alps", "global", "alps"]
    res = trace_layers(data, seeds, N=[40, 60, 20], H=10, P=[4, 2, 4], mode=modes)
    for r, s, n, p, m in zip(res, seeds, [40, 60, 20], [4, 2, 4], modes):
        np.testing.assert_array_equal(r.picks, trace_layer(data, *s, n, 10, p, mode=m).picks)
    with pytest.raises(ALPSParameterError):
        trace_layers(data, seeds, N=[40, 60])
    with pytest.raises(ALPSParameterError):
        trace_layers(data, seeds, H=[10, 10, 9])
    assert trace_layers(data, []) == []


def test_retrace_replaces_only_the_region(two_layers):
    data, upper, lower = two_layers
    old = upper.copy()
    mode = "alps"
    res = retrace(data, old, (100, 180), (140, lower[140]), 40, 10, 4, mode=mode)
    alone = trace_layer(data, 140, lower[140], 40, 10, 4, mode=mode, start=100, stop=180)
    np.testing.assert_array_equal(res.picks[100:181], alone.picks[100:181])
    np.testing.assert_array_equal(res.picks[:100], upper[:100])
    np.testing.assert_array_equal(res.picks[181:], upper[181:])
    assert np.abs(res.picks[100:181] - lower[100:181]).max() <= 2
    assert (res.confidence[:100] == 1).all()
    with pytest.raises(ALPSParameterError):
        retrace(data, old, (100, 180), (90, 150))
    with pytest.raises(ALPSParameterError):
        retrace(data, old[:-1], (100, 180), (140, 150))


def test_global_retrace_joins_the_picks_outside_the_box(two_layers):
    """A layer that hopped to its neighbour in 100..180 is retraced from a click on its own
    reflector: the box is pinned to the old picks at traces 99 and 181, so no step at its edges."""
    data, upper, lower = two_layers
    old = lower.copy()
    old[100:181] = upper[100:181]
    res = retrace(data, old, (100, 180), (140, lower[140] + 1), 40, 10, 4, mode="global")
    np.testing.assert_array_equal(res.picks[:100], old[:100])
    np.testing.assert_array_equal(res.picks[181:], old[181:])
    assert np.abs(res.picks[100:181] - lower[100:181]).max() <= 1
    assert abs(res.picks[100] - res.picks[99]) <= 1 and abs(res.picks[181] - res.picks[180]) <= 1
    assert not res.low_confidence[:100].any() and not res.low_confidence[181:].any()


def test_global_barrier_is_never_touched(two_layers):
    """Seeded one row below the strong layer, the path must stay strictly below it."""
    data, upper, _ = two_layers
    barrier = upper[None, :]
    free = trace_layer(data, 150, upper[150] + 1, 40, 10, 4, mode="global")
    assert (np.abs(free.picks - upper) <= 1).mean() > 0.9
    fenced = trace_layer(data, 150, upper[150] + 1, 40, 10, 4, mode="global", barriers=barrier)
    assert (fenced.picks > upper).all()


def test_barrier_gap_and_side(two_layers):
    data, upper, lower = two_layers
    barrier = np.where(np.arange(300) % 50 == 0, -1, lower)[None, :]
    res = trace_layer(data, 100, upper[100], 40, 10, 4, mode="global", barriers=barrier)
    ok = barrier[0] >= 0
    assert (res.picks[ok] < barrier[0, ok]).all()
    with pytest.raises(ALPSParameterError):
        trace_layer(data, 100, lower[100], mode="global", barriers=barrier)
    with pytest.raises(ALPSParameterError):
        trace_layer(data, 100, upper[100], mode="global", barriers=np.zeros((1, 5)))


def test_alps_stops_before_a_barrier(two_layers):
    data, upper, lower = two_layers
    barrier = (upper + np.where(np.arange(300) < 200, 9, -4))[None, :]
    res = trace_layer(data, 100, upper[100], 40, 10, 4, mode="alps", barriers=barrier)
    assert res.status == "edge_forward" and res.warnings
    assert (res.picks[200:] == -1).all() and (res.picks[:200] >= 0).all()


def test_global_passes_through_pinned_points(two_layers):
    """A pin on the lower layer forces the path of a seed on the upper one across to it."""
    data, upper, lower = two_layers
    res = trace_layer(
        data, 50, upper[50], 40, 10, 4, mode="global", extra_seeds=[(250, lower[250])]
    )
    assert abs(res.picks[250] - lower[250]) <= 1 and abs(res.picks[50] - upper[50]) <= 1
    assert np.abs(np.diff(res.picks)).max() <= 5 + 2 * 2  # path step H/2, snap P/2 each end
    assert np.abs(res.picks[260:] - lower[260:]).max() <= 2
    with pytest.raises(ALPSParameterError):
        trace_layer(data, 50, 140, mode="global", extra_seeds=[(52, 200)])
    with pytest.raises(ALPSParameterError):
        trace_layer(data, 50, 140, mode="global", extra_seeds=[(50, 150)])
    with pytest.raises(ALPSParameterError):
        trace_layer(data, 50, 140, mode="alps", extra_seeds=[(250, 150)])


@pytest.mark.parametrize("mode", MODES)
def test_noisy_section_is_flagged_for_review(mode):
    t = np.arange(400)
    path = 150 + 5 * np.sin(2 * np.pi * t / 200)
    data = pulses(300, 400, [path], noise=0.02, seed=3)
    rng = np.random.default_rng(4)
    data[:, 200:240] += 3.0 * rng.standard_normal((300, 40)).astype(np.float32)  # hides it
    res = trace_layer(data, 50, int(round(path[50])), 40, 10, 4, mode=mode)
    flagged = res.low_confidence
    assert flagged[200:240].mean() > 0.5
    assert flagged[:190].mean() < 0.05
    assert res.confidence[50] == 1.0
    assert not res.low_confidence[res.picks < 0].any()


def test_unsnapped_seed_is_kept_as_given(two_layers):
    data, upper, _ = two_layers
    row = int(upper[100]) + 2
    snapped = trace_layer(data, 100, row, 40, 10, 4, mode="global")
    given = trace_layer(data, 100, row, 40, 10, 4, mode="global", snap_seeds=False)
    assert abs(snapped.picks[100] - upper[100]) <= 1
    assert given.picks[100] == row
    assert np.abs(given.picks[110:] - upper[110:]).max() <= 1
    with pytest.raises(ALPSParameterError):
        trace_layer(data, 100, row, mode="alps", snap_seeds=False)
