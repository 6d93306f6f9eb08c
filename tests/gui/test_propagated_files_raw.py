"""Files reached by Propagate All open like any file: processed like the first one, with their
data as read behind the raw/processed toggle."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from alps_app.io import read_radargram
from tests.gui.gui_driver import open_first, seed_by_click, tab_of
from tests.gui.test_processing_undo import click_toggle


def test_propagated_files_keep_their_raw_data_behind_the_toggle(
    qtbot, make_window, transect, answers
):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    layer, _ = seed_by_click(qtbot, tab, transect)
    assert tab.process("default")
    tab.wait_idle()
    steps = [s.name for s in tab.state.radargram.history]
    QTest.mouseClick(tab.btn["propagate_all"], Qt.MouseButton.LeftButton)
    tab.wait_idle()
    assert [f.loaded for f in tab.files] == [True, False, False]

    for index in (1, 2):
        QTest.mouseClick(tab.btn["next"], Qt.MouseButton.LeftButton)
        tab.wait_idle()
        assert tab.current == index
        raw = read_radargram(transect[index])
        shown = tab.state.radargram
        assert [s.name for s in shown.history] == steps and shown.n_traces < raw.n_traces
        assert layer.id in tab.current_layerset()
        processed_picks = tab.current_layerset()[layer.id].picks.copy()
        assert tab.raw_toggle.isEnabled() and not tab.raw_toggle.isChecked()
        click_toggle(tab)
        assert tab.raw_toggle.isChecked()
        back = tab.state.radargram
        assert not back.history and back.n_traces == raw.n_traces
        np.testing.assert_array_equal(back.data, raw.data)
        assert tab.view.current.radargram is back
        picks = tab.current_layerset()[layer.id].picks
        assert picks.size == raw.n_traces and np.mean(picks >= 0) > 0.9
        click_toggle(tab)
        assert tab.state.radargram is shown
        np.testing.assert_array_equal(tab.current_layerset()[layer.id].picks, processed_picks)
