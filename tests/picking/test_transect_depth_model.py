"""The depth model belongs to the Qt-free transect: one per transect, held by every opened file's
layers, saved in each session, and changed as one undoable step (sample transect, real DZT)."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.depth import ConstantPermittivity
from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import SPEED_OF_LIGHT_M_PER_NS
from alps_app.picking.session import load_session, save_session
from alps_app.picking.transect import Transect, session_path
from tests.picking.test_transect import seed

EPS = 4.0  # sqrt = 2: depth = t c / 4


def hand_depth(layerset, rows, traces, eps):
    """Depth (m) by hand: two-way time below the trace's surface row, at permittivity eps."""
    surface = layerset.ref.surface_rows()[traces]
    t = (rows - surface) * layerset.ref.sample_interval_ns
    return t * SPEED_OF_LIGHT_M_PER_NS / (2 * np.sqrt(eps))


def test_change_of_depth_model_is_one_undoable_step_for_every_file(files):
    t = Transect()
    t.open(files[:1])
    seed(t, 1)
    t.open_next()
    first, second = t.files[0].layers, t.files[1].layers
    header_eps = first.ref.permittivity
    assert header_eps != EPS and t.depth_model is None
    rows, traces = np.array([300, 900]), np.array([5, 40])
    stack = t.files[1].stack
    before = stack.count
    t.set_depth_model(ConstantPermittivity(EPS))
    assert stack.count == before + 1 and t.depth_model == ConstantPermittivity(EPS)
    for ls in (first, second):
        np.testing.assert_allclose(ls.depth_m(rows, traces), hand_depth(ls, rows, traces, EPS))
    # a file opened after the change gets the transect's model
    third = t.open_next().layers
    assert third.depth_model == ConstantPermittivity(EPS)
    t.show(1)
    stack.undo()
    assert t.depth_model is None
    for ls in (first, second, third):
        assert ls.chosen_depth_model is None
        np.testing.assert_allclose(
            ls.depth_m(rows, traces), hand_depth(ls, rows, traces, header_eps)
        )
    stack.redo()
    assert all(ls.depth_model == ConstantPermittivity(EPS) for ls in (first, second, third))


def test_the_depth_model_is_saved_and_the_first_session_brings_it(files):
    t = Transect()
    t.open(files[:2])
    seed(t, 1)
    t.set_depth_model(ConstantPermittivity(EPS))
    saved = t.save()
    assert load_session(saved).depth_model == ConstantPermittivity(EPS)
    # another session beside the second file, with a model of its own
    t.load(1)
    other = t.files[1].layers
    other.chosen_depth_model = ConstantPermittivity(9.0)
    save_session(session_path(files[1]), other)

    reopened = Transect()
    reopened.open(files[:2])
    assert reopened.depth_model == ConstantPermittivity(EPS)
    second = reopened.load(1).layers
    assert second.depth_model == ConstantPermittivity(EPS), "one model per transect"
    # a new transect starts from its own first file, not from the previous one's model
    reopened.set_paths(files[1:2])
    assert reopened.depth_model is None
    reopened.load(0)
    assert reopened.depth_model == ConstantPermittivity(9.0)


def test_depth_model_needs_an_opened_file():
    with pytest.raises(ALPSParameterError, match="open a file"):
        Transect().set_depth_model(ConstantPermittivity(EPS))


def test_a_new_depth_model_leaves_every_opened_file_unsaved_until_saved(files):
    """The other opened files hold the new model too: closing must offer to save them, and
    their autosave must keep it; undoing the change makes them clean again."""
    t = Transect()
    t.open(files[:2])
    seed(t, 1)
    t.save()
    t.open_next()  # propagated layers: saved too
    t.save(1)
    first, second = t.files[0], t.files[1]
    assert not first.modified and not second.modified
    t.set_depth_model(ConstantPermittivity(EPS))
    assert first.modified, "file 1's session still holds the header permittivity"
    assert second.modified
    t.save(0)
    assert not first.modified
    assert load_session(session_path(files[0])).depth_model == ConstantPermittivity(EPS)
    t.files[1].stack.undo()
    assert not second.modified
    assert first.modified, "file 1 was saved with the model the undo took back"
