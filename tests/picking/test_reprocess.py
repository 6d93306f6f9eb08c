"""Layers follow the traces through processing (stacking, distance normalisation, time zero)."""

from __future__ import annotations

import numpy as np

from alps_app.io.radargram import Radargram
from alps_app.picking.layers import Layer, LayerSet
from alps_app.picking.reprocess import map_layerset, with_source_traces
from alps_app.processing import crop_distance, stack, time_zero


def _raw() -> Radargram:
    rng = np.random.default_rng(2)
    data = rng.normal(0.0, 1.0, (300, 100))
    data[30:33] += 500.0  # direct wave at row 30
    return Radargram(data, sample_interval_ns=0.5, distance=np.arange(100) * 0.7)


def test_stacking_and_time_zero_keep_a_sloping_layer_on_its_reflector():
    raw = _raw()
    picks = 100 + np.arange(100)  # a layer sloping by one row per trace
    layerset = LayerSet(radargram=raw, layers=[Layer(4, picks, name="IRH", seeds=[(50, 150)])])
    out = stack(time_zero(with_source_traces(raw), sample=30.0), factor=5)
    mapped = map_layerset(layerset, raw, out)
    layer = mapped[4]
    assert layer.name == "IRH" and out.n_traces == 20
    # stacked trace j is the mean of raw traces 5j..5j+4 (position 5j + 2), 30 rows cropped
    expected = 100 + (5 * np.arange(20) + 2) - 30
    np.testing.assert_array_equal(layer.picks, expected)
    assert layer.seeds == [(10, 120)]
    # and back to the raw traces: the same rows where the stacks are, in between interpolated
    back = map_layerset(mapped, out, raw)[4].picks
    np.testing.assert_array_equal(back[2:-3], picks[2:-3])


def test_picks_are_not_invented_beyond_the_layer_or_across_its_gaps():
    raw = _raw()
    picks = np.full(100, -1)
    picks[10:30] = 120
    picks[60:80] = 140
    layerset = LayerSet(radargram=raw, layers=[Layer(1, picks)])
    out = crop_distance(with_source_traces(raw), start_m=7.0, end_m=49.0)
    mapped = map_layerset(layerset, raw, out)[1].picks
    positions = out.source_trace.astype(int)
    np.testing.assert_array_equal(mapped >= 0, picks[positions] >= 0)
    assert set(mapped[mapped >= 0]) <= {120, 140}
