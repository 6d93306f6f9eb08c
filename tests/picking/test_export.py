"""Geolocated outputs opened with standard readers, and ALPS layer files round-tripping."""

from __future__ import annotations

import csv
import io
import json
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
import scipy.io

from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.radargram import SPEED_OF_LIGHT_M_PER_NS, Radargram
from alps_app.picking.export import (
    CSV_COLUMNS,
    export_layers,
    kml_colour,
    layer_table,
    read_alps_mat,
    write_alps_mat,
    write_csv,
    write_geojson,
    write_kml,
)
from alps_app.picking.layers import Layer, LayerSet

N_TRACES = 12
KML = "{http://www.opengis.net/kml/2.2}"


@pytest.fixture
def layerset() -> LayerSet:
    lat = 72.0 + 0.001 * np.arange(N_TRACES)
    lon = np.full(N_TRACES, -38.0)
    lat[4] = np.nan  # a GPS gap
    rg = Radargram(
        np.zeros((100, N_TRACES)),
        sample_interval_ns=0.25,
        time_zero_sample=10,
        permittivity=2.25,
        lat=lat,
        lon=lon,
        elevation=np.full(N_TRACES, 3200.0),
        sources=("line1.DZT",),
    )
    ls = LayerSet(radargram=rg)
    picks = np.arange(N_TRACES) + 40
    picks[2] = -1
    ls.insert(Layer(id=1, picks=picks, name="L, one", colour=(1.0, 0.5, 0.0), N=100))
    ls.insert(Layer(id=5, picks=np.full(N_TRACES, 70), name="deep", colour=(0.0, 0.0, 1.0)))
    return ls


def test_csv_columns_and_values(tmp_path, layerset):
    path = write_csv(tmp_path / "layers.csv", layerset)
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader)
        rows = list(reader)
    assert tuple(header) == CSV_COLUMNS
    assert len(rows) == (N_TRACES - 1) + N_TRACES  # traces without a pick are left out
    first = dict(zip(header, rows[0]))
    assert first["layer"] == "1" and first["name"] == "L, one" and first["trace"] == "0"
    assert int(first["sample"]) == 40
    assert float(first["twtt_ns"]) == pytest.approx((40 - 10) * 0.25)
    v = SPEED_OF_LIGHT_M_PER_NS / 1.5
    assert float(first["depth_m"]) == pytest.approx(7.5 * v / 2)
    assert float(first["lat"]) == 72.0 and float(first["lon"]) == -38.0
    assert float(first["elevation_m"]) == 3200.0 and float(first["distance_m"]) == 0.0
    gap = [dict(zip(header, r)) for r in rows if r[0] == "1" and r[2] == "4"][0]
    assert gap["lat"] == "" and gap["distance_m"] == ""  # unknown values are empty cells
    assert "2" not in {r[2] for r in rows if r[0] == "1"}


