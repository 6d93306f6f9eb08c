"""A layer file whose layers are already loaded: its twins are found (also after an edit or a
rename), and replacing them or adding copies are single undoable steps (real sample session)."""

from __future__ import annotations

import numpy as np

from alps_app.picking.commands import CommandStack, ImportLayers, MovePoint, SetLayerParams
from alps_app.picking.layer_import import ReplaceLayers, as_copies, loaded_twins
from alps_app.picking.transect import Transect, read_layers_file
from tests.picking.test_transect import LAYERS, seed


def _picked_and_saved(files, tmp_path):
    t = Transect()
    t.open(files[:1])
    ids = [seed(t, k) for k in LAYERS]
    saved = t.save(path=tmp_path / "saved_layers.h5")
    return t, ids, saved


def test_twins_are_found_after_edits_and_renames_but_not_in_another_file(files, tmp_path):
    t, ids, saved = _picked_and_saved(files, tmp_path)
    layerset = t.layerset
    t.push(MovePoint(layerset, ids[0], np.arange(100), layerset[ids[0]].picks[:100] + 5))
    t.push(SetLayerParams(layerset, ids[1], name="IRH 7"))
    layers = read_layers_file(saved, layerset)
    assert loaded_twins(layerset, layers) == {0: ids[0], 1: ids[1]}

    other = Transect()
    other.open(files[:1])
    seed(other, 4)  # another layer of the same radargram, with the id 1 of the file's first
    assert loaded_twins(other.layerset, read_layers_file(saved, other.layerset)) == {}


def test_replace_restores_the_files_version_in_place_and_undoes(files, tmp_path):
    t, ids, saved = _picked_and_saved(files, tmp_path)
    layerset = t.layerset
    original = layerset.snapshot()
    t.push(MovePoint(layerset, ids[0], np.arange(100), layerset[ids[0]].picks[:100] + 5))
    edited = layerset.snapshot()
    layers = read_layers_file(saved, layerset)
    stack = CommandStack()
    stack.push(ReplaceLayers(layerset, layers, loaded_twins(layerset, layers)))
    assert layerset.ids == tuple(ids), "same ids in the same places"
    np.testing.assert_array_equal(layerset[ids[0]].picks, original[0].picks)
    assert len(layerset) == 2
    stack.undo()
    assert layerset.snapshot() == edited
    stack.redo()
    np.testing.assert_array_equal(layerset[ids[0]].picks, original[0].picks)


def test_copies_are_added_beside_their_twins(files, tmp_path):
    t, ids, saved = _picked_and_saved(files, tmp_path)
    layerset = t.layerset
    layers = read_layers_file(saved, layerset)
    t.push(ImportLayers(layerset, as_copies(layers)))
    assert len(layerset) == 4 and len(set(layerset.ids)) == 4
    names = [layer.name for layer in layerset]
    assert names[2:] == [f"{names[0]} (copy)", f"{names[1]} (copy)"]
    np.testing.assert_array_equal(layerset[layerset.ids[2]].picks, layerset[ids[0]].picks)
