"""Seeding at a typed depth or two-way time (an ice-core tie) from under the layer table: the
layer starts on the reflector there, through the session's depth model."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from alps_app.depth import ConstantPermittivity
from tests.gui.gui_driver import LAYER, open_first, tab_of, truth_rows


def _type(spin, text: str) -> None:
    spin.setFocus()
    spin.selectAll()
    QTest.keyClicks(spin, text)
    QTest.keyClick(spin, Qt.Key.Key_Tab)


def test_seed_at_a_typed_depth_and_time(qtbot, make_window, transect, answers):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    control = tab.typed_seed
    layerset = tab.current_layerset()
    assert control.isEnabled() and control.spin_trace.maximum() == layerset.n_traces - 1
    trace, truth = 700, int(truth_rows(transect[0], LAYER)[700])
    # the tie: the true reflector 0.05 m (3 samples) off, through the session depth model
    tab.set_depth_model(ConstantPermittivity(3.2))
    depth = float(layerset.depth_m(np.array([truth]), np.array([trace]))[0])
    _type(control.spin_trace, str(trace))
    control.combo_unit.setCurrentIndex(control.combo_unit.findData("depth"))
    _type(control.spin_value, f"{depth - 0.05:.3f}")
    QTest.mouseClick(control.button, Qt.MouseButton.LeftButton)
    tab.wait_idle()  # traced in a worker on a large file

    assert len(layerset) == 1
    layer = layerset[layerset.ids[0]]
    assert layer.seeds[0][0] == trace and abs(layer.seeds[0][1] - truth) <= 1
    on_truth = np.abs(layer.picks - truth_rows(transect[0], LAYER)) <= 2
    assert np.mean(on_truth) >= 0.95
    assert layer.name.endswith(f"({control.spin_value.value():g} m at trace 700)")
    tab.state.stack.undo()
    assert len(layerset) == 0

    # the same reflector by its two-way time below the surface, in ns
    twtt = float(layerset.ref.twtt_below_surface_ns(np.array([truth + 2]), np.array([trace]))[0])
    control.combo_unit.setCurrentIndex(control.combo_unit.findData("twtt"))
    assert control.spin_value.suffix() == " ns"
    _type(control.spin_value, f"{twtt:.2f}")
    QTest.mouseClick(control.button, Qt.MouseButton.LeftButton)
    tab.wait_idle()  # traced in a worker on a large file
    layer = layerset[layerset.ids[0]]
    assert abs(layer.seeds[0][1] - truth) <= 1

    # a depth below the radargram is refused with a message, nothing changes
    _type(control.spin_value, "99999")
    control.combo_unit.setCurrentIndex(control.combo_unit.findData("depth"))
    QTest.mouseClick(control.button, Qt.MouseButton.LeftButton)
    tab.wait_idle()  # traced in a worker on a large file
    assert len(layerset) == 1 and "outside" in answers["errors"][-1]
