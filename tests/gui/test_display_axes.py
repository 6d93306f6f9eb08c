"""The picking view of a real file: display transform per file, axes that always show numbers."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtGui import QImage, QPainter

from tests.gui.gui_driver import open_first, tab_of


def tick_labels(axis) -> list[str]:
    """The tick label texts the axis draws now (through its real drawing specification)."""
    image = QImage(10, 10, QImage.Format.Format_RGB32)
    painter = QPainter(image)
    try:
        specs = axis.generateDrawSpecs(painter)
    finally:
        painter.end()
    return [] if specs is None else [text for *_rest, text in specs[2]]


def numbers(labels: list[str]) -> list[float]:
    return [float(t) for t in labels if t]


GSSI = ("impdar_gssi", "test_gssi.DZT")


@pytest.fixture
def gssi_tab(qtbot, make_window, shared_data):
    tab = tab_of(make_window())
    open_first(qtbot, tab, [shared_data.joinpath(*GSSI)])
    return tab


def choose(combo, key) -> None:
    combo.setCurrentIndex(combo.findData(key))


@pytest.mark.shared
@pytest.mark.parametrize("y_mode", ["sample", "twtt", "depth"])
@pytest.mark.parametrize("x_mode", ["trace", "distance"])
def test_tick_labels_in_every_mode_and_zoom(
    qtbot, make_window, shared_data, transect, x_mode, y_mode
):
    tab = tab_of(make_window())
    # the real GSSI file was recorded standing still: distance mode uses the sample transect
    open_first(qtbot, tab, [shared_data.joinpath(*GSSI)] if x_mode == "trace" else transect)
    choose(tab.display.combo_x, x_mode)
    choose(tab.display.combo_y, y_mode)
    assert tab.view.x_mode == x_mode
    rg = tab.state.radargram
    surface = float(np.median(tab.state.layerset.ref.surface_rows()))
    for rows, traces in (((0, 2046), (0, 344)), ((280, 400), (100, 160)), ((300, 305), (50, 53))):
        tab.view.getPlotItem().setRange(xRange=traces, yRange=rows, padding=0)
        qtbot.wait(10)
        y = numbers(tick_labels(tab.view.y_axis))
        x = numbers(tick_labels(tab.view.x_axis))
        assert len(y) >= 2 and len(x) >= 2, (rows, traces, y, x)
        # the labels are the values of their mode inside the visible range
        lo, hi = (np.array(rows, float) - (surface if y_mode != "sample" else 0.0)) * (
            {"sample": 1.0, "twtt": rg.sample_interval_ns}.get(
                y_mode, rg.sample_interval_ns * rg.velocity_m_per_ns / 2
            )
        )
        assert all(lo - 1e-6 <= v <= hi + 1e-6 for v in y), (y_mode, y, lo, hi)
        if x_mode == "trace":
            assert all(traces[0] <= v <= traces[1] for v in x)
        else:
            km = rg.distance_m()[list(traces)] / 1000
            assert all(km[0] - 1e-3 <= v <= km[1] + 1e-3 for v in x), (x, km)


@pytest.mark.shared
def test_a_stationary_track_has_no_distance_axis(qtbot, gssi_tab):
    with qtbot.waitSignal(gssi_tab.statusMessage) as blocker:
        choose(gssi_tab.display.combo_x, "distance")
    assert gssi_tab.view.x_mode == "trace" and "stationary" in blocker.args[0]
    assert numbers(tick_labels(gssi_tab.view.x_axis))


@pytest.mark.shared
def test_depth_axis_starts_at_the_surface_not_row_0(qtbot, gssi_tab):
    tab = gssi_tab
    choose(tab.display.combo_y, "twtt")
    tab.view.show_current()
    qtbot.wait(10)
    assert 0.0 in numbers(tick_labels(tab.view.y_axis))
    surface = np.median(tab.state.layerset.ref.surface_rows())
    # the label 0 sits on the direct wave; the ~200 rows of air above it are negative time
    assert tab.view.y_axis.forward(np.array([surface]))[0] == 0.0
    assert tab.view.y_axis.forward(np.array([0.0]))[0] < -200


def test_trace_axis_numbers_each_file_from_0(qtbot, make_window, transect, answers):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:2])
    tab.next_file()
    tab.wait_idle()
    assert len(tab.view.sections) == 2
    n_first = tab.view.sections[0].radargram.n_traces
    tab.view.getPlotItem().setRange(xRange=(n_first - 300, n_first + 300), padding=0)
    qtbot.wait(10)
    shown = numbers(tick_labels(tab.view.x_axis))
    # the first file's own last traces and the second file's own first traces
    assert any(v > n_first - 300 for v in shown) and any(v < 300 for v in shown)
    assert max(shown) < n_first


@pytest.mark.shared
def test_display_transform_is_display_only_and_remembered_per_file(
    qtbot, make_window, shared_data, transect
):
    gssi = shared_data.joinpath(*GSSI)
    tab = tab_of(make_window())
    open_first(qtbot, tab, [gssi])
    raw = tab.state.radargram.data.copy()
    default_levels = tab.view.levels
    choose(tab.display.combo_gain, "none")
    qtbot.wait(10)
    # without the AGC the levels are in counts again (hundreds), not AGC units (about 1)
    assert abs(tab.view.levels[1]) > 100 * abs(default_levels[1])
    assert "σ" in tab.display.levels_label.text()
    np.testing.assert_array_equal(tab.state.radargram.data, raw)
    assert tab.state.layerset.radargram.data is tab.state.radargram.data
    open_first(qtbot, tab, transect[:1])
    assert tab.display.transform().gain == "agc"  # a file never shown gets the default
    open_first(qtbot, tab, [gssi])
    assert tab.display.transform().gain == "none"  # the GSSI file keeps its own
