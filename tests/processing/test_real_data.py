"""The processing chain on the real GSSI file of the reference data (ImpDAR test file)."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.io import read_radargram
from alps_app.processing import apply_recipe, distance_normalise, load_recipe, recipe_from_dict
from alps_app.processing._validate import StepNotApplicable
from alps_app.processing.recipe import SKIPPED_KEY
from alps_app.processing.summary import describe_change

pytestmark = pytest.mark.shared


@pytest.fixture(scope="module")
def impdar(shared_data):
    return read_radargram(shared_data / "impdar_gssi" / "test_gssi.DZT")


def test_stationary_track_is_not_distance_normalised(impdar):
    # every fix of this record is at the same place: there is no track to space traces along
    assert np.nanmax(impdar.distance_m()) == 0.0
    with pytest.raises(StepNotApplicable, match="stationary"):
        distance_normalise(impdar)


def test_default_recipe_fits_this_200_mhz_file(impdar):
    out = apply_recipe(impdar, load_recipe("default"))
    band = next(s for s in out.history if s.name == "bandpass").params
    # 0.625-1.375 x 200 MHz, below the 445 MHz Nyquist frequency of 1.12 ns sampling
    assert (band["derived_low_mhz"], band["derived_high_mhz"]) == (125.0, 275.0)
    skipped = next(s for s in out.history if s.name == "distance_normalise").params
    assert "stationary" in skipped[SKIPPED_KEY]
    assert out.n_traces == -(-impdar.n_traces // 7)  # only the stacking changed the traces
    text = describe_change(impdar, out)
    assert text.startswith(f"{impdar.n_traces} traces -> {out.n_traces} traces")
    assert "skipped distance_normalise" in text


def test_a_band_that_does_not_fit_names_step_antenna_and_nyquist(impdar):
    recipe = recipe_from_dict({"step": [{"name": "bandpass", "low_mhz": 250, "high_mhz": 550}]})
    with pytest.raises(ALPSParameterError) as info:
        apply_recipe(impdar, recipe)
    message = str(info.value)
    assert "bandpass" in message and "200 MHz" in message and "Nyquist frequency 445" in message


def test_a_200_mhz_chain_runs_on_real_data(impdar):
    recipe = recipe_from_dict(
        {
            "step": [
                {"name": "time_zero"},
                {"name": "dewow", "window_ns": 10.0},
                {"name": "bandpass", "low_mhz": 100.0, "high_mhz": 300.0},
                {"name": "background_removal", "window": 101},
                {"name": "agc", "window_ns": 50.0},
                {"name": "envelope"},
                {"name": "stack", "factor": 5},
            ]
        }
    )
    out = apply_recipe(impdar, recipe)
    assert out.n_traces == -(-impdar.n_traces // 5)
    assert out.first_sample == impdar.first_sample + (impdar.n_samples - out.n_samples)
    assert np.isfinite(out.data).all() and out.data.dtype == np.float32
    assert [s.name for s in out.history] == [s.name for s in recipe.steps]
