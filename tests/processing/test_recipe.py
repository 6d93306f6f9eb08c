"""Recipes: presets, validation, round trips, progress and cancellation."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.processing import (
    STEPS,
    ProcessingCancelled,
    apply_recipe,
    bandpass,
    crop_distance,
    crop_time,
    list_presets,
    load_recipe,
    recipe_from_dict,
    recipe_from_history,
    save_recipe,
)
from alps_app.progress import Task
from alps_app.synthetic import synthetic_firn


@pytest.fixture(scope="module")
def raw():
    rg, _ = synthetic_firn(512, 600, seed=11, layers=4, pairs=1)
    return rg


def test_default_recipe_is_the_thesis_chain():
    recipe = load_recipe("default")
    steps = [(s.name, s.params) for s in recipe.steps]
    # thesis section 2.3.2, in order
    assert steps == [
        ("distance_normalise", {"spacing_m": 5.0}),
        ("time_zero", {"offset_ns": 0.53}),
        ("bandpass", {}),  # band from the antenna: 250-550 MHz at 400 MHz
        ("background_removal", {"window": 501}),
        ("point_gain", {"n_points": 8}),
        ("envelope", {}),
        ("stack", {"factor": 7}),
    ]
    assert {"default", "none"} <= set(list_presets())


def test_default_band_follows_the_antenna(raw):
    from dataclasses import replace

    from alps_app.processing import bandpass

    def band(rg):
        p = bandpass(rg).history[-1].params
        return p["derived_low_mhz"], p["derived_high_mhz"]

    at_400 = replace(raw, frequency_mhz=400.0, sample_interval_ns=0.1)
    assert band(at_400) == (250.0, 550.0)  # the thesis band on its 400 MHz antenna
    assert band(replace(at_400, frequency_mhz=900.0)) == (562.5, 1237.5)
    # 200 MHz sampled at 1.12 ns (Nyquist 445 MHz): 125-275 MHz
    assert band(replace(raw, frequency_mhz=200.0, sample_interval_ns=1.123046875)) == (
        125.0,
        275.0,
    )
    # 900 MHz at 1 ns (Nyquist 500 MHz): the band would start above it
    with pytest.raises(ALPSParameterError, match="Nyquist"):
        bandpass(replace(raw, frequency_mhz=900.0, sample_interval_ns=1.0))


def test_none_recipe_changes_nothing(raw):
    out = apply_recipe(raw, load_recipe("none"))
    np.testing.assert_array_equal(out.data, raw.data)
    assert out.history == ()


def test_default_recipe_records_history(raw):
    out = apply_recipe(raw, load_recipe("default"))
    assert [s.name for s in out.history] == [s.name for s in load_recipe("default").steps]
    assert out.data.dtype == np.float32
    assert np.all(out.data >= 0)  # an envelope, stacked
    assert raw.history == ()  # the input is not modified


def test_unknown_step_is_named(tmp_path):
    path = tmp_path / "r.toml"
    path.write_text('[[step]]\nname = "migrate"\n')
    with pytest.raises(ALPSParameterError, match="migrate"):
        load_recipe(path)


def test_unknown_parameter_is_named(tmp_path):
    path = tmp_path / "r.toml"
    path.write_text('[[step]]\nname = "bandpass"\nlow_mhz = 200.0\nhigh_hz = 5.0\n')
    with pytest.raises(ALPSParameterError, match="high_hz"):
        load_recipe(path)


def test_bad_value_fails_naming_the_step(raw):
    recipe = recipe_from_dict({"step": [{"name": "background_removal", "window": 100}]})
    with pytest.raises(ALPSParameterError, match="background_removal.*odd"):
        apply_recipe(raw, recipe)


@pytest.mark.parametrize(
    "text", ["[[step]\nname=", "step = 3\n", "[[step]]\nlow_mhz = 3\n", "title = 'x'\n"]
)
def test_malformed_recipe_files(tmp_path, text):
    path = tmp_path / "r.toml"
    path.write_text(text)
    with pytest.raises((ALPSFormatError, ALPSParameterError), match=str(path.name)):
        load_recipe(path)


def test_missing_recipe_names_the_presets(tmp_path):
    with pytest.raises(ALPSFormatError, match="default"):
        load_recipe(tmp_path / "nothing.toml")
    with pytest.raises(ALPSFormatError, match="presets"):
        load_recipe("no-such-preset")


@pytest.mark.parametrize("suffix", [".toml", ".json"])
def test_save_and_load_round_trip(tmp_path, suffix):
    recipe = load_recipe("default")
    path = save_recipe(recipe, tmp_path / f"copy{suffix}")
    if suffix == ".json":
        assert json.loads(path.read_text())["step"][0]["name"] == "distance_normalise"
    assert load_recipe(path).steps == recipe.steps


def test_history_turns_back_into_a_recipe_that_reproduces_the_output(raw, tmp_path):
    out = apply_recipe(raw, load_recipe("default"))
    recipe = recipe_from_history(out.history)
    assert all(not k.startswith("derived_") for s in recipe.steps for k in s.params)
    again = apply_recipe(raw, load_recipe(save_recipe(recipe, tmp_path / "h.toml")))
    np.testing.assert_array_equal(again.data, out.data)


def test_progress_is_reported_per_step(raw):
    calls = []
    recipe = load_recipe("default")
    apply_recipe(raw, recipe, task=Task(lambda f, name: calls.append((f, name))))
    n = len(recipe)
    assert calls == [(i / n, s.name) for i, s in enumerate(recipe.steps)] + [(1.0, "processed")]


def test_cancel_stops_between_steps(raw):
    done = []

    def step(fraction: float, name: str) -> None:
        done.append(name)
        if len(done) == 2:
            task.cancel()

    task = Task(step)
    with pytest.raises(ProcessingCancelled, match="3/7"):
        apply_recipe(raw, load_recipe("default"), task=task)
    assert len(done) == 2


def test_steps_applied_by_hand_match_the_recipe(raw):
    recipe = recipe_from_dict({"step": [{"name": "bandpass", "low_mhz": 300.0, "high_mhz": 500.0}]})
    np.testing.assert_array_equal(apply_recipe(raw, recipe).data, bandpass(raw, 300.0, 500.0).data)


def test_crop_history_with_numpy_indices_saves_as_a_recipe(raw, tmp_path):
    out = crop_distance(crop_time(raw, start_row=np.int64(10)), end_trace=np.int32(100))
    path = save_recipe(recipe_from_history(out.history), tmp_path / "crop.toml")
    again = apply_recipe(raw, load_recipe(path))
    np.testing.assert_array_equal(again.data, raw.data[10:, :100])


@pytest.mark.parametrize("name", sorted(STEPS))
def test_every_step_is_pure_and_records_itself(raw, name):
    before = raw.data.copy()
    out = STEPS[name](raw)
    np.testing.assert_array_equal(raw.data, before)  # input untouched
    assert raw.history == ()
    assert out.history[-1].name == name and len(out.history) == 1
    assert out.data.dtype == np.float32 and out.data.ndim == 2
    assert np.isfinite(out.data).all()
    for attribute in ("lat", "lon", "trace_time"):
        assert getattr(out, attribute).shape == (out.n_traces,)


def test_a_save_that_fails_mid_write_keeps_the_previous_recipe_file(tmp_path, monkeypatch):
    path = save_recipe(load_recipe("default"), tmp_path / "mine.toml")
    before = path.read_bytes()

    def half_then_crash(self, text, *args, **kwargs):
        with open(self, "w", encoding="utf-8") as fh:
            fh.write(text[: len(text) // 2])
        raise OSError("disk full")

    monkeypatch.setattr(Path, "write_text", half_then_crash)
    with pytest.raises(OSError, match="disk full"):
        save_recipe(load_recipe("none"), path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["mine.toml"]