def test_csv_without_geolocation_has_empty_cells(tmp_path):
    ls = LayerSet(radargram=Radargram(np.zeros((50, 4)), sample_interval_ns=0.1))
    ls.insert(Layer(id=1, picks=[1, 2, 3, 4]))
    with open(write_csv(tmp_path / "a.csv", ls), newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert all(r["lat"] == r["lon"] == r["distance_m"] == r["elevation_m"] == "" for r in rows)
    assert float(rows[1]["twtt_ns"]) == pytest.approx(0.2)


def test_geojson_linestrings_in_lon_lat_order(tmp_path, layerset):
    doc = json.loads(write_geojson(tmp_path / "l.geojson", layerset).read_text())
    assert doc["type"] == "FeatureCollection" and len(doc["features"]) == 2
    feature = doc["features"][0]
    assert feature["geometry"]["type"] == "LineString"
    coords = np.array(feature["geometry"]["coordinates"])
    assert len(coords) == N_TRACES - 2  # no pick at trace 2, no position at trace 4
    assert np.all(coords[:, 0] == -38.0) and np.all(coords[:, 1] >= 72.0)
    props = feature["properties"]
    summary = {k: props.pop(k) for k in ("mean_depth_m", "min_depth_m", "max_depth_m")}
    per_vertex = {k: props.pop(k) for k in ("trace", "twtt_ns", "depth_m")}
    assert props == {
        "id": 1, "name": "L, one", "colour": "#ff8000", "N": 100, "H": 20, "P": 4,
        "mode": "global", "n_picks": N_TRACES - 1,
    }  # fmt: skip
    # per vertex: trace, twtt = (row - 10) * 0.25 ns, depth = twtt c / (2 * 1.5)
    traces = np.array([0, 1, 3, *range(5, N_TRACES)])
    assert per_vertex["trace"] == traces.tolist()
    twtt = (traces + 40 - 10) * 0.25
    np.testing.assert_allclose(per_vertex["twtt_ns"], twtt)
    np.testing.assert_allclose(per_vertex["depth_m"], twtt * SPEED_OF_LIGHT_M_PER_NS / 3.0)
    # the summary is over every pick, including the one without a position (trace 4)
    all_depths = (np.array([0, 1, *range(3, N_TRACES)]) + 30) * 0.25 * SPEED_OF_LIGHT_M_PER_NS / 3
    assert summary["min_depth_m"] == pytest.approx(all_depths.min())
    assert summary["max_depth_m"] == pytest.approx(all_depths.max())
    assert summary["mean_depth_m"] == pytest.approx(all_depths.mean())


def test_geojson_layer_without_positions_has_null_geometry(tmp_path):
    ls = LayerSet(radargram=Radargram(np.zeros((50, 4)), sample_interval_ns=0.1))
    ls.insert(Layer(id=1, picks=[1, 2, 3, 4]))
    doc = json.loads(write_geojson(tmp_path / "l.json", ls).read_text())
    assert doc["features"][0]["geometry"] is None


def test_kml_placemarks_and_colours(tmp_path, layerset):
    root = ET.parse(write_kml(tmp_path / "l.kml", layerset)).getroot()
    folders = root.findall(f".//{KML}Folder")
    assert [f.find(f"{KML}name").text for f in folders] == ["L, one", "deep"]
    # KML colours are aabbggrr: orange (r=255, g=128, b=0) -> ff0080ff
    assert folders[0].find(f".//{KML}LineStyle/{KML}color").text == "ff0080ff"
    assert folders[1].find(f".//{KML}LineStyle/{KML}color").text == "ffff0000"
    line = folders[1].find(f".//{KML}LineString")
    # clamped to the ground: no GPS altitude, so the layer does not float at 3200 m
    assert line.find(f"{KML}altitudeMode").text == "clampToGround"
    coords = line.find(f"{KML}coordinates").text.split()
    assert coords[0] == "-38.0,72.0" and len(coords) == N_TRACES - 1
    # one point placemark per positioned pick, with its twtt and depth
    points = [m for m in folders[1].findall(f"{KML}Placemark") if m.find(f"{KML}Point")]
    assert len(points) == N_TRACES - 1
    data = {d.get("name"): d.find(f"{KML}value").text for d in points[0].iter(f"{KML}Data")}
    assert int(data["trace"]) == 0
    assert float(data["twtt_ns"]) == pytest.approx((70 - 10) * 0.25)
    assert float(data["depth_m"]) == pytest.approx(15.0 * SPEED_OF_LIGHT_M_PER_NS / 3.0)
    assert points[0].find(f".//{KML}altitudeMode").text == "clampToGround"


def test_kml_colour_of_matlab_blue():
    assert kml_colour((0.0, 0.447, 0.741)) == "ffbd7200"


def test_export_dispatch_and_unknown_suffix(tmp_path, layerset):
    assert export_layers(tmp_path / "x.KML", layerset).is_file()
    with pytest.raises(ALPSParameterError):
        export_layers(tmp_path / "x.txt", layerset)


def test_failed_write_leaves_previous_file(tmp_path, layerset, monkeypatch):
    path = write_csv(tmp_path / "keep.csv", layerset)
    before = path.read_bytes()
    monkeypatch.setattr("alps_app.picking.export.layer_table", lambda *a: 1 / 0)
    with pytest.raises(ZeroDivisionError):
        write_csv(path, layerset)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.csv"]  # no temporary left


@pytest.mark.shared
@pytest.mark.parametrize(("number", "n_traces"), [(1, 377), (2, 435)])
def test_alps_examples_round_trip(tmp_path, shared_data, number, n_traces):
    source = shared_data / "greentracs_examples" / f"GPR_Example_{number}_layers.mat"
    original = scipy.io.loadmat(source)
    ls = read_alps_mat(source)
    assert len(ls) == 9 and ls.n_traces == n_traces
    assert [layer.N for layer in ls] == original["vsp_p"][0].tolist()
    out = write_alps_mat(tmp_path / f"GPR_Example_{number}_layers.mat", ls)
    again = scipy.io.loadmat(out)
    for name in ("final_layers", "latlon", "vsp_p", "co_p"):
        np.testing.assert_array_equal(again[name], original[name], err_msg=name)
    assert again["filename_radargram"][0] == original["filename_radargram"][0]
    assert read_alps_mat(out).snapshot() == ls.snapshot()


@pytest.mark.shared
def test_alps_example_rows_follow_radargram_convention(shared_data):
    source = shared_data / "greentracs_examples" / "GPR_Example_1_layers.mat"
    final = scipy.io.loadmat(source)["final_layers"].astype(np.int64)
    rg = Radargram(np.zeros((2048, 377)), sample_interval_ns=0.2, first_sample=1)
    ls = read_alps_mat(source, rg)
    np.testing.assert_array_equal(ls[1].picks, rg.row_from_alps_index(final[0]))
    ls0 = read_alps_mat(source, first_sample=0)
    np.testing.assert_array_equal(ls0[1].picks, final[0] - 1)


def test_alps_mat_gaps_round_trip(tmp_path, layerset):
    out = write_alps_mat(tmp_path / "x_layers.mat", layerset)
    m = scipy.io.loadmat(out)
    assert m["final_layers"].shape == (2, N_TRACES) and m["final_layers"][0, 2] == 0
    assert m["final_layers"][1, 0] == 70 + 1  # first_sample 0: 1-based index of the row
    np.testing.assert_allclose(m["co_p"][:, 0], [1.0, 0.5, 0.0])
    back = read_alps_mat(out, first_sample=0)
    np.testing.assert_array_equal(back[1].picks, layerset[1].picks)


def test_failed_mat_export_leaves_previous_file(tmp_path, layerset, monkeypatch):
    path = write_alps_mat(tmp_path / "keep_layers.mat", layerset)
    before = path.read_bytes()

    def crash(tmp, variables, **kwargs):
        Path(tmp).write_bytes(b"MATLAB 5.0 half a file")
        raise OSError("disk full")

    monkeypatch.setattr("scipy.io.savemat", crash)
    with pytest.raises(OSError, match="disk full"):
        write_alps_mat(path, layerset)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep_layers.mat"]


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"vsp_p": [[201], [20], [4]]}, "N must be a positive even"),
        ({"n_samples": 10}, "3 traces, the layers 2"),
    ],
)
def test_unusable_alps_layer_file_is_a_format_error_naming_it(tmp_path, change, match):
    variables = {
        "final_layers": np.array([[12.0, 13.0]]),
        "latlon": np.full((2, 2), np.nan),
        "vsp_p": np.array(change.get("vsp_p", [[200], [20], [4]]), float),
        "co_p": np.array([[0.0], [0.5], [1.0]]),
        "filename_radargram": "GPR.DZT",
    }
    path = tmp_path / "odd_layers.mat"
    scipy.io.savemat(path, variables)
    radargram = None
    if "n_samples" in change:  # a radargram with another trace count than the layers
        radargram = Radargram(np.zeros((change["n_samples"], 3)), sample_interval_ns=1.0)
    with pytest.raises(ALPSFormatError, match=match) as info:
        read_alps_mat(path, radargram)
    assert info.value.path == str(path)


def test_csv_is_what_the_csv_module_writes_cell_by_cell(tmp_path, layerset):
    """The column-wise writer gives the bytes of a plain csv.writer over the table, with floats
    in full precision and unknown values empty (names that need quoting included)."""
    layerset.insert(Layer(id=7, picks=np.full(N_TRACES, 55), name='say "hi"\nthere'))
    layerset.insert(Layer(id=8, picks=np.full(N_TRACES, -1), name="empty"))
    path = write_csv(tmp_path / "layers.csv", layerset)

    def cell(v):
        if isinstance(v, float | np.floating):
            return repr(float(v)) if np.isfinite(v) else ""
        return str(v)

    expected = io.StringIO(newline="")
    out = csv.writer(expected)
    out.writerow(CSV_COLUMNS)
    for layer in layerset:
        table = layer_table(layer, layerset)
        for i in range(table["trace"].size):
            out.writerow([cell(table[c][i]) for c in CSV_COLUMNS])
    assert path.read_bytes() == expected.getvalue().encode()
    with open(path, newline="") as fh:
        names = {r["name"] for r in csv.DictReader(fh)}
    assert names == {"L, one", "deep", 'say "hi"\nthere'}
