"""Crossovers in the picking tab: two synthetic radargrams whose tracks cross at a known point
(A west to east with trace 120 on it, B south to north with trace 80 on it, 2 m trace spacing)
and whose data show the same reflectors there (B is A shifted by 40 traces). B's layer is in a
session saved in the folder; A is opened alone."""

from __future__ import annotations

import dataclasses

import numpy as np
import pyproj
import pyqtgraph as pg
import pytest

from alps_app.io import read_radargram
from alps_app.io.hdf5 import write_radargram_h5
from alps_app.io.radargram import SPEED_OF_LIGHT_M_PER_NS
from alps_app.picking.layers import Layer, LayerSet
from alps_app.picking.session import save_session
from alps_app.picking.transect import session_path
from alps_app.synthetic import synthetic_firn
from tests.gui.gui_driver import open_first, tab_of

P_LAT, P_LON = 72.58, -38.46
GEOD = pyproj.Geod(ellps="WGS84")
TA, TB, N = 120, 80, 300


def track(start_en, step_en):
    """``N`` positions from ``start_en`` (east, north metres from P) in steps of ``step_en``."""
    k = np.arange(N)
    e, n = start_en[0] + k * step_en[0], start_en[1] + k * step_en[1]
    az = np.degrees(np.arctan2(e, n))
    lon, lat, _ = GEOD.fwd(np.full(N, P_LON), np.full(N, P_LAT), az, np.hypot(e, n))
    return lat, lon


@pytest.fixture
def crossing(tmp_path):
    rg, truth = synthetic_firn(512, N, seed=7, layers=3, pairs=0, gps=False, sample_interval_ns=1.0)
    k = int(np.flatnonzero(truth.resolvable)[0])
    a_path, b_path = tmp_path / "a.h5", tmp_path / "b.h5"
    lat, lon = track((-2 * TA, 0), (2, 0))
    write_radargram_h5(a_path, dataclasses.replace(rg, lat=lat, lon=lon, sources=(str(a_path),)))
    lat, lon = track((0, -2 * TB), (0, 2))
    b = dataclasses.replace(
        rg, data=np.roll(rg.data, TB - TA, axis=1), lat=lat, lon=lon, sources=(str(b_path),)
    )
    write_radargram_h5(b_path, b)
    b_rows = np.roll(truth.peak_rows[k], TB - TA)
    layers = LayerSet(radargram=read_radargram(b_path))
    layers.insert(Layer(id=1, picks=b_rows, name="L02", colour=(0.0, 0.6, 1.0), N=100, H=10))
    save_session(session_path(b_path), layers)
    dz = rg.sample_interval_ns * SPEED_OF_LIGHT_M_PER_NS / (2 * np.sqrt(rg.permittivity))
    return a_path, truth.peak_rows[k], dz


def test_crossover_markers_table_and_seed_from_crossover(qtbot, make_window, crossing):
    a_path, true_rows, dz = crossing
    tab = tab_of(make_window())
    open_first(qtbot, tab, [a_path])
    panel = tab.crossovers
    (found,) = panel.crossings
    assert found.other == "b.h5" and abs(found.crossing.trace_a - TA) <= 1
    assert abs(found.crossing.trace_b - TB) <= 1
    # the marker on the radargram at the crossing trace, and on the map at the crossing point
    lines = [i for i in tab.view.getPlotItem().items if isinstance(i, pg.InfiniteLine)]
    assert any(abs(line.value() - found.crossing.trace_a) < 1e-9 for line in lines)
    # a star where B's layer lies in A: the same reflector (A's data are B's, shifted)
    (x,), (y,) = panel._stars.getData()
    assert x == found.crossing.trace_a and abs(y - true_rows[found.crossing.trace_a]) <= 1
    (lat,), (lon,) = tab.map.crossing_points()
    assert GEOD.inv(P_LON, P_LAT, lon, lat)[2] < 2.0
    # the table: B's layer with its depth there, nothing in A yet
    table = panel.table
    assert table.rowCount() == 1
    cells = [table.item(0, j).text() for j in range(table.columnCount())]
    assert cells[:2] == ["b.h5", "L02"] and cells[4] == "" and cells[6] == ""
    assert not panel.button_seed.isEnabled()
    table.selectRow(0)
    assert panel.button_seed.isEnabled()
    panel.button_seed.click()
    layer = next(iter(tab.state.layerset))
    assert layer.name == "L02"
    assert abs(int(layer.picks[found.crossing.trace_a]) - true_rows[TA]) <= 1
    # traced from there across A: the carried layer is A's reflector
    assert np.mean(np.abs(layer.picks - true_rows) <= 2) >= 0.95
    misfit = float(table.item(0, 6).text())
    assert abs(misfit) <= dz + 0.005  # a sample's depth (and the 2-decimal display)
    tab.act_undo.trigger()
    assert len(tab.state.layerset) == 0 and table.item(0, 4).text() == ""
