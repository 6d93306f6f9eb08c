"""The processing chain on the real GSSI file of the reference data (ImpDAR test file)."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.io import read_radargram
from alps_app.processing import apply_recipe, distance_normalise, load_recipe, recipe_from_dict

pytestmark = pytest.mark.shared


@pytest.fixture(scope="module")
def impdar(shared_data):
    return read_radargram(shared_data / "impdar_gssi" / "test_gssi.DZT")


def test_stationary_track_normalises_to_one_station(impdar):
    # every fix of this record is at the same place: all traces with a position form one station
    dist = impdar.distance_m()
    assert np.nanmax(dist) == 0.0
    out = distance_normalise(impdar)
    with_gps = np.isfinite(dist)
    assert out.n_traces == 1
    np.testing.assert_allclose(out.data[:, 0], impdar.data[:, with_gps].mean(axis=1), rtol=1e-5)


def test_default_band_is_refused_for_this_200_mhz_file(impdar):
    # 1.12 ns sampling: Nyquist 445 MHz, below the 550 MHz corner of the 400 MHz chain
    with pytest.raises(ALPSParameterError, match="Nyquist"):
        apply_recipe(impdar, load_recipe("default"))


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
