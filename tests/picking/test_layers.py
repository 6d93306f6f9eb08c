"""The layer model: validation, events, radargram reference and index conventions."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import Radargram
from alps_app.picking.layers import DEFAULT_COLOURS, Layer, LayerSet, RadargramRef, data_hash


def make_rg(n_samples=64, n_traces=20, first_sample=0, **kw) -> Radargram:
    rng = np.random.default_rng(0)
    data = rng.normal(size=(n_samples, n_traces))
    return Radargram(data, sample_interval_ns=0.5, first_sample=first_sample, **kw)


@pytest.mark.parametrize(
    "bad",
    [{"N": 7}, {"H": 0}, {"P": -2}, {"N": 2.5}, {"mode": "x"}, {"polarity": 0},
     {"colour": (1, 1)}, {"colour": (0, 0, 1.5)}, {"confidence": np.zeros(3)},
     {"N": "200"}, {"H": None}, {"P": float("nan")}],
)  # fmt: skip
def test_layer_validation(bad):
    with pytest.raises(ALPSParameterError):
        Layer(id=1, picks=np.zeros(10), **bad)


def test_layer_defaults_and_equality():
    layer = Layer(id=3, picks=[5, -7, 9])
    np.testing.assert_array_equal(layer.picks, [5, -1, 9])  # any negative means "no pick"
    assert np.isnan(layer.confidence).all() and not layer.low_confidence.any()
    assert layer.copy() == layer and layer.copy() is not layer
    assert layer.copy(name="other") != layer
    other = layer.copy()
    other.picks[0] = 6
    assert other != layer and layer.picks[0] == 5  # copies are deep


def test_layerset_events_and_ids():
    ls = LayerSet(radargram=make_rg())
    seen = []
    ls.layer_added.connect(lambda i, k: seen.append(("add", i, k)))
    ls.layer_removed.connect(lambda i: seen.append(("rm", i)))
    ls.layer_changed.connect(lambda ids, a, b: seen.append(("chg", ids, a, b)))
    ls.insert(Layer(id=ls.new_id(), picks=np.zeros(20)))
    ls.insert(Layer(id=ls.new_id(), picks=np.zeros(20)), 0)
    assert ls.ids == (2, 1) and ls.index_of(1) == 1
    ls.write_traces(1, np.array([3, 7]), np.array([4, 4]), np.ones(2), np.zeros(2, bool))
    ls.set_attributes(2, name="top", visible=False)
    ls.remove(1)
    assert seen == [
        ("add", 1, 0), ("add", 2, 0), ("chg", (1,), 3, 7), ("chg", (2,), 0, 19), ("rm", 1)
    ]  # fmt: skip
    assert ls[2].name == "top" and not ls[2].visible
    with pytest.raises(ALPSParameterError):
        ls.insert(Layer(id=2, picks=np.zeros(20)))  # duplicate id
    with pytest.raises(ALPSParameterError):
        ls.insert(Layer(id=9, picks=np.zeros(21)))  # wrong length
    with pytest.raises(KeyError):
        ls[1]


def test_colour_cycle():
    ls = LayerSet(radargram=make_rg())
    colours = []
    for _ in range(len(DEFAULT_COLOURS) + 1):
        colours.append(ls.next_colour())
        ls.insert(Layer(id=ls.new_id(), picks=np.zeros(20)))
    assert colours[0] == colours[-1] and len(set(colours[:-1])) == len(DEFAULT_COLOURS)


def test_reference_axes_follow_radargram_conventions():
    lat = np.linspace(70, 70.01, 20)
    rg = make_rg(lat=lat, lon=np.full(20, -40.0), time_zero_sample=4, permittivity=3.0)
    ref = RadargramRef.from_radargram(rg)
    rows = np.array([4, 10, 30])
    np.testing.assert_allclose(ref.twtt_ns(rows), rg.twtt_ns(rows))
    np.testing.assert_allclose(ref.distance_m(), rg.distance_m())
    # 0.01 degree of latitude along the meridian of the WGS84 ellipsoid: the meridional radius
    # of curvature M = a (1 - e^2) / (1 - e^2 sin^2 phi)^1.5 at the mid latitude
    a, f = 6_378_137.0, 1 / 298.257223563
    e2 = f * (2 - f)
    m = a * (1 - e2) / (1 - e2 * np.sin(np.radians(70.005)) ** 2) ** 1.5
    assert ref.distance_m()[-1] == pytest.approx(np.radians(0.01) * m, rel=1e-7)
    assert ref.content_hash == ""  # computed on demand
    ls = LayerSet(radargram=rg)
    # the default depth model is the radargram's constant permittivity (3), from the surface
    twtt = ls.ref.twtt_below_surface_ns(rows, np.arange(3))
    np.testing.assert_allclose(ls.depth_m(rows, np.arange(3)), twtt * 0.299792458 / (2 * 3**0.5))
    assert ls.content_hash() == data_hash(rg.data) != data_hash(rg.data + 1)
    assert ls.ref.content_hash == ls.content_hash()
    assert np.isnan(RadargramRef("x", 5).twtt_ns([1, 2])).all()


def test_attach_rebases_picks_to_the_new_first_sample():
    ref = RadargramRef("a.DZT", n_traces=20, first_sample=0)
    ls = LayerSet(ref, layers=[Layer(id=1, picks=np.full(20, 30), seeds=[(0, 30)])])
    ls[1].picks[5] = -1
    rg = make_rg(first_sample=1)
    ls.attach(rg)
    # ALPS index (1-based full trace) of the picks is unchanged
    alps = rg.alps_index_from_row(ls[1].picks[ls[1].valid])
    assert set(alps.tolist()) == {31} and ls[1].picks[5] == -1
    assert ls[1].seeds == [(0, 29)] and ls.ref.source == "a.DZT"
    with pytest.raises(ALPSParameterError):
        ls.attach(make_rg(n_traces=21))


def test_layerset_needs_data_to_trace():
    ls = LayerSet(RadargramRef("x", 10))
    with pytest.raises(ALPSParameterError):
        ls.require_radargram()
    with pytest.raises(ALPSParameterError):
        LayerSet()


def test_attach_refuses_a_radargram_shallower_than_the_picks():
    ref = RadargramRef("deep.DZT", n_traces=20, first_sample=1)
    ls = LayerSet(ref, layers=[Layer(id=1, picks=np.full(20, 30), seeds=[(0, 30)])])
    shallow = make_rg(n_samples=25, first_sample=1)
    with pytest.raises(ALPSParameterError, match="reach sample 30"):
        ls.attach(shallow)
    assert ls.radargram is None and ls.ref.source == "deep.DZT"
