"""GeoPackage and Shapefile exports read back with pyogrio and compared to the CSV."""

from __future__ import annotations

import csv

import numpy as np
import pyogrio
import pytest
import shapely
from pyogrio.raw import read

from alps_app.cli import main
from alps_app.depth import ConstantPermittivity
from alps_app.io.radargram import Radargram
from alps_app.picking.export import export_layers
from alps_app.picking.gis_export import shapefile_paths
from alps_app.picking.layers import Layer, LayerSet
from alps_app.picking.session import save_session

N_TRACES = 12


def make_layerset(lat0=72.0, source="line1.DZT") -> LayerSet:
    lat = lat0 + 0.001 * np.arange(N_TRACES)
    lat[4] = np.nan  # a GPS gap
    rng = np.random.default_rng(3)
    rg = Radargram(
        rng.normal(size=(100, N_TRACES)),
        sample_interval_ns=0.25,
        time_zero_sample=10,
        lat=lat,
        lon=np.full(N_TRACES, -38.0),
        elevation=np.full(N_TRACES, 3200.0),
        sources=(source,),
    )
    ls = LayerSet(radargram=rg, depth_model=ConstantPermittivity(3.0))
    picks = np.arange(N_TRACES) + 40
    picks[2] = -1
    low = np.zeros(N_TRACES, bool)
    low[7] = True
    ls.insert(Layer(id=1, picks=picks, low_confidence=low, name="L, one", N=100))
    ls.insert(Layer(id=5, picks=np.full(N_TRACES, 70), name="deep", colour=(0.0, 0.0, 1.0)))
    return ls


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def read_layer(path, layer):
    meta, _, wkb, values = read(path, layer=layer)
    fields = dict(zip(meta["fields"], values))
    return meta, shapely.from_wkb(wkb), fields


@pytest.mark.parametrize("crs", [None, "auto", "EPSG:32624"])
def test_geopackage_matches_the_csv(tmp_path, crs):
    ls = make_layerset()
    rows = read_csv(export_layers(tmp_path / "layers.csv", ls, crs))
    gpkg = export_layers(tmp_path / "layers.gpkg", ls, crs)
    assert pyogrio.list_layers(gpkg).tolist() == [["picks", "Point"], ["isochrones", "LineString"]]
    meta, points, f = read_layer(gpkg, "picks")
    assert meta["crs"] == {None: "EPSG:4326", "auto": "EPSG:3413"}.get(crs, crs)
    assert list(meta["fields"]) == [
        "file", "layer", "name", "trace", "sample", "twtt_ns", "depth_m", "distance_m",
        "elevation_m", "amplitude", "low_confidence",
    ]  # fmt: skip
    assert len(points) == len(rows) == 2 * N_TRACES - 1
    for i, row in enumerate(rows):
        assert f["name"][i] == row["name"] and f["file"][i] == "line1.DZT"
        assert int(f["trace"][i]) == int(row["trace"]) and int(f["sample"][i]) == int(row["sample"])
        for key in ("twtt_ns", "depth_m"):
            assert f[key][i] == pytest.approx(float(row[key]), rel=1e-12)
        if row["lat"] == "":  # the GPS gap: a pick without geometry
            assert points[i] is None
            continue
        x, y = shapely.get_coordinates(points[i])[0]
        if crs is None:
            assert (x, y) == (pytest.approx(float(row["lon"])), pytest.approx(float(row["lat"])))
        else:
            assert (x, y) == (pytest.approx(float(row["x_m"])), pytest.approx(float(row["y_m"])))
        assert f["distance_m"][i] == pytest.approx(float(row["distance_m"]))
    # the amplitude is the picked sample of the radargram, the flag the tracer's
    trace, sample = f["trace"].astype(int), f["sample"].astype(int)
    np.testing.assert_allclose(f["amplitude"], ls.radargram.data[sample, trace], rtol=1e-6)
    assert f["low_confidence"].astype(bool).tolist() == [
        r["layer"] == "1" and r["trace"] == "7" for r in rows
    ]
    meta, lines, g = read_layer(gpkg, "isochrones")
    assert list(g["name"]) == ["L, one", "deep"] and list(g["N"]) == [100, 200]
    assert list(g["colour"]) == ["#0072bd", "#0000ff"] and list(g["mode"]) == ["global", "global"]
    for j, layer_id in enumerate(("1", "5")):
        depths = [float(r["depth_m"]) for r in rows if r["layer"] == layer_id]
        assert g["mean_depth_m"][j] == pytest.approx(np.mean(depths))
        assert g["min_depth_m"][j] == pytest.approx(min(depths))
        assert g["max_depth_m"][j] == pytest.approx(max(depths))
        n_positioned = sum(1 for r in rows if r["layer"] == layer_id and r["lat"])
        assert shapely.get_num_coordinates(lines[j]) == n_positioned


