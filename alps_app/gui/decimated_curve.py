"""Draw long lines (layers, the surface) quickly: only the visible part, at screen resolution.

A layer of a 20,000-trace file has 20,000 points; drawn whole with a 2-pixel pen, Qt's stroker
takes about 100 ms per repaint, several layers far more. A screen shows about a thousand columns,
so each line is drawn as the minimum and maximum of its rows over blocks of traces one or two
pixels wide (a vertical stroke per block, so no peak is lost), and only near the visible traces.
Blocks are aligned to multiples of their width (a power of two), so panning does not make the
line shimmer.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QRectF

CHUNK_BLOCKS = 32
"""The drawn range starts and ends on multiples of this many blocks, with at least one such
chunk beyond each edge of the view: a small pan redraws nothing."""


def block_width(pixel_w: float) -> int:
    """Traces per block for screen pixels ``pixel_w`` traces wide: the smallest power of two
    not below it (1 when zoomed in to a trace per pixel or more), so a block is one or two
    pixels wide."""
    return 1 if pixel_w <= 1.0 else 2 ** int(np.ceil(np.log2(pixel_w)))


def envelope(y: np.ndarray, t0: int, t1: int, step: int) -> tuple[np.ndarray, np.ndarray]:
    """Index and value of the line ``y`` (NaN: no point) over ``t0..t1`` (exclusive), reduced
    to the minimum and the maximum of each block of ``step`` values.

    Blocks start at multiples of ``step``; a block's two points sit at its centre. A block with
    no finite value is NaN (a gap). With ``step`` 1 the values are returned as they are.
    """
    t0, t1 = max(int(t0), 0), min(int(t1), y.size)
    if t1 <= t0:
        return np.zeros(0), np.zeros(0)
    if step <= 1:
        return np.arange(t0, t1, dtype=float), np.asarray(y[t0:t1], dtype=float)
    b0 = (t0 // step) * step
    n_blocks = -(-(t1 - b0) // step)
    segment = np.full(n_blocks * step, np.nan)
    part = y[b0 : b0 + n_blocks * step]
    segment[: part.size] = part
    blocks = segment.reshape(n_blocks, step)
    low, high = np.fmin.reduce(blocks, axis=1), np.fmax.reduce(blocks, axis=1)
    centre = b0 + step * np.arange(n_blocks) + (step - 1) / 2.0
    return np.repeat(centre, 2), np.column_stack([low, high]).ravel()


def thin_indices(indices: np.ndarray, step: int) -> np.ndarray:
    """The first of ``indices`` (sorted) in each block of ``step`` traces: one marker per
    block is all a screen pixel can show."""
    if step <= 1 or indices.size == 0:
        return indices
    _, first = np.unique(indices // step, return_index=True)
    return indices[first]


class DecimatedCurve:
    """One line of ``y`` values (NaN: none) at scene x ``x_offset + index``, drawn by a
    ``PlotCurveItem`` at the resolution of the view.

    Parameters
    ----------
    z
        Stacking order of the item.
    """

    def __init__(self, z: float) -> None:
        self.item = pg.PlotCurveItem(connect="finite")
        self.item.setZValue(z)
        self.x_offset = 0
        self.y = np.zeros(0)
        self._shown: tuple[int, int, int] | None = None

    def set_data(self, x_offset: int, y: np.ndarray) -> None:
        """Replace the line (rows, NaN where there is no point); redrawn on the next update."""
        self.x_offset = int(x_offset)
        self.y = np.asarray(y, dtype=float)
        self._shown = None

    def update(self, view: QRectF, pixel_w: float) -> tuple[int, int, int]:
        """Draw the part of the line inside ``view`` (scene units) for pixels ``pixel_w``
        traces wide; does nothing when that part is already drawn. Returns the block width
        and the range of indices drawn (``t0``, ``t1`` exclusive)."""
        step = block_width(pixel_w)
        chunk = CHUNK_BLOCKS * step
        t0 = (int(np.floor(view.left())) - self.x_offset) // chunk * chunk - chunk
        t1 = (int(np.ceil(view.right())) - self.x_offset) // chunk * chunk + 2 * chunk
        t0, t1 = max(t0, 0), min(t1, self.y.size)
        key = (step, t0, t1)
        if key != self._shown:
            x, y = envelope(self.y, t0, t1, step)
            self.item.setData(x + self.x_offset, y, connect="finite")
            self._shown = key
        return key
