"""Exports and sessions measure two-way time and depth from the surface pick, per trace."""

from __future__ import annotations

import csv

import numpy as np

from alps_app.io.radargram import Radargram
from alps_app.picking.export import export_layers
from alps_app.picking.layers import Layer, LayerSet
from alps_app.picking.session import load_session, save_session


def _raw_with_air_gap() -> tuple[Radargram, np.ndarray]:
    """Raw traces with 40-45 rows of air above a strong direct wave (like a raw DZT)."""
    rng = np.random.default_rng(5)
    data = 1000.0 + rng.normal(0.0, 1.0, (200, 30))
    surface = 40 + np.arange(30) // 6
    for t, r in enumerate(surface):
        data[r : r + 2, t] += [3000.0, -3000.0]
    return Radargram(data, sample_interval_ns=0.5, permittivity=4.0), surface


def test_csv_twtt_and_depth_count_from_the_surface_and_keep_the_raw_row(tmp_path):
    rg, surface = _raw_with_air_gap()
    picks = surface + 60
    layerset = LayerSet(radargram=rg, layers=[Layer(1, picks, name="IRH")])
    out = export_layers(tmp_path / "layers.csv", layerset)
    with open(out, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 30
    for r in rows:
        t = int(r["trace"])
        assert int(r["sample"]) == picks[t]  # the raw row of the data
        assert float(r["twtt_ns"]) == 30.0  # 60 rows of 0.5 ns below the surface of trace t
        assert float(r["depth_m"]) == 30.0 * 0.299792458 / 2 / 2


def test_the_surface_is_saved_with_the_session(tmp_path):
    rg, surface = _raw_with_air_gap()
    layerset = LayerSet(radargram=rg)
    edited = layerset.ref.surface_rows().copy()
    np.testing.assert_array_equal(edited, surface)
    edited[3] = 55.0
    layerset.ref.surface_row = edited
    loaded = load_session(save_session(tmp_path / "s_layers.h5", layerset))
    np.testing.assert_array_equal(loaded.ref.surface_rows(), edited)
    loaded.attach(rg)  # opening the radargram again keeps the saved (edited) surface
    assert loaded.ref.surface_rows()[3] == 55.0
