"""Gaussian smoothing of picks against MATLAB's documented ``smoothdata`` behaviour."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from alps_app.errors import ALPSParameterError
from alps_app.picking.editing import clip_rows, gaussian_smooth, gaussian_window, smooth_picks

# Example published by MathWorks for smoothdata(g, 'gaussian', 5) (MATLAB Answers 406563).
MATLAB_INPUT = [0.27, -0.13, 0.3, -0.1, -0.12, -0.01, -0.21, -0.13, -0.11, -0.05, -0.26, 0.04]
MATLAB_OUTPUT = [
    0.1330, 0.0861, 0.0728, -0.0039, -0.0703, -0.0971,
    -0.1313, -0.1338, -0.1139, -0.1154, -0.1196, -0.0715,
]  # fmt: skip


def test_gaussian_smooth_matches_matlab_example():
    np.testing.assert_allclose(gaussian_smooth(MATLAB_INPUT, 5), MATLAB_OUTPUT, atol=5e-5)


def test_gaussian_window_sigma_is_a_fifth_of_the_width():
    weights, before = gaussian_window(10)
    assert weights.size == 10 and before == 5
    # offset +-sigma (= 2 traces) has weight exp(-1/2) of the centre
    assert weights[before + 2] == pytest.approx(np.exp(-0.5) * weights[before])
    assert weights[before - 2] == pytest.approx(weights[before + 2])


@pytest.mark.parametrize("window", [0, -3, 2.5])
def test_bad_window_raises(window):
    with pytest.raises(ALPSParameterError):
        gaussian_window(window)


@given(st.integers(0, 4000), st.integers(1, 300), st.integers(1, 25))
def test_flat_layer_stays_flat(row, n, window):
    picks = np.full(n, row)
    np.testing.assert_array_equal(smooth_picks(picks, window), picks)


def test_gaps_stay_gaps_and_are_left_out():
    picks = np.array([100] * 8 + [-1] * 4 + [100] * 8)
    out = smooth_picks(picks)
    np.testing.assert_array_equal(out, picks)  # a gap never pulls neighbours towards -1


def test_spike_is_spread_and_rounded():
    picks = np.full(41, 100)
    picks[20] = 150
    out = smooth_picks(picks)
    assert out.dtype == np.int64
    weights, before = gaussian_window(10)
    # the spiked trace keeps the centre weight's share of the 50-row step
    expected = 100 + 50 * weights[before] / weights.sum()
    assert out[20] == int(np.floor(expected + 0.5))
    assert out[20] < 150 and out.max() == out[20]
    assert out[0] == 100 and out[-1] == 100


@given(st.lists(st.integers(-1, 500), min_size=1, max_size=200))
def test_smoothed_rows_stay_between_neighbour_extremes(values):
    picks = np.array(values)
    out = smooth_picks(picks)
    valid = picks >= 0
    np.testing.assert_array_equal(out < 0, ~valid)
    if valid.any():
        assert out[valid].min() >= picks[valid].min()
        assert out[valid].max() <= picks[valid].max()


def test_clip_rows():
    np.testing.assert_array_equal(clip_rows([-5, 3, 99], 10), [0, 3, 9])
    np.testing.assert_array_equal(clip_rows([-5, 99], None), [0, 99])