def test_shapefile_pair_with_short_field_names(tmp_path):
    ls = make_layerset()
    rows = read_csv(export_layers(tmp_path / "layers.csv", ls, "EPSG:3413"))
    written = export_layers(tmp_path / "layers.shp", ls, "EPSG:3413")
    picks_path, lines_path = shapefile_paths(tmp_path / "layers.shp")
    assert written == picks_path and lines_path.is_file()
    assert not list(tmp_path.glob(".layers.shp*"))  # no temporary folder left
    meta, points, f = read_layer(picks_path, None)
    assert meta["crs"] == "EPSG:3413" and meta["geometry_type"] == "Point"
    assert {"elev_m", "low_conf", "depth_m", "twtt_ns"} <= set(meta["fields"])
    np.testing.assert_allclose(f["depth_m"], [float(r["depth_m"]) for r in rows])
    xy = shapely.get_coordinates(points[[i for i, r in enumerate(rows) if r["lat"]]])
    np.testing.assert_allclose(xy[:, 0], [float(r["x_m"]) for r in rows if r["x_m"]])
    meta, lines, _ = read_layer(lines_path, None)
    assert meta["geometry_type"] == "LineString" and len(lines) == 2


def test_transect_export_of_a_session_folder(tmp_path):
    folder = tmp_path / "sessions"
    save_session(folder / "a_session.h5", make_layerset(72.0, "a.DZT"))
    save_session(folder / "b_session.h5", make_layerset(72.02, "b.DZT"))
    out = tmp_path / "transect.gpkg"
    assert main(["export", str(folder), "--out", str(out), "--crs", "auto",
                 "--depth-model", "2.0"]) == 0  # fmt: skip
    meta, points, f = read_layer(out, "picks")
    assert meta["crs"] == "EPSG:3413"
    assert sorted(set(f["file"])) == ["a.DZT", "b.DZT"] and len(points) == 2 * (2 * N_TRACES - 1)
    # --depth-model 2.0 replaced the sessions' permittivity 3: depth = twtt c / (2 sqrt 2)
    np.testing.assert_allclose(f["depth_m"], f["twtt_ns"] * 0.299792458 / (2 * np.sqrt(2.0)))
    _, lines, g = read_layer(out, "isochrones")
    assert list(g["file"]) == ["a.DZT", "a.DZT", "b.DZT", "b.DZT"]
    # b lies 0.02 degrees north of a
    assert shapely.get_coordinates(lines[2])[0, 1] > shapely.get_coordinates(lines[0])[-1, 1]


def test_several_sessions_need_a_gis_output(tmp_path, capsys):
    save_session(tmp_path / "a.h5", make_layerset())
    save_session(tmp_path / "b.h5", make_layerset())
    assert main(["export", str(tmp_path / "a.h5"), str(tmp_path / "b.h5"),
                 "--out", str(tmp_path / "x.csv")]) == 1  # fmt: skip
    assert ".gpkg" in capsys.readouterr().err


def test_map_of_a_geopackage(tmp_path, capsys):
    import matplotlib.image

    gpkg = export_layers(tmp_path / "layers.gpkg", make_layerset(), "auto")
    png = tmp_path / "map.png"
    assert main(["map", str(gpkg), "--out", str(png), "--layer", "deep"]) == 0
    image = matplotlib.image.imread(png)
    assert np.ptp(image[..., :3]) > 0.5
    assert main(["map", str(gpkg), "--out", str(png), "--layer", "nope"]) == 1
    assert "no layer 'nope'" in capsys.readouterr().err
