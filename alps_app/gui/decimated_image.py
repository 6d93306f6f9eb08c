"""Show a large radargram quickly: draw only the visible part of a precomputed level of detail.

A 4096 x 20,000 radargram has 80 million samples, far more than a screen shows. The image item
is given only the rows and traces in view, sliced from the level of the display's
:class:`~alps_app.processing.display_pyramid.DisplayPyramid` that holds about one point per
screen pixel along each axis (signed-peak decimation, so thin reflectors stay visible). The slice
is widened to whole chunks of :data:`CHUNK` level points with one chunk to spare on each side,
so a small pan only moves the image. Each update therefore costs in proportion to the screen
size, not to the file size: one pass turning the slice into 8-bit codes of the colour map.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QRectF

from alps_app.processing.display_pyramid import DisplayPyramid, grey_codes, level_for

CHUNK = 64
"""The drawn slice starts and ends on multiples of this many level points (rows and traces),
with at least one such chunk beyond each edge of the view."""


def _chunked(lo: float, hi: float, step: int, size: int) -> tuple[int, int]:
    """Level indices ``[a, b)`` covering data indices ``lo..hi`` at ``step`` data points per
    level point, widened to whole chunks plus one each side, within ``0..size``."""
    a = int(np.floor(lo / step)) // CHUNK * CHUNK - CHUNK
    b = -(-int(np.ceil(hi / step)) // CHUNK) * CHUNK + CHUNK
    return max(a, 0), min(b, size)


class DecimatedImage:
    """One radargram drawn by an ``ImageItem`` at the resolution of the current view.

    Parameters
    ----------
    pyramid
        Levels of detail of the ``[sample, trace]`` display image.
    x_offset
        Scene x of trace 0 (traces are centred on integer scene coordinates).
    """

    def __init__(self, pyramid: DisplayPyramid, x_offset: int) -> None:
        self.pyramid = pyramid
        self.x_offset = int(x_offset)
        self.n_samples, self.n_traces = pyramid.shape
        self.item = pg.ImageItem(axisOrder="row-major")
        self.item.setZValue(-10)
        self.shown: tuple | None = None

    def update(
        self, view: QRectF, pixel_w: float, pixel_h: float, levels: tuple[float, float]
    ) -> None:
        """Draw the part of the data inside ``view`` (scene units) for pixels of the given size.

        Parameters
        ----------
        view
            Visible scene rectangle (x: transect trace index, y: row).
        pixel_w, pixel_h
            Size of one screen pixel in traces and rows.
        levels
            Amplitudes mapped to the ends of the colour map.
        """
        t0 = float(np.clip(view.left() - self.x_offset + 0.5, 0, self.n_traces))
        t1 = float(np.clip(view.right() - self.x_offset + 0.5, 0, self.n_traces))
        r0 = float(np.clip(view.top() + 0.5, 0, self.n_samples))
        r1 = float(np.clip(view.bottom() + 0.5, 0, self.n_samples))
        if t1 <= t0 or r1 <= r0:
            self.item.setVisible(False)
            self.shown = None
            return
        kr = level_for(pixel_h, self.pyramid.top_rows)
        kc = level_for(pixel_w, self.pyramid.top_traces)
        level = self.pyramid.level(kr, kc)
        sr, sc = 2**kr, 2**kc
        a0, a1 = _chunked(r0, r1, sr, level.shape[0])
        c0, c1 = _chunked(t0, t1, sc, level.shape[1])
        key = (kr, kc, a0, a1, c0, c1, tuple(levels))
        if key != self.shown:
            centre, half = (levels[0] + levels[1]) / 2, (levels[1] - levels[0]) / 2
            half *= self.pyramid.spread(kr, kc)
            codes = grey_codes(level[a0:a1, c0:c1], (centre - half, centre + half))
            self.item.setImage(codes, autoLevels=False, levels=(0, 255))
            # level point i covers data points i*step .. (i+1)*step - 1 (the last one may be
            # shorter: drawn less than a pixel beyond the data, every point in its place)
            width, height = (c1 - c0) * sc, (a1 - a0) * sr
            self.item.setRect(QRectF(self.x_offset + c0 * sc - 0.5, a0 * sr - 0.5, width, height))
            self.shown = key
        self.item.setVisible(True)
