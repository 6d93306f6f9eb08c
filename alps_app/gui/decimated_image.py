"""Show a large radargram quickly: draw only the visible part, reduced to screen resolution.

A 4096 x 20,000 radargram has 80 million samples, far more than a screen shows. The image item
is given only the traces and rows in view, averaged in blocks so that at most
:data:`OVERSAMPLE` data points fall on each screen pixel. Along traces the averages come from a
pyramid of 2x reductions built on first use; along rows the visible slice is averaged on the fly.
Each update therefore costs in proportion to the screen size, not to the file size.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QRectF

OVERSAMPLE = 1
"""Data points kept per screen pixel along each axis (at most; blocks are averaged down to it)."""

ROW_CHUNK = 256
"""Rows processed at a time when halving (keeps the strided reads in cache)."""


def halve_traces(data: np.ndarray) -> np.ndarray:
    """Average neighbouring pairs of traces (columns); an odd last trace is kept as it is."""
    pairs = data.shape[1] // 2
    out = np.empty((data.shape[0], -(-data.shape[1] // 2)), dtype=data.dtype)
    for r in range(0, data.shape[0], ROW_CHUNK):
        rows = slice(r, r + ROW_CHUNK)
        even, odd = data[rows, 0 : 2 * pairs : 2], data[rows, 1 : 2 * pairs : 2]
        target = out[rows, :pairs]
        np.add(even, odd, out=target)
        target *= 0.5
    if data.shape[1] % 2:
        out[:, -1] = data[:, -1]
    return out


def block_mean_rows(data: np.ndarray, factor: int) -> np.ndarray:
    """Average blocks of ``factor`` rows (the last block may be shorter)."""
    if factor <= 1:
        return data
    full = data.shape[0] // factor
    head = data[: full * factor].reshape(full, factor, data.shape[1]).mean(axis=1)
    if data.shape[0] % factor == 0:
        return head
    tail = data[full * factor :].mean(axis=0, keepdims=True)
    return np.concatenate([head, tail])


class DecimatedImage:
    """One radargram drawn by an ``ImageItem`` at the resolution of the current view.

    Parameters
    ----------
    data
        ``[sample, trace]`` amplitudes.
    x_offset
        Scene x of trace 0 (traces are centred on integer scene coordinates).
    """

    def __init__(self, data: np.ndarray, x_offset: int) -> None:
        self.levels_of_detail: list[np.ndarray] = [np.asarray(data, dtype=np.float32)]
        self.x_offset = int(x_offset)
        self.n_samples, self.n_traces = data.shape
        self.item = pg.ImageItem(axisOrder="row-major")
        self.item.setZValue(-10)
        self.shown: tuple[int, int, int, int, int, int] | None = None

    def _level(self, k: int) -> np.ndarray:
        while len(self.levels_of_detail) <= k:
            self.levels_of_detail.append(halve_traces(self.levels_of_detail[-1]))
        return self.levels_of_detail[k]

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
        t0 = int(np.clip(np.floor(view.left() - self.x_offset + 0.5), 0, self.n_traces))
        t1 = int(np.clip(np.ceil(view.right() - self.x_offset + 0.5), 0, self.n_traces))
        r0 = int(np.clip(np.floor(view.top() + 0.5), 0, self.n_samples))
        r1 = int(np.clip(np.ceil(view.bottom() + 0.5), 0, self.n_samples))
        if t1 <= t0 or r1 <= r0:
            self.item.setVisible(False)
            self.shown = None
            return
        k = int(np.ceil(np.log2(max(pixel_w / OVERSAMPLE, 1.0))))
        k = min(k, int(np.ceil(np.log2(self.n_traces))))
        fy = max(1, int(pixel_h / OVERSAMPLE))
        step = 2**k
        c0, c1 = t0 // step, -(-t1 // step)
        r0 = (r0 // fy) * fy
        key = (k, c0, c1, r0, r1, fy)
        if key != self.shown:
            level = self._level(k)
            c1 = min(c1, level.shape[1])
            block = block_mean_rows(level[r0:r1, c0:c1], fy)
            self.item.setImage(block, autoLevels=False, levels=levels)
            width = min(c1 * step, self.n_traces) - c0 * step
            self.item.setRect(QRectF(self.x_offset + c0 * step - 0.5, r0 - 0.5, width, r1 - r0))
            self.shown = key
        self.item.setVisible(True)
