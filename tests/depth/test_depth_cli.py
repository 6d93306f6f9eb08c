"""``--depth-model`` and ``--crs`` of ``alps-cli trace``, ``propagate`` and ``export``."""

from __future__ import annotations

import csv

import numpy as np
import pytest
from pyogrio.raw import read

from alps_app.cli import main
from alps_app.picking.session import load_session
from alps_app.resources import sample_data_path

C = 0.299792458


@pytest.fixture(scope="module")
def sample_files():
    paths = sorted(sample_data_path().glob("transect_*.DZT"))
    if len(paths) < 3:
        pytest.skip("the sample transect is not bundled")
    return paths


@pytest.fixture(scope="module")
def core(tmp_path_factory):
    path = tmp_path_factory.mktemp("core") / "core.csv"
    path.write_text("depth_m,density_kg_m3\n0,350\n4,350\n4,500\n30,500\n")
    return path


def rows_of(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def trace(sample, out, *extra):
    return main(["trace", str(sample), "--seed", "0:209", "--N", "100", "--H", "10",
                 "--out", str(out), *extra])  # fmt: skip


def two_layer_depth(t):
    """Depth (m) by hand through 350 kg/m^3 to 4 m, 500 below (Kovacs)."""
    n1, n2 = 1 + 0.845 * 0.35, 1 + 0.845 * 0.5
    t1 = 2 * 4 * n1 / C
    return np.where(t <= t1, t * C / (2 * n1), 4 + (t - t1) * C / (2 * n2))


def test_trace_with_a_density_profile_and_auto_crs(tmp_path, sample_files, core, capsys):
    out = tmp_path / "layers.csv"
    assert trace(sample_files[0], out, "--depth-model", str(core), "--crs", "auto") == 0
    assert "measured density profile" in capsys.readouterr().out
    rows = rows_of(out)
    assert list(rows[0])[-2:] == ["x_m", "y_m"]
    t = np.array([float(r["twtt_ns"]) for r in rows])
    np.testing.assert_allclose([float(r["depth_m"]) for r in rows], two_layer_depth(t), atol=1e-9)
    x = np.array([float(r["x_m"]) for r in rows])
    y = np.array([float(r["y_m"]) for r in rows])
    # projected steps agree with the geodesic distance up to the scale of the polar
    # stereographic projection (true at 70 N, a few percent off elsewhere in Greenland)
    step = np.hypot(np.diff(x), np.diff(y)).sum()
    dist = float(rows[-1]["distance_m"]) - float(rows[0]["distance_m"])
    assert step == pytest.approx(dist, rel=3e-2)


def test_depth_model_is_kept_in_the_session_and_propagated(tmp_path, sample_files, core):
    first = tmp_path / "first.h5"
    assert trace(sample_files[0], first, "--depth-model", str(core)) == 0
    assert "measured" in load_session(first).depth_model.description
    out_dir, gis = tmp_path / "next", tmp_path / "transect.gpkg"
    assert main(["propagate", str(first), *map(str, sample_files[1:]), "--out-dir",
                 str(out_dir), "--gis", str(gis), "--crs", "EPSG:3413"]) == 0  # fmt: skip
    sessions = sorted(out_dir.glob("*_layers.h5"))
    assert len(sessions) == len(sample_files) - 1
    for session in sessions:
        assert "measured" in load_session(session).depth_model.description
    meta, _, _, values = read(gis, layer="picks")
    f = dict(zip(meta["fields"], values))
    assert meta["crs"] == "EPSG:3413" and len(set(f["file"])) == 3
    np.testing.assert_allclose(f["depth_m"], two_layer_depth(f["twtt_ns"]), atol=1e-9)
    # export can replace the model; a number is a constant permittivity
    csv_out = tmp_path / "eps.csv"
    assert main(["export", str(first), "--out", str(csv_out), "--depth-model", "3.15"]) == 0
    rows = rows_of(csv_out)
    t = np.array([float(r["twtt_ns"]) for r in rows])
    np.testing.assert_allclose([float(r["depth_m"]) for r in rows], t * C / (2 * np.sqrt(3.15)))


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--crs", "EPSG:999999"], "unknown CRS 'EPSG:999999'"),
        (["--depth-model", "nonsense"], "--depth-model takes"),
    ],
)
def test_bad_options_are_one_line_errors(tmp_path, sample_files, capsys, extra, message):
    assert trace(sample_files[0], tmp_path / "l.csv", *extra) == 1
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_bad_density_file_names_file_and_line(tmp_path, sample_files, capsys):
    bad = tmp_path / "pit.csv"
    bad.write_text("depth_m,density_kg_m3\n0,300\n0.5,980\n")
    assert trace(sample_files[0], tmp_path / "l.csv", "--depth-model", str(bad)) == 1
    err = capsys.readouterr().err
    assert f"{bad}: line 3: density 980 kg/m^3 outside 50-917" in err
