"""Processing keeps the layers, is undone with Ctrl+Z, and the raw/processed toggle."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPoint, Qt
from PySide6.QtTest import QTest

from tests.gui.gui_driver import open_first, seed_by_click, tab_of


def click_toggle(tab) -> None:
    """Click the check box on its box (the left end), as a user does."""
    box = tab.raw_toggle
    QTest.mouseClick(box, Qt.MouseButton.LeftButton, pos=QPoint(8, box.height() // 2))


def test_processing_keeps_layers_undo_and_raw_processed_toggle(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    raw = tab.state.radargram
    layer, _ = seed_by_click(qtbot, tab, transect)
    raw_picks = layer.picks.copy()
    with qtbot.waitSignal(tab.statusMessage, timeout=60_000) as said:
        assert tab.process("default")
        tab.wait_idle()
    processed = tab.state.radargram
    assert processed.n_traces < raw.n_traces and processed.history
    # the status says what changed
    assert f"{raw.n_traces} traces -> {processed.n_traces} traces" in said.args[0]
    assert "m spacing" in said.args[0]
    # the layer is still there, on the processed traces: each processed trace's pick is the
    # raw pick at the traces it was averaged from, moved by the rows time zero removed
    kept = tab.current_layerset()[layer.id]
    shift = raw.first_sample - processed.first_sample
    positions = np.rint(processed.source_trace).astype(int)
    ok = kept.picks >= 0
    assert ok.mean() > 0.9
    np.testing.assert_allclose(kept.picks[ok], raw_picks[positions[ok]] + shift, atol=3)

    QTest.keyClick(tab.view, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert tab.state.radargram is raw and not tab.state.radargram.history
    np.testing.assert_array_equal(tab.current_layerset()[layer.id].picks, raw_picks)
    assert tab.view.sections[0].radargram is raw
    QTest.keyClick(
        tab.view,
        Qt.Key.Key_Z,
        Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier,
    )
    assert tab.state.radargram is processed

    assert tab.raw_toggle.isEnabled() and not tab.raw_toggle.isChecked()
    click_toggle(tab)
    assert tab.state.radargram is raw and tab.raw_toggle.isChecked()
    back = tab.current_layerset()[layer.id].picks
    valid = (back >= 0) & (raw_picks >= 0)
    assert valid.mean() > 0.9
    # back through the stacking: the layer lands on its rows, apart from single-trace jumps
    error = np.abs(back[valid] - raw_picks[valid])
    assert np.median(error) <= 1 and np.mean(error <= 4) > 0.99
    click_toggle(tab)
    assert tab.state.radargram is processed and not tab.raw_toggle.isChecked()
    assert tab.current_layerset()[layer.id].name == layer.name
