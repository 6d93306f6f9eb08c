"""Crossovers of synthetic transects whose tracks cross at a known point."""

from __future__ import annotations

import csv
import dataclasses

import numpy as np
import pyproj
import pytest

from alps_app.cli import main
from alps_app.depth import ConstantPermittivity
from alps_app.errors import ALPSParameterError
from alps_app.io import read_radargram
from alps_app.io.hdf5 import write_radargram_h5
from alps_app.io.radargram import SPEED_OF_LIGHT_M_PER_NS
from alps_app.picking import crossovers as crossovers_module
from alps_app.picking.crossovers import (
    CROSSOVER_COLUMNS,
    crossovers,
    crossovers_with,
    find_crossings,
    seed_from_crossover,
)
from alps_app.picking.layers import Layer, LayerSet
from alps_app.picking.session import save_session
from alps_app.picking.transect import Transect, session_path
from alps_app.picking.transect_crossovers import crossing_candidates, current_crossings
from alps_app.synthetic import synthetic_firn

P_LAT, P_LON = 72.58, -38.46  # the crossing point
GEOD = pyproj.Geod(ellps="WGS84")
EPS = 2.0
LAYERS = {"L01": 4.0, "L02": 10.0, "L03": 18.0}  # depth (m) at the crossing point


def track(start_en, end_en, n):
    """Positions of ``n`` traces from ``start_en`` to ``end_en`` (east, north metres from P)."""
    e = np.linspace(start_en[0], end_en[0], n)
    n_ = np.linspace(start_en[1], end_en[1], n)
    az = np.degrees(np.arctan2(e, n_))
    lon, lat, _ = GEOD.fwd(np.full(len(e), P_LON), np.full(len(e), P_LAT), az, np.hypot(e, n_))
    return lat, lon, e, n_


def make_file(seed, start, end, n, name, shift_rows=0):
    """A synthetic radargram on a straight track with layers sampling one depth field."""
    rg, _ = synthetic_firn(512, n, seed=seed, layers=3, pairs=0, gps=False, sample_interval_ns=1.0)
    lat, lon, e, north = track(start, end, n)
    rg.lat, rg.lon, rg.sources = lat, lon, (name,)
    rg.permittivity = EPS
    ls = LayerSet(radargram=rg)
    metres_per_row = rg.sample_interval_ns * SPEED_OF_LIGHT_M_PER_NS / (2 * np.sqrt(EPS))
    surface = ls.ref.surface_rows()
    for i, (layer, z0) in enumerate(LAYERS.items(), 1):
        depth = z0 + 0.004 * e - 0.002 * north  # a gently sloping layer, the same for all files
        rows = np.round(surface + depth / metres_per_row).astype(int) + shift_rows
        ls.insert(Layer(id=i, picks=rows, name=layer))
    return ls, metres_per_row


@pytest.fixture(scope="module")
def crossing_files():
    # A runs west to east with trace 120 on P; B runs south to north, P half-way between
    # its traces 80 and 81 (traces every 2 m)
    a, dz = make_file(1, (-240, 0), (358, 0), 300, "a.DZT")
    b, _ = make_file(2, (0, -161), (0, 337), 250, "b.DZT")
    return a, b, dz


def test_crossing_found_within_a_trace_spacing(crossing_files):
    a, b, _ = crossing_files
    (crossing,) = find_crossings(a, b)
    assert abs(crossing.trace_a - 120) <= 1 and crossing.trace_b in (80, 81)
    dist = GEOD.inv(P_LON, P_LAT, crossing.lon, crossing.lat)[2]
    assert dist < 2.0 and crossing.separation_m <= 2.0 * np.sqrt(2)


def test_shared_layers_have_zero_misfit_within_a_sample(crossing_files):
    a, b, dz = crossing_files
    rows, notes = crossovers([("a.DZT", a), ("b.DZT", b)])
    assert notes == [] and [r.name for r in rows] == list(LAYERS)
    for row in rows:
        assert row.depth_a_m == pytest.approx(LAYERS[row.name], abs=dz)
        assert abs(row.misfit_m) <= dz


