"""Jump to the next flagged stretch of the current file's layers (review by visiting flags).

The tracer flags the traces of a layer where its pick may be off its reflector
(:mod:`alps_app.picking.confidence`); the view marks them. :func:`next_flag_target` finds, over
all visible layers of a file, the first flagged stretch starting after a trace (wrapping round),
and :func:`show_stretch` zooms the view onto it so that the user can fix it there.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from alps_app.gui.radargram_view import RadargramView
from alps_app.picking.confidence import next_flagged
from alps_app.picking.layers import LayerSet

CONTEXT_TRACES = 100
"""Traces shown on each side of a flagged stretch."""

CONTEXT_ROWS = 60
"""Rows shown above and below the layer's picks around the stretch."""


@dataclass(frozen=True)
class FlagTarget:
    """A flagged stretch: the layer and its first and last trace (file-local, inclusive)."""

    layer_id: int
    first: int
    last: int


def next_flag_target(layerset: LayerSet, after: int) -> FlagTarget | None:
    """The flagged stretch of any visible layer that starts first after trace ``after``
    (wrapping round to the first stretch of the file); None when nothing is flagged."""
    best: tuple[int, FlagTarget] | None = None
    n = layerset.n_traces
    for layer in layerset:
        if not layer.visible:
            continue
        found = next_flagged(layer.low_confidence & layer.valid, after)
        if found is None:
            continue
        first, last = found
        distance = (first - after - 1) % n
        if best is None or distance < best[0]:
            best = (distance, FlagTarget(layer.id, first, last))
    return None if best is None else best[1]


def show_stretch(view: RadargramView, layerset: LayerSet, target: FlagTarget, offset: int) -> None:
    """Zoom ``view`` onto ``target`` (``offset``: the file's first trace in view coordinates)."""
    picks = layerset[target.layer_id].picks
    a = max(target.first - CONTEXT_TRACES, 0)
    b = min(target.last + CONTEXT_TRACES, layerset.n_traces - 1)
    rows = picks[a : b + 1]
    rows = rows[rows >= 0]
    top, bottom = (int(rows.min()), int(rows.max())) if rows.size else (0, 0)
    view.getPlotItem().setRange(
        xRange=(offset + a - 0.5, offset + b + 0.5),
        yRange=(max(top - CONTEXT_ROWS, 0) - 0.5, bottom + CONTEXT_ROWS + 0.5),
        padding=0,
    )


class FlagNavigator:
    """The F key of the picking tab: visits the flagged stretches of the current file in turn.

    ``tab`` provides ``view``, ``current_layerset()``, ``current_offset()``,
    ``set_highlight(layer_id)`` and ``say(message)``.
    """

    def __init__(self, tab: Any) -> None:
        self.tab = tab
        self.cursor = -1
        """First trace of the stretch shown last (the next one starts after it)."""

    def next(self) -> FlagTarget | None:
        """Zoom onto the next flagged stretch (wrapping round) and highlight its layer."""
        layerset = self.tab.current_layerset()
        if layerset is None:
            return None
        target = next_flag_target(layerset, self.cursor)
        if target is None:
            self.tab.say("No layer of this file is flagged for review.")
            return None
        show_stretch(self.tab.view, layerset, target, self.tab.current_offset())
        self.cursor = target.first
        self.tab.set_highlight(target.layer_id)
        name = layerset[target.layer_id].name
        self.tab.say(f"{name}: flagged for review at traces {target.first} to {target.last}.")
        return target
