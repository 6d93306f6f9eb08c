"""The GreenTrACS layer files of the original ALPS release through the GIS exports, the map and
the crossover table (skipped without ../shared)."""

from __future__ import annotations

import csv

import matplotlib.image
import numpy as np
import pytest
import shapely
from pyogrio.raw import read

from alps_app.cli import main
from alps_app.depth import DensityDepthModel
from alps_app.depth.density import HerronLangwayDensity
from alps_app.picking.export import read_alps_mat
from alps_app.picking.session import save_session

# thesis section 2.3.1: the 400 MHz GreenTrACS records have 4096 samples over 800 ns
SAMPLE_INTERVAL_NS = 800 / 4096


@pytest.fixture(scope="module")
def greentracs_sessions(shared_data, tmp_path_factory):
    folder = tmp_path_factory.mktemp("greentracs")
    model = DensityDepthModel(HerronLangwayDensity(330.0, 244.0, 0.35))
    for i in (1, 2):
        ls = read_alps_mat(shared_data / "greentracs_examples" / f"GPR_Example_{i}_layers.mat")
        ls.ref.sample_interval_ns = SAMPLE_INTERVAL_NS
        ls.ref.source = f"GPR_Example_{i}.DZT"
        ls.chosen_depth_model = model
        save_session(folder / f"GPR_Example_{i}_session.h5", ls)
    return folder


def test_transect_geopackage_matches_the_csv(greentracs_sessions, tmp_path):
    gpkg = tmp_path / "greentracs.gpkg"
    assert main(["export", str(greentracs_sessions), "--out", str(gpkg), "--crs", "auto"]) == 0
    meta, _, wkb, values = read(gpkg, layer="picks")
    f = dict(zip(meta["fields"], values))
    assert meta["crs"] == "EPSG:3413"  # central Greenland, north of 60 N
    for i, n_traces in ((1, 377), (2, 435)):
        out = tmp_path / f"ex{i}.csv"
        session = greentracs_sessions / f"GPR_Example_{i}_session.h5"
        assert main(["export", str(session), "--out", str(out), "--crs", "EPSG:3413"]) == 0
        with open(out, newline="") as fh:
            rows = list(csv.DictReader(fh))
        mine = f["file"] == f"GPR_Example_{i}.DZT"
        assert mine.sum() == len(rows) and {r["trace"] for r in rows} <= set(
            map(str, range(n_traces))
        )
        np.testing.assert_allclose(f["depth_m"][mine], [float(r["depth_m"]) for r in rows])
        xy = shapely.get_coordinates(shapely.from_wkb(wkb[mine]))
        np.testing.assert_allclose(xy[:, 0], [float(r["x_m"]) for r in rows])
        np.testing.assert_allclose(xy[:, 1], [float(r["y_m"]) for r in rows])
    # nine layers per file, the deepest (Layer 9, rows about 1400) some 30 m down
    _, _, _, lines = read(gpkg, layer="isochrones")
    assert len(lines[0]) == 18
    deep = f["name"] == "Layer 9"
    assert 25 < np.nanmean(f["depth_m"][deep]) < 35
    png = tmp_path / "map.png"
    assert main(["map", str(gpkg), "--out", str(png)]) == 0
    image = matplotlib.image.imread(png)
    assert image.shape[0] > 500 and np.ptp(image[..., :3]) > 0.5  # drawn, not blank


def test_consecutive_files_meet_with_continuous_layers(greentracs_sessions, tmp_path):
    out = tmp_path / "crossovers.csv"
    assert main(["crossovers", str(greentracs_sessions), "--out", str(out)]) == 0
    with open(out, newline="") as fh:
        assert list(csv.DictReader(fh)) == []  # about 16 m apart: no crossing within 10 m
    assert main(["crossovers", str(greentracs_sessions), "--out", str(out),
                 "--max-distance", "50"]) == 0  # fmt: skip
    with open(out, newline="") as fh:
        rows = list(csv.DictReader(fh))
    # the end of file 1 meets the start of file 2; the layers were propagated across it
    assert {(r["trace_a"], r["trace_b"]) for r in rows} == {("376", "0")}
    assert [r["name"] for r in rows] == [f"Layer {k}" for k in range(1, 10)]
    assert max(abs(float(r["misfit_m"])) for r in rows) < 0.1
