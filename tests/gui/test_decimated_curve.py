"""Long layer lines are drawn at screen resolution, and only the layers that changed are redrawn."""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QRectF

from alps_app.gui.decimated_curve import DecimatedCurve, block_width, envelope, thin_indices
from alps_app.gui.layer_drawing import LayerDrawing, ReviewMarks
from alps_app.gui.layer_table import COLUMNS, LayerTableModel
from alps_app.gui.radargram_view import LayerCurve
from alps_app.picking.commands import MovePoint
from alps_app.picking.layers import Layer, LayerSet, RadargramRef

NAN = np.nan


def test_block_width_is_a_power_of_two_of_one_or_two_pixels():
    assert block_width(0.3) == 1 and block_width(1.0) == 1
    assert block_width(1.5) == 2 and block_width(18.2) == 32 and block_width(32.0) == 32


def test_envelope_keeps_the_extremes_of_each_block_and_the_gaps():
    y = np.array([0.0, 5.0, NAN, NAN, 3.0, 1.0, 7.0])
    x, v = envelope(y, 0, 7, 2)
    np.testing.assert_allclose(x, [0.5, 0.5, 2.5, 2.5, 4.5, 4.5, 6.5, 6.5])
    np.testing.assert_allclose(v, [0, 5, NAN, NAN, 1, 3, 7, 7])
    x, v = envelope(y, 3, 6, 2)  # blocks start at multiples of the step
    np.testing.assert_allclose(x, [2.5, 2.5, 4.5, 4.5])
    x, v = envelope(y, 1, 4, 1)
    np.testing.assert_allclose(v, [5, NAN, NAN])


def test_a_one_trace_spike_survives_the_reduction():
    y = np.full(20_000, 300.0)
    y[12_345] = 280.0
    _, v = envelope(y, 0, y.size, 32)
    assert v.size == 2 * 625 and v.min() == 280.0


def test_thin_indices_keeps_one_marker_per_block():
    idx = np.array([0, 1, 3, 8, 9, 30])
    np.testing.assert_array_equal(thin_indices(idx, 8), [0, 8, 30])
    np.testing.assert_array_equal(thin_indices(idx, 1), idx)


def test_curve_draws_at_most_two_points_per_pixel_near_the_view(qtbot):
    y = 1_000 + 50 * np.sin(np.arange(20_000) / 300.0)
    curve = DecimatedCurve(z=5)
    curve.set_data(100, y)
    step, t0, t1 = curve.update(QRectF(100 + 5_000, 0, 10_000, 4096), pixel_w=10_000 / 1_000)
    x, v = curve.item.getData()
    assert step == 16 and x.size <= 2 * (10_000 / 8 + 3 * 32 * 16 / 8)
    assert x.min() <= 100 + 5_000 and x.max() >= 100 + 15_000
    assert v.min() >= y.min() - 1e-9 and v.max() <= y.max() + 1e-9
    before = curve.item.getData()[0]
    assert curve.update(QRectF(100 + 5_010, 0, 10_000, 4096), 10.0) == (step, t0, t1)
    assert curve.item.getData()[0] is before  # a small pan draws nothing new


def _curve(key, picks, color=(255, 0, 0), highlighted=False):
    low = np.zeros(picks.size, bool)
    low[::1000] = True
    return LayerCurve(key, "L", color, np.arange(picks.size), picks, low, True, highlighted)


def test_only_the_changed_layer_is_redrawn(qtbot):
    widget = pg.PlotWidget()
    qtbot.addWidget(widget)
    drawing = LayerDrawing(widget.addItem, widget.removeItem)
    picks = [np.full(20_000, 100 * (i + 1), np.int64) for i in range(3)]
    drawing.set_layers([_curve(i, p) for i, p in enumerate(picks)])
    drawing.update(QRectF(0, 0, 20_000, 4096), 20.0)
    data = {i: drawing.curve_item(i).getData()[1] for i in range(3)}
    picks[1][10_000] = 170
    drawing.set_layers([_curve(i, p) for i, p in enumerate(picks)])
    assert drawing.curve_item(0).getData()[1] is data[0]
    assert drawing.curve_item(2).getData()[1] is data[2]
    assert drawing.curve_item(1).getData()[1].max() == 200  # the block holding trace 10,000
    drawing.set_layers([_curve(0, picks[0]), _curve(2, picks[2], highlighted=True)])
    assert drawing.curve_item(1) is None
    assert drawing.curve_item(2).opts["pen"].width() == 4


def test_table_rows_of_a_drag_are_re_read_once_per_interval(qtbot):
    layerset = LayerSet(RadargramRef(source="x.DZT", n_traces=50, n_samples=100))
    layerset.insert(Layer(id=1, picks=np.full(50, 40)))
    model = LayerTableModel(lambda command: None)
    model.set_layerset(layerset)
    layerset.layer_changed.connect(model.layers_changed)
    changes = []
    model.dataChanged.connect(lambda a, b: changes.append((a.row(), b.column())))
    for row in range(41, 46):  # five mouse steps of one drag
        layerset.write_traces(1, np.array([10]), np.array([row]), np.array([NAN]), np.zeros(1))
    assert changes == []
    qtbot.waitUntil(lambda: changes == [(0, len(COLUMNS) - 1)], timeout=2_000)
    MovePoint(layerset, 1, 10, 20).do()
    qtbot.waitUntil(lambda: len(changes) == 2, timeout=2_000)


def test_review_marks_keep_the_rectangle_a_plain_scatter_has_through_data_and_zoom(qtbot):
    """The kept rectangle of the low-confidence markers is the one pyqtgraph's scatter computes,
    after new points and after a zoom that changes the size of a pixel in data units."""
    plot = pg.PlotWidget()
    qtbot.addWidget(plot)
    plot.resize(600, 400)
    plot.show()
    marks, plain = ReviewMarks(), pg.ScatterPlotItem(symbol="o", size=4)
    for item in (marks, plain):
        plot.addItem(item)

    def same_rectangle() -> None:
        kept, fresh = marks.boundingRect(), plain.boundingRect()
        for a, b in ((kept.left(), fresh.left()), (kept.right(), fresh.right())):
            assert a == b
        assert kept.top() == fresh.top() and kept.bottom() == fresh.bottom()

    for x, y, view in (([10, 20], [5, 6], (0, 100)), ([30, 900], [1, 40], (0, 5000))):
        for item in (marks, plain):
            item.setData(np.array(x, float), np.array(y, float), pen=pg.mkPen("r"))
        plot.setXRange(*view, padding=0)
        qtbot.wait(10)
        same_rectangle()
        assert marks.boundingRect().right() > x[-1]  # the pixel padding is added
        plot.setXRange(view[0], view[1] / 10, padding=0)  # a zoom: a pixel is 10x narrower
        qtbot.wait(10)
        same_rectangle()
