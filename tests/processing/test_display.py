"""The display-only transform: the real GSSI file is readable and the data are never changed."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.io import read_radargram
from alps_app.processing.display import (
    DisplayTransform,
    contrast_label,
    direct_wave_end_rows,
    display_image,
    display_levels,
    grey_levels,
)
from alps_app.processing.surface import surface_rows

REFLECTOR_ROWS = (292, 329, 383)
"""Flat reflectors below the direct wave of test_gssi.DZT (seen in the file)."""


@pytest.fixture(scope="module")
def gssi(shared_data):
    return read_radargram(shared_data / "impdar_gssi" / "test_gssi.DZT")


def _grey_below_direct_wave(rg, transform):
    surface = surface_rows(rg)
    image = display_image(rg, transform, surface)
    grey = grey_levels(image, display_levels(image, rg, transform, surface))
    below = np.arange(rg.n_samples)[:, None] >= direct_wave_end_rows(rg, surface)[None, :]
    return grey, below


@pytest.mark.shared
def test_default_display_of_the_real_dzt_spans_many_grey_levels(gssi):
    grey, below = _grey_below_direct_wave(gssi, DisplayTransform())
    levels = len(np.unique(grey[below]))
    assert levels >= 32
    # raw counts over the amplitude span of the old contrast slider (the direct wave's) show
    # almost nothing there: the measure sees what was wrong
    old = (float(gssi.data.min()), float(gssi.data.max()))
    assert levels > 4 * len(np.unique(grey_levels(gssi.data, old)[below]))


@pytest.mark.shared
def test_flat_reflectors_of_the_real_dzt_stand_out(gssi):
    grey, _ = _grey_below_direct_wave(gssi, DisplayTransform())
    # how far each row is drawn from mid-grey, on average over the traces
    contrast = np.abs(grey.astype(float) - 127.5).mean(axis=1)
    for row in REFLECTOR_ROWS:
        peak = contrast[row - 1 : row + 2].max()
        neighbourhood = np.median(contrast[row - 15 : row + 16])
        assert peak > 1.3 * neighbourhood, row


@pytest.mark.shared
def test_display_never_changes_the_data(gssi):
    before = gssi.data.copy()
    for transform in (
        DisplayTransform(),
        DisplayTransform(background="dewow", gain="tpow"),
        DisplayTransform(background="none", gain="none", contrast="percentile", clip=99.0),
    ):
        _grey_below_direct_wave(gssi, transform)
    np.testing.assert_array_equal(gssi.data, before)


def test_dc_offset_is_removed_and_sigma_contrast_is_robust(make_radargram):
    rng = np.random.default_rng(3)
    data = 70_000.0 + rng.normal(0.0, 10.0, (400, 50))
    data[40:44] += 1e6  # a direct wave far stronger than the noise below it
    rg = make_radargram(data, dt_ns=1.0, frequency_mhz=250.0)
    transform = DisplayTransform(gain="none", clip=3.0)
    surface = surface_rows(rg)
    assert np.all(surface == 40)
    image = display_image(rg, transform, surface)
    lo, hi = display_levels(image, rg, transform, surface)
    # noise sigma 10 below the direct wave: +/- 3 sigma around 0, not the 1e6 of the wave
    assert lo == pytest.approx(-30.0, rel=0.15)
    assert hi == pytest.approx(30.0, rel=0.15)


def test_percentile_contrast_and_labels(make_radargram):
    rg = make_radargram(np.tile(np.arange(100.0)[:, None], (1, 4)), dt_ns=1.0)
    transform = DisplayTransform(background="none", gain="none", contrast="percentile", clip=90)
    image = display_image(rg, transform, np.zeros(4))
    lo, hi = display_levels(image, rg, transform, np.zeros(4))
    below = np.arange(int(direct_wave_end_rows(rg, np.zeros(1))[0]), 100)
    assert (lo, hi) == pytest.approx(tuple(np.percentile(np.repeat(below, 4), [10, 90])))
    assert contrast_label(transform) == "10-90 %"
    assert contrast_label(DisplayTransform(clip=2.5)) == "±2.5 σ"


def test_bad_display_settings_are_refused():
    with pytest.raises(ALPSParameterError, match="gain"):
        DisplayTransform(gain="loud")
    with pytest.raises(ALPSParameterError, match="percentile"):
        DisplayTransform(contrast="percentile", clip=30)
    assert DisplayTransform.from_dict(DisplayTransform(clip=4).to_dict()).clip == 4
