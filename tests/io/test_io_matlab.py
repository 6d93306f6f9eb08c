"""MATLAB radargrams (v5 and v7.3) and ALPS layer files, including the two shared examples."""

from __future__ import annotations

import h5py
import numpy as np
import pytest
import scipy.io

from alps_app.errors import ALPSFormatError
from alps_app.io.alps_layers import AlpsLayerFile, read_alps_layers, write_alps_layers
from alps_app.io.matlab import read_mat_radargram, write_mat_radargram
from alps_app.io.radargram import ProcessingStep


def test_v5_matrix_is_found_by_size_and_positions_by_name(tmp_path):
    data = np.arange(12 * 5, dtype=float).reshape(12, 5)
    lat, lon = np.linspace(70, 71, 5), np.linspace(-40, -41, 5)
    path = tmp_path / "r.mat"
    scipy.io.savemat(path, {"small": np.ones((2, 2)), "img": data, "lat": lat, "lon": lon})
    rg = read_mat_radargram(path)
    np.testing.assert_array_equal(rg.data, data)
    np.testing.assert_allclose(rg.lat, lat)
    np.testing.assert_allclose(rg.lon, lon)
    assert rg.first_sample == 0
    assert rg.sample_interval_ns == 1.0


def test_named_data_variable_wins_and_latlon_is_used(tmp_path):
    big, samp = np.zeros((50, 40)), np.ones((8, 3))
    latlon = np.column_stack([np.arange(3.0), np.arange(3.0) + 10])
    path = tmp_path / "r.mat"
    scipy.io.savemat(path, {"big": big, "samp": samp, "latlon": latlon, "range_ns": 80.0})
    rg = read_mat_radargram(path)
    assert rg.data.shape == (8, 3)
    np.testing.assert_allclose(rg.lon, [10.0, 11.0, 12.0])
    assert rg.sample_interval_ns == pytest.approx(10.0)


def test_v73_file_is_read_in_matlab_orientation(tmp_path):
    data = np.arange(6 * 4, dtype=float).reshape(6, 4)
    path = tmp_path / "r.mat"
    with h5py.File(path, "w", userblock_size=512) as f:
        # MATLAB stores column-major arrays, so HDF5 sees the transpose
        f.create_dataset("data", data=data.T).attrs["MATLAB_class"] = np.bytes_("double")
        f.create_dataset("latlon", data=np.ones((4, 2)).T).attrs["MATLAB_class"] = b"double"
    rg = read_mat_radargram(path)
    np.testing.assert_array_equal(rg.data, data)
    assert rg.has_gps


def test_write_read_round_trip(tmp_path, radargram):
    rg = radargram.with_step("gain", params={"kind": "agc", "window": 25})
    path = tmp_path / "r.mat"
    write_mat_radargram(path, rg)
    back = read_mat_radargram(path)
    np.testing.assert_array_equal(back.data, rg.data)
    np.testing.assert_allclose(back.lat, rg.lat)
    np.testing.assert_allclose(back.elevation, rg.elevation)
    assert back.first_sample == rg.first_sample
    assert back.sample_interval_ns == pytest.approx(rg.sample_interval_ns)
    assert back.history == (ProcessingStep("gain", {"kind": "agc", "window": 25}),)
    assert "data" in scipy.io.whosmat(path)[0]


@pytest.mark.parametrize(
    "variables",
    [
        {"x": np.arange(5.0)},
        {"data": np.ones((4, 3)), "latlon": np.ones((2, 2))},
        {"final_layers": np.ones((2, 8)), "vsp_p": np.ones((3, 2)), "co_p": np.ones((3, 2))},
    ],
)
def test_unusable_mat_content(tmp_path, variables):
    path = tmp_path / "r.mat"
    scipy.io.savemat(path, variables)
    with pytest.raises(ALPSFormatError):
        read_mat_radargram(path)


# --- ALPS layer files ---------------------------------------------------------------------
@pytest.mark.shared
@pytest.mark.parametrize(("n", "n_traces"), [(1, 377), (2, 435)])
def test_shared_layer_files_import_exactly_and_round_trip(shared_data, tmp_path, n, n_traces):
    path = shared_data / "greentracs_examples" / f"GPR_Example_{n}_layers.mat"
    direct = scipy.io.loadmat(path)
    layers = read_alps_layers(path)
    assert layers.final_layers.shape == (9, n_traces)
    np.testing.assert_array_equal(layers.final_layers, direct["final_layers"])
    np.testing.assert_array_equal(layers.vsp_p, direct["vsp_p"])
    np.testing.assert_array_equal(layers.co_p, direct["co_p"])
    np.testing.assert_array_equal(layers.latlon, direct["latlon"])
    assert layers.filename_radargram.endswith(f"GPR_Example_{n}.DZT")
    out = tmp_path / "copy_layers.mat"
    write_alps_layers(out, layers)
    again = read_alps_layers(out)
    for name in ("final_layers", "latlon", "vsp_p", "co_p"):
        np.testing.assert_array_equal(getattr(again, name), getattr(layers, name))
    assert again.filename_radargram == layers.filename_radargram
    # same MATLAB classes as the original ALPS file
    assert dict((k, c) for k, _, c in scipy.io.whosmat(out)) == {
        k: c for k, _, c in scipy.io.whosmat(path)
    }


def test_layer_file_shape_checks(tmp_path):
    good = AlpsLayerFile(
        final_layers=np.array([[1, 2, 0]]),
        latlon=np.zeros((3, 2)),
        vsp_p=np.array([[200], [20], [4]]),
        co_p=np.array([[1.0], [0.0], [0.0]]),
        filename_radargram="x.DZT",
    )
    path = tmp_path / "a_layers.mat"
    write_alps_layers(path, good)
    assert read_alps_layers(path).final_layers.tolist() == [[1, 2, 0]]
    scipy.io.savemat(
        path, {"final_layers": np.ones((2, 3)), "vsp_p": np.ones((3, 1)), "co_p": np.ones((3, 2))}
    )
    with pytest.raises(ALPSFormatError, match="vsp_p"):
        read_alps_layers(path)
    scipy.io.savemat(
        path,
        {"final_layers": np.full((1, 3), 1.5), "vsp_p": np.ones((3, 1)), "co_p": np.ones((3, 1))},
    )
    with pytest.raises(ALPSFormatError, match="integers"):
        read_alps_layers(path)