def test_known_shift_is_reported(crossing_files, tmp_path):
    a, _, dz = crossing_files
    b, _ = make_file(2, (0, -161), (0, 337), 250, "b.DZT", shift_rows=7)
    rows, _ = crossovers([("a.DZT", a), ("b.DZT", b)])
    for row in rows:
        assert row.misfit_m == pytest.approx(-7 * dz, abs=dz)


def test_cli_table_columns_and_skipped_file_without_gps(crossing_files, tmp_path, capsys):
    a, b, dz = crossing_files
    save_session(tmp_path / "a.h5", a)
    save_session(tmp_path / "b.h5", b)
    rg, _ = synthetic_firn(512, 40, seed=3, layers=2, pairs=0, gps=False)
    rg.sources = ("nogps.DZT",)
    save_session(tmp_path / "c.h5", LayerSet(radargram=rg))
    out = tmp_path / "crossovers.csv"
    assert main(["crossovers", str(tmp_path / "a.h5"), str(tmp_path / "b.h5"),
                 str(tmp_path / "c.h5"), "--out", str(out)]) == 0  # fmt: skip
    assert "note: nogps.DZT: no GPS positions, skipped" in capsys.readouterr().out
    with open(out, newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader)
        table = list(reader)
    assert tuple(header) == CROSSOVER_COLUMNS
    assert len(table) == len(LAYERS)
    for line in table:
        row = dict(zip(header, line))
        assert (row["file_a"], row["file_b"]) == ("a.DZT", "b.DZT")
        misfit = float(row["depth_a_m"]) - float(row["depth_b_m"])
        assert float(row["misfit_m"]) == pytest.approx(misfit) and abs(misfit) <= dz
    # the tracks intersect: they cross for any --max-distance, at the nearest traces
    assert main(["crossovers", str(tmp_path / "a.h5"), str(tmp_path / "b.h5"),
                 "--out", str(out), "--max-distance", "0.5"]) == 0  # fmt: skip
    with open(out, newline="") as fh:
        crossing_traces = {(r["trace_a"], r["trace_b"]) for r in csv.DictReader(fh)}
    assert crossing_traces == {(line[1], line[3]) for line in table}


def test_tracks_within_max_distance_cross_sparse_ones_between_traces(crossing_files):
    a, _, _ = crossing_files
    # B runs north 22 m east of A's east end (A's last trace at 358 m east)
    far, _ = make_file(2, (380, -161), (380, 337), 250, "far.DZT")
    assert find_crossings(a, far, 10.0) == []
    (crossing,) = find_crossings(a, far, 30.0)
    assert crossing.trace_a == 299 and crossing.separation_m == pytest.approx(22.0, abs=1.0)
    # sparse traces 40 m apart crossing half-way between traces: found although no two
    # traces lie within 10 m of each other
    sparse_a, _ = make_file(3, (-220, 0), (220, 0), 12, "sa.DZT")
    sparse_b, _ = make_file(4, (0, -220), (0, 220), 12, "sb.DZT")
    (crossing,) = find_crossings(sparse_a, sparse_b, 10.0)
    assert crossing.trace_a in (5, 6) and crossing.trace_b in (5, 6)
    assert crossing.separation_m == pytest.approx(np.hypot(20, 20), rel=1e-2)


def test_a_track_crossing_itself():
    # east 200 m, north 100 m, then back south-west through (100, 0) on the first leg
    legs = [track((0, 0), (200, 0), 101), track((200, 2), (200, 100), 50),
            track((198, 98), (0, -100), 140)]  # fmt: skip
    lat = np.concatenate([leg[0] for leg in legs])
    lon = np.concatenate([leg[1] for leg in legs])
    rg, _ = synthetic_firn(512, lat.size, seed=4, layers=2, pairs=0, gps=False)
    rg.lat, rg.lon = lat, lon
    ls = LayerSet(radargram=rg)
    (crossing,) = find_crossings(ls)
    assert abs(crossing.trace_a - 50) <= 1  # (100, 0) on the first leg
    # on the third leg (100, 0) is half-way: trace 151 + 69.5
    assert abs(crossing.trace_b - (151 + 69.5)) <= 1.5


