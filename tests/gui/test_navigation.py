"""Navigation with real events: box zoom, fit, mode keys, the status line, a 1366 x 768 screen."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QAbstractButton, QComboBox, QDoubleSpinBox, QSpinBox

from alps_app.gui.interaction import Mode
from alps_app.gui.navigation import MODE_SHORTCUTS
from tests.gui.gui_driver import drag, open_first, tab_of, widget_pos
from tests.gui.test_display_axes import numbers, tick_labels


def test_box_zoom_and_home(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    QTest.keyClick(tab.view, Qt.Key.Key_Z)
    drag(qtbot, tab, (200, 400), (400, 900))
    (x0, x1), (y0, y1) = tab.view.viewbox.viewRange()
    assert x0 == pytest.approx(200, abs=6) and x1 == pytest.approx(400, abs=6)
    assert y0 == pytest.approx(400, abs=12) and y1 == pytest.approx(900, abs=12)
    # the zoom box is one shot: the next drag pans
    drag(qtbot, tab, (300, 600), (350, 600))
    (p0, p1), _ = tab.view.viewbox.viewRange()
    assert p1 - p0 == pytest.approx(x1 - x0, rel=0.02) and p0 < x0
    QTest.keyClick(tab.view, Qt.Key.Key_Home)
    rg = tab.state.radargram
    (x0, x1), (y0, y1) = tab.view.viewbox.viewRange()
    assert (x0, x1) == pytest.approx((-0.5, rg.n_traces - 0.5))
    assert (y0, y1) == pytest.approx((-0.5, rg.n_samples - 0.5))


def test_fit_width_keeps_the_vertical_zoom(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    tab.view.getPlotItem().setRange(xRange=(10, 50), yRange=(100, 200), padding=0)
    QTest.keyClick(tab.view, Qt.Key.Key_Home, Qt.KeyboardModifier.ControlModifier)
    (x0, x1), (y0, y1) = tab.view.viewbox.viewRange()
    assert (x0, x1) == pytest.approx((-0.5, tab.state.radargram.n_traces - 0.5))
    assert (y0, y1) == pytest.approx((100, 200))


@pytest.mark.parametrize("mode", list(MODE_SHORTCUTS))
def test_each_mode_has_its_key_and_says_so(qtbot, make_window, transect, mode):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    start = Mode.SMOOTH if mode == Mode.VIEW else Mode.VIEW
    tab.set_mode(start)
    key = MODE_SHORTCUTS[mode]
    QTest.keyClick(tab.view, getattr(Qt.Key, f"Key_{key}"))
    assert tab.interaction.mode == mode
    assert f"({key})" in tab.mode_actions[mode].toolTip()


def test_buttons_show_their_keys_and_help_lists_them(qtbot, make_window, transect, answers):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    assert "(P)" in tab.btn["move"].toolTip()
    tab.btn["move"].click()
    assert tab.interaction.mode == Mode.MOVE
    shown = []
    answers_inform = tab.show_shortcuts.__globals__["dialogs"]
    original = answers_inform.inform
    answers_inform.inform = lambda parent, title, text: shown.append(text)
    try:
        tab.act_shortcuts.trigger()
    finally:
        answers_inform.inform = original
    for key in [*MODE_SHORTCUTS.values(), "Home", "Z"]:
        assert f"<b>{key}</b>" in shown[0]


def test_status_line_keeps_the_last_action(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    tab.say("Layers saved to somewhere.h5")
    with qtbot.waitSignal(tab.statusMessage, timeout=2000) as blocker:
        QTest.mouseMove(tab.view.viewport(), widget_pos(tab, 300, 500))
    text = blocker.args[0]
    assert "trace 300" in text and "Layers saved to somewhere.h5" in text


def test_window_at_1366x768_shows_every_control(qtbot, make_window, transect):
    window = make_window()
    tab = tab_of(window)
    open_first(qtbot, tab, transect[:1])
    window.resize(1366, 768)
    qtbot.wait(50)
    assert window.width() <= 1366 and window.height() <= 768
    assert tab.view.height() > 300 and tab.view.width() > 700
    scroll = tab.display.parentWidget().parentWidget().parentWidget()
    controls = [
        w
        for kind in (QAbstractButton, QComboBox, QSpinBox, QDoubleSpinBox)
        for w in scroll.widget().findChildren(kind)
        if w.isVisibleTo(scroll.widget())
    ]
    assert len(controls) > 20
    for w in controls:
        scroll.ensureWidgetVisible(w)
        qtbot.wait(1)
        assert not w.visibleRegion().isEmpty(), w.text() if hasattr(w, "text") else w


def test_map_labels_true_longitudes(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    lon = tab.state.radargram.lon
    labels = numbers(tick_labels(tab.map.lon_axis))
    assert labels
    # every label lies within the plotted longitudes (not lon x cos(lat), which is far off)
    span = np.nanmax(lon) - np.nanmin(lon)
    assert all(np.nanmin(lon) - span <= v <= np.nanmax(lon) + span for v in labels)
