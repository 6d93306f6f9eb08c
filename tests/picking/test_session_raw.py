"""A processed file reopened from its session keeps both sides of the raw/processed switch: the
session stores the recipe (and the raw file's reference), not the data, and the processing is
re-derived from the raw file."""

from __future__ import annotations

import math

import h5py
import numpy as np

from alps_app.io import read_radargram
from alps_app.picking.commands import AddLayer
from alps_app.picking.transect import Transect, session_path
from alps_app.processing.recipe import Recipe, apply_recipe, validate_step
from alps_app.sample_truth import read_truth

STACK = Recipe((validate_step("dewow", {}), validate_step("stack", {"factor": 4})), "stack4")


def test_raw_processed_switch_after_reopening_a_session(files):
    t = Transect()
    t.open(files[:1])
    truth = read_truth(files[0]).rows[next(iter(read_truth(files[0]).rows))]
    t.push(AddLayer(t.layerset, (500, int(truth[500])), N=100, H=10, P=4))
    t.attach_processed(t.process(STACK))
    processed_picks = t.layerset[1].picks.copy()
    written = t.save()
    # the session holds the recipe and the picks, not the radargram
    raw_bytes = read_radargram(files[0]).data.nbytes
    with h5py.File(written) as h5:
        sizes = []
        h5.visititems(lambda name, obj: sizes.append(obj.nbytes) if hasattr(obj, "nbytes") else 0)
    assert sum(sizes) < raw_bytes / 20

    again = Transect()
    again.open(files[:1])
    assert again.state.session_path == session_path(files[0])
    rg = again.state.radargram
    assert rg.n_traces == math.ceil(1000 / 4) and [s.name for s in rg.history][-2:] == [
        "dewow",
        "stack",
    ]
    np.testing.assert_array_equal(rg.data, apply_recipe(read_radargram(files[0]), STACK).data)
    assert again.has_processed() and again.raw_data().n_traces == 1000
    np.testing.assert_array_equal(again.layerset[1].picks, processed_picks)

    assert again.show_raw(True)
    assert again.state.radargram is again.raw_data() and not again.state.radargram.history
    back = again.layerset[1].picks
    ok = (back >= 0) & (truth >= 0)
    assert ok.mean() > 0.9
    # each raw trace gets the pick of the stacked trace it went into: near the true row
    assert np.median(np.abs(back[ok] - truth[ok])) <= 2
    assert again.show_raw(False) and again.state.radargram.n_traces == 250
    # processing again starts from the raw data, not from the processed data
    redo = again.process(STACK)
    assert redo.radargram.n_traces == 250
