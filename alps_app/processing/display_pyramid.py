"""Level-of-detail pyramid of a display image, so a zoomed-out view only slices stored data.

A 4096 x 20,000 radargram has 80 million samples; a screen shows about a million pixels. Level
``(kr, kc)`` of the pyramid is the display image reduced by ``2**kr`` along rows and ``2**kc``
along traces, by halving: each pair of rows (then of traces) becomes the one of larger
magnitude, sign kept (signed peak), so each level value is the peak of its block. A block mean
would cancel the positive and negative lobes of a reflection wavelet (the real 200 MHz GSSI file
has about ten samples per period) and draw thin reflectors as grey; plain subsampling would skip
or alias them. The peak keeps every reflector at its amplitude and polarity. Peaks of noise are
larger than single noise samples, so each level comes with its :meth:`DisplayPyramid.spread`,
by which its colour levels are widened to draw the noise as at full resolution.

The row-reduced levels ``(kr, 0)`` are built when the pyramid is made (together as large as the
image); the others on first use by halving the finest stored level of the same rows, and kept:
a step of pan/zoom slices a stored level. Levels are ``float32`` ``[sample, trace]`` arrays;
:func:`grey_codes` turns a slice into the 8-bit codes the view draws.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True, inline="always")
def _merge(a: float, b: float) -> float:
    """Signed peak of two values: the one of larger magnitude (ties: the first)."""
    return b if abs(b) > abs(a) else a


@njit(cache=True, nogil=True)
def _halve_rows(src: np.ndarray, out: np.ndarray) -> None:
    """``out[i]``: per trace, the one of rows ``2i`` and ``2i + 1`` of larger magnitude."""
    n = src.shape[0]
    for i in range(out.shape[0]):
        r = 2 * i
        if r + 1 < n:
            for c in range(src.shape[1]):
                out[i, c] = _merge(src[r, c], src[r + 1, c])
        else:
            out[i, :] = src[r, :]


@njit(cache=True, nogil=True)
def _halve_traces(src: np.ndarray, out: np.ndarray) -> None:
    """``out[:, j]``: per row, the one of traces ``2j`` and ``2j + 1`` of larger magnitude."""
    n = src.shape[1]
    pairs = n // 2
    for r in range(src.shape[0]):
        for j in range(pairs):
            out[r, j] = _merge(src[r, 2 * j], src[r, 2 * j + 1])
        if n % 2:
            out[r, pairs] = src[r, n - 1]


def halve(data: np.ndarray, axis: int) -> np.ndarray:
    """``data`` (``[sample, trace]``) with each pair of rows (``axis=0``) or traces (``axis=1``)
    reduced to its value of larger magnitude, sign kept (ties: the first); an odd last row or
    trace is kept as it is."""
    src = np.ascontiguousarray(data, dtype=np.float32)
    shape = list(src.shape)
    shape[axis] = -(-shape[axis] // 2)
    out = np.empty(shape, dtype=np.float32)
    if out.size:
        (_halve_rows if axis == 0 else _halve_traces)(src, out)
    return out


@njit(cache=True, nogil=True)
def _codes(block: np.ndarray, lo: float, scale: float, out: np.ndarray) -> None:
    for i in range(block.shape[0]):
        for j in range(block.shape[1]):
            v = (block[i, j] - lo) * scale
            out[i, j] = 0 if not v > 0 else (255 if v >= 255 else np.uint8(v))


def grey_codes(block: np.ndarray, levels: tuple[float, float]) -> np.ndarray:
    """``block`` as 8-bit codes: 0 at ``levels[0]`` (and NaN), 255 at ``levels[1]``, linear and
    clipped between (as :func:`~alps_app.processing.display.grey_levels`, in one pass)."""
    lo, hi = float(levels[0]), float(levels[1])
    out = np.empty(block.shape, dtype=np.uint8)
    if out.size:
        _codes(block, lo, 255.0 / (hi - lo) if hi > lo else 0.0, out)
    return out


STATISTICS_SAMPLES = 20_000
"""At most this many values of a level enter its median magnitude (an even subsample)."""


def _median_magnitude(level: np.ndarray) -> float:
    """Median of ``|level|`` over its finite values (an even subsample of the flat array)."""
    flat = level.reshape(-1)
    sample = np.abs(flat[:: max(1, flat.size // STATISTICS_SAMPLES)])
    sample = sample[np.isfinite(sample)]
    return float(np.median(sample)) if sample.size else 0.0


def level_for(pixel_size: float, top: int) -> int:
    """The pyramid level for screen pixels ``pixel_size`` data points wide: the ``k`` whose
    ``2**k`` is nearest to it on a log scale (0.7 to 1.4 level points per pixel, so the
    drawing keeps about the screen's resolution), clipped to ``0..top``."""
    if not pixel_size > 1.0:
        return 0
    return min(int(np.floor(np.log2(pixel_size) + 0.5)), top)


class DisplayPyramid:
    """The levels of one display image (see the module docstring).

    Parameters
    ----------
    image
        ``[sample, trace]`` display amplitudes (level ``(0, 0)``, kept as ``float32``).
    """

    def __init__(self, image: np.ndarray) -> None:
        base = np.ascontiguousarray(image, dtype=np.float32)
        self.shape: tuple[int, int] = base.shape
        self.top_rows = max(int(np.ceil(np.log2(max(base.shape[0], 1)))), 0)
        self.top_traces = max(int(np.ceil(np.log2(max(base.shape[1], 1)))), 0)
        self._levels: dict[tuple[int, int], np.ndarray] = {(0, 0): base}
        self._spreads: dict[tuple[int, int], float] = {(0, 0): 1.0}
        for kr in range(1, self.top_rows + 1):
            self._levels[(kr, 0)] = halve(self._levels[(kr - 1, 0)], axis=0)

    def spread(self, kr: int, kc: int) -> float:
        """Median magnitude of level ``(kr, kc)`` over that of the image (1 when either is 0).

        The peak of a block of noise is larger than a typical noise sample; drawing a level
        with its colour levels widened by this factor makes the noise look as it does at full
        resolution, while a reflector (a peak well above the noise) stays visible.
        """
        key = (min(max(kr, 0), self.top_rows), min(max(kc, 0), self.top_traces))
        if key not in self._spreads:
            base, level = _median_magnitude(self.image), _median_magnitude(self.level(*key))
            self._spreads[key] = level / base if base > 0 and level > 0 else 1.0
        return self._spreads[key]

    @property
    def image(self) -> np.ndarray:
        """The full-resolution display image (level ``(0, 0)``)."""
        return self._levels[(0, 0)]

    def level(self, kr: int, kc: int) -> np.ndarray:
        """Level ``(kr, kc)`` (clipped to the top levels): rows reduced by ``2**kr``, traces by
        ``2**kc``."""
        key = (min(max(kr, 0), self.top_rows), min(max(kc, 0), self.top_traces))
        kr, kc = key
        if key not in self._levels:
            below = max(k for r, k in self._levels if r == kr and k < kc)
            for k in range(below + 1, kc + 1):
                self._levels[(kr, k)] = halve(self._levels[(kr, k - 1)], axis=1)
        return self._levels[key]
