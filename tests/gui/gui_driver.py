"""Drive the picking tab like a user: clicks and drags at data coordinates, sample truth."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PySide6.QtCore import QPoint, Qt
from PySide6.QtTest import QTest

from alps_app.sample_truth import read_truth

SEED_TRACE = 500
LAYER = 1
"""Layer L01 of the sample: resolvable, isolated, near the top."""


def truth_rows(path: Path, layer_id: int) -> np.ndarray:
    """True row of ``layer_id`` at every trace of the sample file ``path``."""
    return read_truth(path).rows[layer_id]


def tab_of(window):
    return window.tab("picking")


def open_first(qtbot, tab, files) -> None:
    assert tab.open_files(files, wait=True)
    assert tab.state is not None and tab.state.loaded
    qtbot.wait(50)  # let the plot lay out its axes before clicking on it


def widget_pos(tab, trace: float, row: float) -> QPoint:
    return tab.view.data_to_widget(trace + tab.current_offset(), row)


def click(
    qtbot, tab, trace, row, button=Qt.MouseButton.LeftButton, mod=Qt.KeyboardModifier.NoModifier
) -> int:
    """Click at data point (trace, row); returns the row under the mouse at that moment. A
    new layer (Add Layer mode) traced in a worker has landed when this returns."""
    landed = row_at(tab, trace, row)
    QTest.mouseClick(tab.view.viewport(), button, mod, widget_pos(tab, trace, row))
    qtbot.wait(5)
    qtbot.waitUntil(lambda: not tab.new_layers.busy, timeout=60_000)
    return landed


def drag(qtbot, tab, start, end, steps: int = 6) -> None:
    """Press at ``start`` (trace, row), move to ``end`` in steps, release: a real mouse drag."""
    vp = tab.view.viewport()
    p0, p1 = widget_pos(tab, *start), widget_pos(tab, *end)
    QTest.mousePress(vp, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, p0)
    for i in range(1, steps + 1):
        QTest.mouseMove(vp, p0 + (p1 - p0) * (i / steps))
        qtbot.wait(5)
    QTest.mouseRelease(vp, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, p1)
    qtbot.wait(5)


def row_at(tab, trace, row) -> int:
    """The row a click at (trace, row) lands on, after the round trip through screen pixels."""
    scene = tab.view.mapToScene(widget_pos(tab, trace, row))
    return int(round(tab.view.viewbox.mapSceneToView(scene).y()))


def seed_by_click(qtbot, tab, files, layer=LAYER, trace=SEED_TRACE):
    tab.set_mode("add")
    truth = truth_rows(files[tab.current], layer)
    clicked = click(qtbot, tab, trace, truth[trace])
    layerset = tab.current_layerset()
    assert len(layerset) >= 1
    new = layerset[layerset.ids[-1]]
    # the click snaps to the strongest crest within a few screen pixels
    (seed_trace, seed_row), radius = new.seeds[0], tab.interaction.snap_radius()
    assert seed_trace == trace and abs(seed_row - clicked) <= radius
    return new, truth


def assert_undo_redo(tab, layerset, before, message: str) -> None:
    """Ctrl+Z in the view restores the layers' snapshot ``before`` exactly (``message`` if
    not), and Ctrl+Y the state undone."""
    done = layerset.snapshot()
    QTest.keyClick(tab.view, Qt.Key.Key_Z, Qt.KeyboardModifier.ControlModifier)
    assert layerset.snapshot() == before, message
    QTest.keyClick(tab.view, Qt.Key.Key_Y, Qt.KeyboardModifier.ControlModifier)
    assert layerset.snapshot() == done
