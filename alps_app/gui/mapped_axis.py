"""An axis that labels scene coordinates in a display unit, one mapping per stretch of the scene
(each file of a transect numbered by its own traces; time or depth below the surface)."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import pyqtgraph as pg

Mapping = Callable[[np.ndarray], np.ndarray]
Segment = tuple[float, float, Mapping, Mapping]
"""A stretch ``[start, end)`` of scene coordinates with its own mapping to display units and
back."""


class MappedAxis(pg.AxisItem):
    """An axis whose ticks are placed and labelled in a display unit mapped from scene units.

    The scene is cut into segments (one per file for the file's own trace numbering), each
    with a monotonically increasing ``forward`` (scene -> display) and ``inverse`` mapping.
    Ticks are chosen at round display values within every visible segment. The view range may
    arrive in either order (an inverted axis hands it over as (max, min)).
    """

    def __init__(self, orientation: str, **kwargs) -> None:
        super().__init__(orientation, **kwargs)
        self._segments: list[Segment] = []
        self.enableAutoSIPrefix(False)

    def set_mapping(self, forward: Mapping | None, inverse: Mapping | None) -> None:
        """Use ``forward``/``inverse`` to convert scene <-> display units (None: identity)."""
        if forward is None or inverse is None:
            self.set_segments([])
        else:
            self.set_segments([(-np.inf, np.inf, forward, inverse)])

    def set_segments(self, segments: Sequence[Segment]) -> None:
        """Label each scene stretch with its own mapping (empty: scene units as they are)."""
        self._segments = list(segments)
        self.picture = None
        self.update()

    def tickValues(self, minVal: float, maxVal: float, size: float):
        lo_view, hi_view = sorted((float(minVal), float(maxVal)))
        if not self._segments:
            return super().tickValues(lo_view, hi_view, size)
        merged: dict[int, tuple[float, list[float]]] = {}
        for start, end, forward, inverse in self._segments:
            a, b = max(lo_view, start), min(hi_view, end)
            if not b > a:
                continue
            lo, hi = (float(v) for v in forward(np.array([a, b], dtype=float)))
            if not (np.isfinite(lo) and np.isfinite(hi)) or hi <= lo:
                continue
            # spacing from the whole view, so that every segment gets the same one
            span = (hi - lo) * (hi_view - lo_view) / (b - a)
            for i, (spacing, _values) in enumerate(super().tickValues(0.0, span, size)):
                first = np.ceil(lo / spacing - 1e-9) * spacing
                values = np.arange(first, hi + spacing * 1e-9, spacing)
                scene = np.asarray(inverse(values), dtype=float)
                scene = scene[(scene >= a) & (scene <= b)]
                merged.setdefault(i, (spacing, []))[1].extend(float(v) for v in scene)
        return [merged[i] for i in sorted(merged)]

    def generateDrawSpecs(self, p):
        """pyqtgraph's drawing of the axis, without labels that would overlap one already
        placed (major ticks first): long labels on a short axis never run together."""
        specs = super().generateDrawSpecs(p)
        if specs is None:
            return specs
        axis_spec, tick_specs, text_specs = specs
        return axis_spec, tick_specs, without_overlaps(text_specs)

    def _forward_of(self, value: float) -> Mapping | None:
        for start, end, forward, _inverse in self._segments:
            if start <= value < end:
                return forward
        return self._segments[-1][2] if self._segments else None

    def forward(self, values: np.ndarray) -> np.ndarray:
        """Display values of scene coordinates ``values`` (each through its segment)."""
        out = []
        for v in np.asarray(values, dtype=float).ravel():
            mapping = self._forward_of(float(v))
            out.append(v if mapping is None else float(mapping(np.array([v]))[0]))
        return np.asarray(out)

    def inverse(self, shown: np.ndarray) -> np.ndarray:
        """Scene coordinates of display values (through the first segment's mapping)."""
        shown = np.asarray(shown, dtype=float)
        return shown if not self._segments else np.asarray(self._segments[0][3](shown), float)

    def tickStrings(self, values, scale, spacing):
        if not self._segments or not len(values):
            return super().tickStrings(values, scale, spacing)
        shown_values = self.forward(values)
        step = shown_spacing(shown_values)
        decimals = int(max(0, np.ceil(-np.log10(max(step, 1e-12)) - 1e-9)))
        rounded = np.round(shown_values, decimals) + 0.0  # no "-0"
        return ["" if not np.isfinite(v) else f"{v:.{decimals}f}" for v in rounded]


def shown_spacing(values: np.ndarray) -> float:
    """Smallest gap between distinct tick values (1 when there are fewer than two)."""
    distinct = np.unique(np.round(values[np.isfinite(values)], 9))
    gaps = np.diff(distinct)
    gaps = gaps[gaps > 0]
    return float(gaps.min()) if gaps.size else 1.0


LABEL_GAP_PX = 4.0
"""Least free space between two tick labels."""


def without_overlaps(text_specs: list) -> list:
    """The ``(rect, flags, text)`` label specs, in order, leaving out every label whose rectangle
    (grown by :data:`LABEL_GAP_PX`) meets one kept before it."""
    kept: list = []
    for spec in text_specs:
        rect = spec[0]
        grown = rect.adjusted(
            -LABEL_GAP_PX / 2, -LABEL_GAP_PX / 2, LABEL_GAP_PX / 2, LABEL_GAP_PX / 2
        )
        if not any(grown.intersects(other[0]) for other in kept):
            kept.append(spec)
    return kept
