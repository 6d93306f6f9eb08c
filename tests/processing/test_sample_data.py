"""The bundled sample transect: regenerates identically, reads back, truth on the reflectors."""

from __future__ import annotations

import filecmp
import importlib.util

import numpy as np
import pytest

from alps_app.io import read_radargram
from alps_app.io.radargram import haversine_m
from alps_app.resources import sample_data_path
from alps_app.sample_truth import read_truth, read_truth_layers, sample_files
from alps_app.synthetic import peak_rows

NAMES = [f"transect_{i:03d}" for i in (1, 2, 3)]


def truth_arrays(name: str) -> tuple[np.ndarray, np.ndarray]:
    """Truth rows and two-way times ``[layer, trace]`` of one file, layers in table order."""
    ids = [layer.id for layer in read_truth_layers()]
    return read_truth(sample_data_path(f"{name}.DZT")).stacked(ids)


@pytest.fixture(scope="module")
def transect():
    return [read_radargram(sample_data_path(f"{n}.DZT")) for n in NAMES]


def test_generator_reproduces_the_committed_files(tmp_path):
    spec = importlib.util.spec_from_file_location("generate", sample_data_path("generate.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.main(["--out", str(tmp_path)]) == 0
    for name in [f"{n}{ext}" for n in NAMES for ext in (".DZT", ".DZG", "_truth.csv")]:
        assert filecmp.cmp(tmp_path / name, sample_data_path(name), shallow=False), name
    assert filecmp.cmp(tmp_path / "transect_layers.csv", sample_data_path("transect_layers.csv"))


def test_files_are_small_400mhz_2048_sample_dzt(transect):
    total = sum(p.stat().st_size for p in sample_data_path().glob("transect_*"))
    assert total < 15e6
    for rg in transect:
        assert rg.header["rh_nsamp"] == 2048 and rg.header["rh_bits"] == 16
        assert rg.n_samples == 2047 and rg.n_traces == 1000 and rg.first_sample == 1
        assert rg.frequency_mhz == 400.0
        assert rg.gps_fraction == 1.0
        assert 2000.0 < rg.length_m < 5000.0  # a few km


def test_files_are_consecutive(transect):
    for a, b in zip(transect[:-1], transect[1:]):
        gap = haversine_m(a.lat[-1], a.lon[-1], b.lat[0], b.lon[0])
        assert gap < 10.0
        assert b.trace_time[0] > a.trace_time[-1]


def test_layers_table_names_every_layer():
    layers = read_truth_layers()
    for path in sample_files():
        assert sorted(read_truth(path).layers.values(), key=lambda t: t.id) == layers
    assert [layer.id for layer in layers] == list(range(1, len(layers) + 1))
    assert len({layer.name for layer in layers}) == len(layers)
    assert 4 <= sum(layer.resolvable for layer in layers) < len(layers)


@pytest.mark.parametrize("index", [0, 1, 2])
def test_truth_sits_on_the_reflector_maxima(transect, index):
    rg = transect[index]
    rows, twtt = truth_arrays(NAMES[index])
    resolvable = np.array([layer.resolvable for layer in read_truth_layers()])
    found = peak_rows(rg.data, rows.astype(float))
    near = np.abs(found - rows) <= 1
    assert near[resolvable].mean() > 0.97
    np.testing.assert_allclose(rg.twtt_ns(rows), twtt, atol=rg.sample_interval_ns)


def test_layers_continue_across_file_boundaries():
    truths = [truth_arrays(n)[0] for n in NAMES]
    for a, b in zip(truths[:-1], truths[1:]):
        assert np.all(np.abs(b[:, 0] - a[:, -1]) <= 2)
