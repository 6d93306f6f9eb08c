"""The large-radargram display draws the visible part at screen resolution, averaging blocks."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QRectF

from alps_app.gui.decimated_image import DecimatedImage, block_mean_rows, halve_traces


def test_halve_traces_averages_pairs_and_keeps_an_odd_last_trace():
    data = np.arange(3 * 7, dtype=np.float32).reshape(3, 7)
    out = halve_traces(data)
    expected = np.stack(
        [
            (data[:, 0] + data[:, 1]) / 2,
            (data[:, 2] + data[:, 3]) / 2,
            (data[:, 4] + data[:, 5]) / 2,
            data[:, 6],
        ],
        axis=1,
    )
    np.testing.assert_allclose(out, expected)


def test_block_mean_rows_with_a_short_last_block():
    data = np.arange(10 * 2, dtype=np.float64).reshape(10, 2)
    out = block_mean_rows(data, 4)
    expected = np.array([data[0:4].mean(0), data[4:8].mean(0), data[8:10].mean(0)])
    np.testing.assert_allclose(out, expected)
    assert block_mean_rows(data, 1) is data


def test_update_keeps_at_most_one_point_per_pixel_and_covers_the_view(qtbot):
    data = np.random.default_rng(0).standard_normal((2048, 8_000), dtype=np.float32)
    image = DecimatedImage(data, x_offset=100)
    view = QRectF(3_000 + 100 - 0.5, 500 - 0.5, 4_000, 1_000)
    image.update(view, pixel_w=4_000 / 1_000, pixel_h=1_000 / 250, levels=(-1.0, 1.0))
    shown = image.item.image
    assert shown.shape[1] <= 1_000 and shown.shape[0] <= 250 + 1
    rect = image.item.mapRectToParent(image.item.boundingRect())
    assert rect.left() <= view.left() + 4 and rect.right() >= view.right() - 4
    assert rect.top() <= view.top() + 4 and rect.bottom() >= view.bottom() - 4
    np.testing.assert_allclose(
        float(shown.mean()), float(data[500:1500, 3000:7000].mean()), atol=1e-3
    )
    image.update(QRectF(-50_000, 0, 10, 10), 1.0, 1.0, (-1.0, 1.0))
    assert not image.item.isVisible()
