"""The large-radargram display slices the pyramid level of about one point per screen pixel."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QRectF

from alps_app.gui.decimated_image import DecimatedImage
from alps_app.processing.display_pyramid import DisplayPyramid, grey_codes


def test_update_draws_the_level_of_the_pixel_size_over_the_view(qtbot):
    data = np.random.default_rng(0).standard_normal((2048, 8_000), dtype=np.float32)
    pyramid = DisplayPyramid(data)
    image = DecimatedImage(pyramid, x_offset=100)
    view = QRectF(3_000 + 100 - 0.5, 500 - 0.5, 4_000, 1_000)
    # 4 traces and 4 rows per pixel: level (2, 2), sliced in whole chunks around the view
    image.update(view, pixel_w=4_000 / 1_000, pixel_h=1_000 / 250, levels=(-1.0, 1.0))
    shown = image.item.image
    assert shown.dtype == np.uint8
    # at most two chunks of alignment and one spare chunk on each side
    assert shown.shape[1] <= 1_000 + 4 * 64 and shown.shape[0] <= 250 + 4 * 64
    rect = image.item.mapRectToParent(image.item.boundingRect())
    assert rect.left() <= view.left() and rect.right() >= view.right()
    assert rect.top() <= view.top() and rect.bottom() >= view.bottom()
    # the drawn codes are those of level (2, 2) at its spread-widened levels, in their place
    a0, c0 = round((rect.top() + 0.5) / 4), round((rect.left() - 100 + 0.5) / 4)
    half = pyramid.spread(2, 2)
    level = pyramid.level(2, 2)[a0 : a0 + shown.shape[0], c0 : c0 + shown.shape[1]]
    np.testing.assert_array_equal(shown, grey_codes(level, (-half, half)))
    assert rect.width() == 4 * shown.shape[1] and rect.height() == 4 * shown.shape[0]
    # a small pan inside the drawn chunks moves nothing
    before = image.shown
    image.update(view.translated(40, 0), 4.0, 4.0, (-1.0, 1.0))
    assert image.shown == before
    image.update(QRectF(-50_000, 0, 10, 10), 1.0, 1.0, (-1.0, 1.0))
    assert not image.item.isVisible()
