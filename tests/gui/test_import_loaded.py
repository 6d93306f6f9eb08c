"""Import Layers of a file already loaded asks (Replace / Add as copies / Cancel) instead of
adding every layer again."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from alps_app.gui import dialogs
from alps_app.picking.commands import MovePoint
from tests.gui.gui_driver import open_first, seed_by_click, tab_of


def test_importing_a_loaded_file_asks(qtbot, make_window, transect, answers, monkeypatch):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    layer, _ = seed_by_click(qtbot, tab, transect)
    assert tab.save_layers()
    saved = tab.current_layerset().snapshot()
    layerset, stack = tab.current_layerset(), tab.state.stack
    tab.push(MovePoint(layerset, layer.id, np.arange(40), layer.picks[:40] + 6))
    edited, steps = layerset.snapshot(), stack.count
    monkeypatch.setattr(dialogs, "open_file_name", lambda *a: str(tab.state.session_path))

    def import_by_button():
        QTest.mouseClick(tab.btn["import"], Qt.MouseButton.LeftButton)
        assert answers["asked"][-1] == "import", "the user is asked"

    answers["import"] = "cancel"
    import_by_button()
    assert layerset.snapshot() == edited and stack.count == steps

    answers["import"] = "copies"
    import_by_button()
    assert len(layerset) == 2 and stack.count == steps + 1
    copy = layerset[layerset.ids[1]]
    assert copy.name == f"{layer.name} (copy)" and copy.id != layer.id
    np.testing.assert_array_equal(copy.picks, saved[0].picks)
    assert tab.table_model.rowCount() == 2
    stack.undo()
    assert layerset.snapshot() == edited

    answers["import"] = "replace"
    import_by_button()
    assert layerset.ids == (layer.id,)
    np.testing.assert_array_equal(layerset[layer.id].picks, saved[0].picks)
    QTest.keyClick(tab.view, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert layerset.snapshot() == edited