def test_crossings_of_one_file_with_the_others(crossing_files):
    a, b, _ = crossing_files
    nogps, _ = synthetic_firn(512, 30, seed=5, layers=1, pairs=0, gps=False)
    found = crossovers_with(a, [("a.DZT", a), ("b.DZT", b), ("n.DZT", LayerSet(radargram=nogps))])
    assert [(f.other, abs(f.crossing.trace_a - 120) <= 1) for f in found] == [("b.DZT", True)]
    rows = found[0].rows(a, "a.DZT")
    assert [r.name for r in rows] == list(LAYERS) and {r.file_b for r in rows} == {"b.DZT"}
    # a layer only B has is listed with its depth there and no depth in A (it can be carried)
    (only_b,) = crossovers_with(LayerSet(radargram=a.radargram), [("b.DZT", b)])
    rows = only_b.rows(LayerSet(radargram=a.radargram), "a.DZT")
    assert [r.name for r in rows] == list(LAYERS)
    assert all(np.isnan(r.depth_a_m) and abs(r.depth_b_m - LAYERS[r.name]) < 0.5 for r in rows)


def test_seed_from_crossover_carries_the_depth_through_each_files_model(crossing_files):
    a, b, dz_a = crossing_files
    (found,) = crossovers_with(a, [("b.DZT", b)])
    target = LayerSet(radargram=a.radargram, depth_model=ConstantPermittivity(4.0))
    command = seed_from_crossover(target, found, "L02", snap_radius=0)
    ta, tb = found.crossing.trace_a, found.crossing.trace_b
    depth_b = float(b.depth_m(np.array([b[2].picks[tb]]), np.array([tb]))[0])
    # by hand: at permittivity 4 a row is sqrt(2/4) of the depth of a row at permittivity 2
    rows_per_m = 1 / (dz_a * np.sqrt(2.0 / 4.0))
    expected = target.ref.surface_rows()[ta] + depth_b * rows_per_m
    assert command.seed == (ta, round(expected))
    source = b[2]
    assert (command.layer.name, command.layer.colour) == ("L02", source.colour)
    assert (command.layer.N, command.layer.H, command.layer.P) == (source.N, source.H, source.P)
    command.do()  # traced from the seed: the carried layer is picked across the file
    assert command.layer.picks[ta] == round(expected)  # the seed is a pin
    assert command.layer.valid.sum() == target.n_traces
    with pytest.raises(ALPSParameterError, match="no layer"):
        seed_from_crossover(target, found, "L99")


def test_candidates_are_opened_files_and_saved_sessions_of_the_folder(crossing_files, tmp_path):
    a, b, _ = crossing_files
    for name, ls in (("a", a), ("b", b)):
        path = tmp_path / f"{name}.h5"
        write_radargram_h5(path, dataclasses.replace(ls.radargram, sources=(str(path),)))
    saved = LayerSet(radargram=read_radargram(tmp_path / "b.h5"), layers=b.snapshot())
    save_session(session_path(tmp_path / "b.h5"), saved)
    (tmp_path / "c_layers.h5").write_bytes(b"not a session")
    t = Transect()
    t.open([tmp_path / "a.h5"])
    names, notes = crossing_candidates(t)
    assert [n for n, _ in names] == ["a.h5", "b.h5"]
    assert len(notes) == 1 and notes[0].startswith("c_layers.h5: not read")
    (found,), _ = current_crossings(t)
    assert found.other == "b.h5" and abs(found.crossing.trace_a - 120) <= 1
    # once b is opened it is a candidate as an opened file (its session is not read twice)
    t.add_file(tmp_path / "b.h5")
    t.load(1)
    assert [n for n, _ in crossing_candidates(t)[0]] == ["a.h5", "b.h5"]
    assert crossing_candidates(t)[0][1][1] is t.files[1].layers


def test_far_files_are_not_compared_segment_by_segment(crossing_files, monkeypatch):
    a, b, _ = crossing_files
    far, _ = make_file(2, (30_000, 5_000), (30_000, 5_500), 250, "far.DZT")  # 30 km east
    near, _ = make_file(2, (380, -161), (380, 337), 250, "near.DZT")  # 22 m east of A's end
    compared = []
    real = crossovers_module.find_crossings
    monkeypatch.setattr(
        crossovers_module, "find_crossings", lambda x, y, d: compared.append(y) or real(x, y, d)
    )
    found = crossovers_with(a, [("far", far), ("b", b), ("near", near)], 30.0)
    assert [f.other for f in found] == ["b", "near"] and compared == [b, near]
