"""``alps-cli trace / propagate / export / demo`` end to end on the bundled sample transect."""

from __future__ import annotations

import csv
import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import scipy.io

from alps_app.cli import main
from alps_app.io import read_radargram
from alps_app.picking.session import load_session
from alps_app.picking.tracer import trace_layers
from alps_app.resources import sample_data_path


@pytest.fixture(scope="module")
def sample_files():
    paths = sorted(sample_data_path().glob("transect_*.DZT"))
    if len(paths) < 3:
        pytest.skip("the sample transect is not bundled")
    return paths


@pytest.fixture(scope="module")
def first_session(sample_files, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "first.h5"
    assert main(["trace", str(sample_files[0]), "--seed", "0:209", "--seed", "10:416",
                 "--N", "100", "--H", "10", "--out", str(out)]) == 0  # fmt: skip
    return out


def test_trace_session_matches_tracer(first_session, sample_files):
    ls = load_session(first_session)
    rg = read_radargram(sample_files[0])
    assert ls.ids == (1, 2)
    # the seeds of one call are traced together
    direct = trace_layers(rg.data, [(0, 209), (10, 416)], N=100, H=10, P=4)
    np.testing.assert_array_equal(ls[2].picks, direct[1].picks)
    assert ls[2].seeds == [(10, 416)] and (ls[2].N, ls[2].H, ls[2].P) == (100, 10, 4)


@pytest.mark.parametrize("suffix", [".csv", ".geojson", ".kml", ".mat"])
def test_trace_writes_every_format(tmp_path, sample_files, suffix, capsys):
    out = tmp_path / f"layers{suffix}"
    assert main(["trace", str(sample_files[0]), "--seed", "0:209", "--out", str(out)]) == 0
    assert "traced 1 layer(s)" in capsys.readouterr().out
    if suffix == ".csv":
        with open(out, newline="") as fh:
            assert len(list(csv.DictReader(fh))) == 1000
    elif suffix == ".geojson":
        assert len(json.loads(out.read_text())["features"]) == 1
    elif suffix == ".kml":
        assert ET.parse(out).getroot().tag.endswith("kml")
    else:
        assert scipy.io.loadmat(out)["final_layers"].shape == (1, 1000)


def test_propagate_and_export(first_session, sample_files, tmp_path, capsys):
    first = load_session(first_session)
    out_dir = tmp_path / "next"
    args = ["propagate", str(first_session), *map(str, sample_files[1:]), "--out-dir", str(out_dir)]
    assert main(args) == 0
    printed = capsys.readouterr().out
    assert printed.count("layer(s) ->") == 2
    second = load_session(out_dir / f"{sample_files[1].stem}_layers.h5")
    third = load_session(out_dir / f"{sample_files[2].stem}_layers.h5")
    assert second.link.previous_uid == first.uid and third.link.previous_uid == second.uid
    for a, b in zip(first, second):
        assert b.seeds == [(0, int(a.picks[-1]))]
    csv_out = tmp_path / "third.csv"
    assert main(["export", str(out_dir / f"{sample_files[2].stem}_layers.h5"),
                 "--out", str(csv_out)]) == 0  # fmt: skip
    with open(csv_out, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert {r["layer"] for r in rows} == {"1", "2"} and rows[0]["lat"] != ""


def test_errors_are_one_line(tmp_path, sample_files, capsys):
    bad = tmp_path / "broken.DZT"
    bad.write_bytes(b"\x00" * 100)
    rg, out = str(sample_files[0]), str(tmp_path / "a.csv")
    cases = [
        ["trace", str(bad), "--seed", "0:10", "--out", out],
        ["trace", rg, "--seed", "0:99999", "--out", out],
        ["trace", rg, "--seed", "0:10", "--N", "7", "--out", out],
        ["trace", rg, "--seed", "0:10", "--N", "1000000000", "--out", out],  # was 16 GB
        ["trace", rg, "--seed", "0:10", "--H", "100000", "--out", out],
        ["trace", rg, "--seed", "0:10", "--out", str(tmp_path / "a.txt")],
        ["export", str(tmp_path / "missing.h5"), "--out", out],
    ]
    for argv in cases:
        assert main(argv) == 1, argv
        err = capsys.readouterr().err.strip()
        assert err.count("\n") == 0 and "error" in err and "Traceback" not in err
    assert not (tmp_path / "a.csv").exists()


@pytest.mark.slow
def test_demo_writes_outputs_and_accuracy_table(tmp_path, capsys):
    if not sorted(sample_data_path().glob("transect_*.DZT")):
        pytest.skip("the sample transect is not bundled")
    assert main(["demo", "--out-dir", str(tmp_path), "--mode", "alps"]) == 0
    lines = capsys.readouterr().out.splitlines()
    with open(sample_data_path("transect_layers.csv"), newline="") as fh:
        n_layers = len(list(csv.DictReader(fh)))
    assert "alps MAE" in lines[1] and len(lines) == 2 + n_layers
    first = lines[2].split()
    assert first[0] == "L01" and float(first[2]) < 1.0  # the clean top layer is followed
    for stem in ("transect_001", "transect_003"):
        out = tmp_path / "alps"
        assert (out / f"{stem}.csv").is_file()
        assert json.loads((out / f"{stem}.geojson").read_text())["type"] == "FeatureCollection"
        assert len(load_session(out / f"{stem}_layers.h5")) == n_layers


def test_demo_accuracy_follows_layers_by_identity_when_one_is_dropped():
    from alps_app.cli.demo import TruthLayer, accuracy_rows
    from alps_app.io.radargram import Radargram
    from alps_app.picking.layers import Layer, LayerSet

    rg = Radargram(np.zeros((100, 4), np.float32), sample_interval_ns=1.0)
    truth_layers = [TruthLayer(1, "L01", True), TruthLayer(2, "L02", True)]
    truth = {1: np.full(4, 10), 2: np.full(4, 50)}
    first = LayerSet(radargram=rg)
    first.insert(Layer(id=1, picks=np.full(4, 10), name="L01"))
    first.insert(Layer(id=2, picks=np.full(4, 50), name="L02"))
    second = LayerSet(radargram=rg)  # L01 had nothing to propagate, L02 continued exactly
    second.insert(Layer(id=2, picks=np.full(4, 50), name="L02"))
    (l1, mae1, ok1), (l2, mae2, ok2) = accuracy_rows([first, second], [truth, truth], truth_layers)
    assert (l1.name, mae1, ok1) == ("L01", 0.0, 0.5)  # file 2 untraced: misses count
    assert (l2.name, mae2, ok2) == ("L02", 0.0, 1.0)
