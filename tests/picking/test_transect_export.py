"""Exports of the Qt-free transect model (what ``alps-cli export`` runs), read back."""

from __future__ import annotations

import numpy as np
import pytest
from pyogrio.raw import read

from alps_app.depth import ConstantPermittivity
from alps_app.errors import ALPSParameterError
from alps_app.picking.session import load_session
from alps_app.picking.transect import Transect
from tests.picking.test_gis_export import N_TRACES, make_layerset


def test_a_transect_of_sessions_exports_every_file_to_one_geopackage(tmp_path):
    a, b = make_layerset(72.0, "a.DZT"), make_layerset(72.02, "b.DZT")
    b.chosen_depth_model = ConstantPermittivity(2.0)
    transect = Transect.of_layers([a, b])
    assert transect.current == 0 and transect.layerset is a
    assert [f.path.name for f in transect.files] == ["a.DZT", "b.DZT"]
    assert transect.depth_model is a.chosen_depth_model
    out = transect.export(tmp_path / "t.gpkg", "auto")
    meta, _, _, values = read(out, layer="picks")
    fields = dict(zip(meta["fields"], values))
    assert meta["crs"] == "EPSG:3413"  # 72 N: polar stereographic north
    # each file keeps its own depth model: a's permittivity 3, b's 2 (depth = twtt c / 2 sqrt e)
    for name, eps in (("a.DZT", 3.0), ("b.DZT", 2.0)):
        rows = fields["file"] == name
        assert rows.sum() == 2 * N_TRACES - 1  # two layers, one pick missing
        expected = fields["twtt_ns"][rows] * 0.299792458 / (2 * np.sqrt(eps))
        np.testing.assert_allclose(fields["depth_m"][rows], expected)


def test_one_file_formats_take_a_transect_of_one_file(tmp_path):
    two = Transect.of_layers([make_layerset(), make_layerset(72.02, "b.DZT")])
    with pytest.raises(ALPSParameterError, match=r"\.gpkg or \.shp"):
        two.export(tmp_path / "t.csv")
    assert not (tmp_path / "t.csv").exists()
    one = Transect.of_layers([make_layerset()])
    session = one.export(tmp_path / "copy.h5")
    back = load_session(session)
    assert [layer.name for layer in back] == ["L, one", "deep"]
    np.testing.assert_array_equal(back[1].picks, one.layerset[1].picks)
    with pytest.raises(ALPSParameterError, match="WGS84"):
        one.export(tmp_path / "other.h5", "auto")


def test_a_transect_needs_layers():
    with pytest.raises(ALPSParameterError):
        Transect.of_layers([])
