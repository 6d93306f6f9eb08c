"""The display pyramid: every level value is the signed peak of its block, thin reflectors
survive zooming out, and the 8-bit codes are those of the view's grey mapping."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.processing.display import grey_levels
from alps_app.processing.display_pyramid import (
    DisplayPyramid,
    grey_codes,
    halve,
    level_for,
)


def _block_peak(data: np.ndarray, fr: int, fc: int) -> np.ndarray:
    """Independent reference: the value of largest magnitude (first on ties) of each block."""
    rows, cols = -(-data.shape[0] // fr), -(-data.shape[1] // fc)
    out = np.empty((rows, cols), dtype=data.dtype)
    for i in range(rows):
        for j in range(cols):
            block = data[i * fr : (i + 1) * fr, j * fc : (j + 1) * fc]
            flat = block.ravel()
            out[i, j] = flat[np.argmax(np.abs(flat))]
    return out


def test_halve_keeps_the_larger_magnitude_with_its_sign_and_an_odd_last_line():
    data = np.array([[1.0, -3.0, 2.0], [0.5, 2.0, -4.0], [7.0, 0.0, 0.0]], np.float32)
    np.testing.assert_array_equal(halve(data, 0), [[1.0, -3.0, -4.0], [7.0, 0.0, 0.0]])
    np.testing.assert_array_equal(halve(data, 1), [[-3.0, 2.0], [2.0, -4.0], [7.0, 0.0]])


def test_every_level_is_the_signed_peak_of_its_blocks():
    data = np.random.default_rng(4).standard_normal((37, 53)).astype(np.float32)
    pyramid = DisplayPyramid(data)
    # cells are continuous so the peak is unique; halving then equals the block peak exactly
    for kr, kc in [(0, 0), (1, 0), (2, 3), (3, 1), (0, 4), (5, 5), (9, 9)]:
        fr, fc = 2 ** min(kr, pyramid.top_rows), 2 ** min(kc, pyramid.top_traces)
        np.testing.assert_array_equal(pyramid.level(kr, kc), _block_peak(data, fr, fc))


def test_a_thin_reflector_survives_zooming_out_where_a_block_mean_loses_it():
    rng = np.random.default_rng(5)
    rows = np.arange(512)[:, None]
    # one 8-row period of a reflection wavelet at rows 200..207 on noise of a tenth its amplitude
    wavelet = np.where((rows >= 200) & (rows < 208), np.sin(2 * np.pi * (rows - 200) / 8), 0)
    data = (wavelet + 0.1 * rng.standard_normal((512, 300))).astype(np.float32)
    level = DisplayPyramid(data).level(3, 2)
    assert np.all(np.abs(level[25]) > 0.9)
    others = np.delete(level, 25, axis=0)
    assert np.median(np.abs(others)) < 0.4
    # what the view drew before: the 8-row mean of the same block is near zero (grey)
    assert np.abs(data[200:208].mean(axis=0)).max() < 0.2
    spread = DisplayPyramid(data).spread(3, 2)
    assert 2.0 < spread < 6.0  # peak of 32 noise values / median noise magnitude


def test_grey_codes_are_the_views_grey_levels():
    data = 3 * np.random.default_rng(6).standard_normal((60, 70)).astype(np.float32)
    data[0, 0] = np.nan
    np.testing.assert_array_equal(grey_codes(data, (-2.0, 2.5)), grey_levels(data, (-2.0, 2.5)))


@pytest.mark.parametrize(
    ("pixel", "level"), [(0.3, 0), (1.0, 0), (1.41, 0), (1.42, 1), (5.4, 2), (6.0, 3), (1e9, 7)]
)
def test_level_for_keeps_about_one_level_point_per_pixel(pixel, level):
    assert level_for(pixel, 7) == level
