"""Picking modes: turn clicks, drags and keys on the radargram view into core edit commands.

The modes follow ALPS (thesis section 2.3.3): *add* (click near a reflector to seed and trace a
layer), *delete* (click near a layer, confirm), *modify* (click a point of a layer, or of the
surface line, drag a box over the traces to recompute, press Enter), *move* (click a point of a
layer, then its new location; points can also be dragged) and *smooth* (click a layer,
confirm). Right-click, or Ctrl+click outside *modify*, deletes the layer under the cursor in any
mode; Ctrl+click in *modify* moves a point. Esc leaves the mode.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any, Protocol

import numpy as np
from PySide6.QtCore import QObject, Qt, Signal

from alps_app.gui.new_layers import NewLayerQueue
from alps_app.gui.radargram_view import RadargramView
from alps_app.gui.surface_drag import SurfaceDrag
from alps_app.picking.commands import (
    AddLayer,
    Command,
    DeleteLayer,
    MovePoint,
    RetraceRegion,
    SmoothLayer,
)
from alps_app.picking.layers import LayerSet
from alps_app.picking.seeding import snap_radius, snap_to_reflector
from alps_app.picking.surface_edit import RetraceSurface


class Mode(StrEnum):
    """The interaction modes of the picking view."""

    VIEW = "view"
    ADD = "add"
    DELETE = "delete"
    MODIFY = "modify"
    MOVE = "move"
    SMOOTH = "smooth"


MODE_TITLES = {
    Mode.VIEW: "View",
    Mode.ADD: "Add layer",
    Mode.DELETE: "Delete layer",
    Mode.MODIFY: "Modify layer",
    Mode.MOVE: "Move point",
    Mode.SMOOTH: "Smooth layer",
}

INSTRUCTIONS = {
    Mode.VIEW: "Drag to pan, wheel to zoom. Choose Add, Delete, Modify or Smooth Layer to edit. "
    "Right-click a layer to delete it.",
    Mode.ADD: "Click on or near a reflector: a layer is traced across the file from there, "
    "with the N, H, P of the Settings. Esc ends the mode.",
    Mode.DELETE: "Click near the layer to delete; you will be asked to confirm. Esc ends the mode.",
    Mode.MODIFY: "1. Click a point on the layer (or on the dashed surface line) to fix. "
    "2. Drag a box over the traces to recompute. 3. Press Enter to retrace them. Ctrl+click a "
    "point to move it. Esc cancels.",
    Mode.MOVE: "Click (or drag) a point of a layer, then click its new location; drag the "
    "dashed surface line to redraw the surface. Esc ends the mode.",
    Mode.SMOOTH: "Click near the layer to smooth (Gaussian, 10 traces); you will be asked to "
    "confirm. Esc ends the mode.",
}

PICK_TOLERANCE_PX = 12.0
"""How close (screen pixels) a click must be to a layer to select it."""

SNAP_PIXELS = 4.0
"""A seed click snaps to the strongest reflector of the chosen polarity within this many screen
pixels (at least 2 samples), so the radius in samples follows the zoom."""

NEIGHBOUR_TRACES = 2
"""A click also selects a layer whose pick is missing at the clicked trace but present within
this many traces."""


class PickingHost(Protocol):
    """What the interaction needs from the tab that hosts it."""

    def current_layerset(self) -> LayerSet | None: ...

    def current_offset(self) -> int: ...

    def tracing_parameters(self) -> dict[str, Any]: ...

    def push(self, command: Any) -> bool: ...

    new_layers: NewLayerQueue

    def confirm(self, title: str, text: str) -> bool: ...

    def set_highlight(self, layer_id: int | None) -> None: ...

    def say(self, message: str) -> None: ...


@dataclass
class _Selection:
    layer_id: int | None = None
    seed: tuple[int, int] | None = None
    region: tuple[int, int] | None = None
    moving_trace: int | None = None
    dragging: bool = False
    surface: bool = False


class PickingInteraction(QObject):
    """The mode state machine between a :class:`RadargramView` and its host tab.

    Signals
    -------
    modeChanged(mode, title, instructions)
        The mode (a :class:`Mode` value) changed, or its instructions did.
    """

    modeChanged = Signal(str, str, str)

    def __init__(self, view: RadargramView, host: PickingHost, parent: QObject | None = None):
        super().__init__(parent)
        self.view = view
        self.host = host
        self.mode = Mode.VIEW
        self.sel = _Selection()
        view.clicked.connect(self.on_click)
        view.viewbox.drag_handler = self._drag_starts
        view.viewbox.dragMoved.connect(self._on_drag)
        view.viewbox.dragFinished.connect(self._on_drag_finished)
        view.viewbox.setMenuEnabled(False)
        self.surface = SurfaceDrag(view, host)

    # --- modes ---------------------------------------------------------------------------
    def set_mode(self, mode: Mode | str) -> None:
        """Enter ``mode`` (clearing any selection of the previous one)."""
        self.mode = Mode(mode)
        self._clear_selection()
        self._announce()

    def cancel(self) -> None:
        """Esc: drop the current selection, or leave the mode when nothing is selected."""
        if self.sel.layer_id is not None or self.sel.region is not None or self.sel.surface:
            self._clear_selection()
            self._announce()
        else:
            self.set_mode(Mode.VIEW)

    def _announce(self, extra: str = "") -> None:
        text = extra or INSTRUCTIONS[self.mode]
        self.modeChanged.emit(self.mode.value, MODE_TITLES[self.mode], text)

    def _clear_selection(self) -> None:
        self.sel = _Selection()
        self.view.clear_box()
        self.view.set_marker(None)
        self.host.set_highlight(None)

    # --- geometry ------------------------------------------------------------------------
    def _local(self, x: float, y: float) -> tuple[int, int] | None:
        """File-local (trace, row) of data point (x, y), None outside the current file."""
        layerset = self.host.current_layerset()
        if layerset is None:
            return None
        trace = int(round(x)) - self.host.current_offset()
        n_samples = layerset.ref.n_samples or np.iinfo(np.int32).max
        row = int(round(y))
        if not (0 <= trace < layerset.n_traces and 0 <= row < n_samples):
            return None
        return trace, row

    def layer_near(self, trace: int, row: float, only: int | None = None) -> int | None:
        """Id of the visible layer closest to (trace, row) within the pick tolerance."""
        layerset = self.host.current_layerset()
        if layerset is None:
            return None
        _, px_rows = self.view.pixel_size()
        tolerance = PICK_TOLERANCE_PX * max(px_rows, 1e-9)
        lo, hi = (
            max(trace - NEIGHBOUR_TRACES, 0),
            min(trace + NEIGHBOUR_TRACES + 1, layerset.n_traces),
        )
        best, best_d = None, np.inf
        for layer in layerset:
            if not layer.visible or (only is not None and layer.id != only):
                continue
            picks = layer.picks[lo:hi]
            picks = picks[picks >= 0]
            if picks.size == 0:
                continue
            d = float(np.min(np.abs(picks - row)))
            if d <= tolerance and d < best_d:
                best, best_d = layer.id, d
        return best

    # --- clicks --------------------------------------------------------------------------
    def on_click(self, x: float, y: float, button: Any, modifiers: Any) -> None:
        """Handle a click at data coordinates (x, y)."""
        point = self._local(x, y)
        if point is None:
            return
        ctrl = bool(modifiers & Qt.KeyboardModifier.ControlModifier)
        if button == Qt.MouseButton.RightButton or (
            button == Qt.MouseButton.LeftButton and ctrl and self.mode != Mode.MODIFY
        ):
            self._delete_at(*point)
            return
        if button != Qt.MouseButton.LeftButton:
            return
        if self.mode == Mode.ADD:
            self._add(*point)
        elif self.mode == Mode.DELETE:
            self._delete_at(*point)
        elif self.mode == Mode.SMOOTH:
            self._smooth_at(*point)
        elif self.mode == Mode.MODIFY and ctrl:
            self._start_move(*point)
        elif self.mode in (Mode.MODIFY, Mode.MOVE) and self.sel.moving_trace is not None:
            self._finish_move(point[1])
        elif self.mode == Mode.MODIFY:
            self._select_for_modify(*point)
        elif self.mode == Mode.MOVE:
            self._start_move(*point)

    def snap_radius(self) -> int:
        """Radius (samples) a click snaps within: :data:`SNAP_PIXELS` screen pixels at the
        current zoom."""
        _, px_rows = self.view.pixel_size()
        return snap_radius(px_rows, SNAP_PIXELS)

    def _add(self, trace: int, row: int) -> None:
        layerset = self.host.current_layerset()
        params = self.host.tracing_parameters()
        data = layerset.require_radargram().data
        row = snap_to_reflector(data, trace, row, self.snap_radius(), params.get("polarity", 1))
        self.host.new_layers.submit(
            layerset,
            (trace + self.host.current_offset(), row),
            lambda: AddLayer(layerset, (trace, row), **params),
            lambda command: added_message(command, layerset, trace, row),
        )

    def _delete_at(self, trace: int, row: int) -> None:
        layer_id = self.layer_near(trace, row)
        if layer_id is None:
            self.host.say("No layer near the click.")
            return
        self.delete_layer(layer_id)

    def delete_layer(self, layer_id: int) -> None:
        """Highlight layer ``layer_id``, ask for confirmation and delete it."""
        layerset = self.host.current_layerset()
        name = layerset[layer_id].name
        self.host.set_highlight(layer_id)
        if self.host.confirm("Delete layer", f"Delete {name}?"):
            self.host.push(DeleteLayer(layerset, layer_id))
        self.host.set_highlight(None)

    def _smooth_at(self, trace: int, row: int) -> None:
        layer_id = self.layer_near(trace, row)
        if layer_id is None:
            self.host.say("No layer near the click.")
            return
        self.smooth_layer(layer_id)

    def smooth_layer(self, layer_id: int) -> None:
        """Highlight layer ``layer_id``, ask for confirmation and smooth it."""
        layerset = self.host.current_layerset()
        self.host.set_highlight(layer_id)
        if self.host.confirm("Smooth layer", f"Smooth {layerset[layer_id].name}?"):
            self.host.push(SmoothLayer(layerset, layer_id))
        self.host.set_highlight(None)

    def _select_for_modify(self, trace: int, row: int) -> None:
        layer_id = self.layer_near(trace, row)
        if layer_id is None and self.surface.near(trace + self.host.current_offset(), row):
            self.sel = _Selection(seed=(trace, row), surface=True)
            self.host.set_highlight(None)
            self.view.clear_box()
            self.view.set_marker((trace + self.host.current_offset(), row))
            self._announce(
                "Now drag a box over the traces whose surface to detect again near this point "
                "(it must contain the point)."
            )
            return
        if layer_id is None:
            self.host.say("Click closer to the layer (or the dashed surface line) to modify.")
            return
        self.sel = _Selection(layer_id=layer_id, seed=(trace, row))
        self.host.set_highlight(layer_id)
        self.view.clear_box()
        self.view.set_marker((trace + self.host.current_offset(), row))
        self._announce("Now drag a box over the traces to recompute (it must contain the point).")

    def _start_move(self, trace: int, row: int) -> None:
        layer_id = self.layer_near(trace, row)
        if layer_id is None:
            self.host.say("Click closer to the point to move.")
            return
        pick = int(self.host.current_layerset()[layer_id].picks[trace])
        self.sel = _Selection(layer_id=layer_id, moving_trace=trace)
        self.host.set_highlight(layer_id)
        self.view.set_marker((trace + self.host.current_offset(), pick if pick >= 0 else row))
        self._announce(f"Click the new location of the point at trace {trace}. Esc cancels.")

    def _finish_move(self, row: int) -> None:
        layerset = self.host.current_layerset()
        self.host.push(MovePoint(layerset, self.sel.layer_id, self.sel.moving_trace, row))
        self._clear_selection()
        self._announce()

    # --- drags ---------------------------------------------------------------------------
    def _drag_starts(self, x: float, y: float) -> bool:
        """Decide whether a left drag from (x, y) moves a point, draws the box, or pans.

        In *move* mode a drag from near a layer moves its point. In *modify* mode a drag from
        near a pick of the selected layer moves that point; any other drag draws the box once a
        point has been clicked.
        """
        point = self._local(x, y)
        if point is None or self.mode not in (Mode.MODIFY, Mode.MOVE):
            return False
        trace, row = point
        if self.mode == Mode.MOVE:
            layer_id = self.layer_near(trace, row)
            if layer_id is None:
                return self.surface.starts(x, y)
        elif self.sel.layer_id is not None and self._near_pick(self.sel.layer_id, trace, row):
            layer_id = self.sel.layer_id
        else:
            layer_id = None
        if layer_id is not None:
            self.sel = _Selection(
                layer_id=layer_id, seed=self.sel.seed, moving_trace=trace, dragging=True
            )
            self.host.set_highlight(layer_id)
            return True
        return self.mode == Mode.MODIFY and self.sel.seed is not None

    def _near_pick(self, layer_id: int, trace: int, row: int) -> bool:
        _, px_rows = self.view.pixel_size()
        pick = int(self.host.current_layerset()[layer_id].picks[trace])
        return pick >= 0 and abs(pick - row) <= 0.5 * PICK_TOLERANCE_PX * max(px_rows, 1e-9)

    def _on_drag(self, x0: float, y0: float, x1: float, y1: float) -> None:
        if self.surface.active:
            self.surface.moved(x1, y1)
        elif self.sel.dragging:
            self._drag_point(y1)
        else:
            self.view.set_box(x0, y0, x1, y1)

    def _on_drag_finished(self, x0: float, y0: float, x1: float, y1: float) -> None:
        if self.surface.active:
            return self.surface.finished(x1, y1)
        if self.sel.dragging:
            self._drag_point(y1)
            self.sel.dragging = False
            self.sel.moving_trace = None
            self.host.set_highlight(None if self.mode == Mode.MOVE else self.sel.layer_id)
            return
        self.select_region(int(round(min(x0, x1))), int(round(max(x0, x1))))

    def _drag_point(self, y: float) -> None:
        layerset = self.host.current_layerset()
        n = layerset.ref.n_samples or np.iinfo(np.int32).max
        row = int(np.clip(round(y), 0, n - 1))
        self.host.push(MovePoint(layerset, self.sel.layer_id, self.sel.moving_trace, row))

    def select_region(self, x0: int, x1: int) -> None:
        """Set the retrace region to transect traces ``x0..x1`` (clipped to the current file)."""
        layerset = self.host.current_layerset()
        offset = self.host.current_offset()
        t0 = int(np.clip(x0 - offset, 0, layerset.n_traces - 1))
        t1 = int(np.clip(x1 - offset, 0, layerset.n_traces - 1))
        if self.sel.seed is None or not t0 <= self.sel.seed[0] <= t1:
            self.view.clear_box()
            self._announce("The box must contain the clicked point; drag it again.")
            return
        self.sel.region = (t0, t1)
        self.view.set_box(t0 + offset - 0.5, 0, t1 + offset + 0.5, layerset.ref.n_samples or 1)
        self._announce(f"Press Enter to retrace traces {t0} to {t1}; drag again to change the box.")

    # --- keys ----------------------------------------------------------------------------
    def apply(self) -> bool:
        """Enter: retrace the selected region of the selected layer, or of the surface. False
        if not ready."""
        sel = self.sel
        if self.mode != Mode.MODIFY or sel.region is None or sel.seed is None:
            return False
        layerset = self.host.current_layerset()
        if sel.surface:
            command: Command = RetraceSurface(layerset, sel.region, sel.seed)
        elif sel.layer_id is not None:
            command = RetraceRegion(layerset, sel.layer_id, sel.region, sel.seed)
        else:
            return False
        done = self.host.push(command)
        if done and sel.surface:
            self.host.say(f"Surface retraced over traces {sel.region[0]} to {sel.region[1]}.")
        self._clear_selection()
        self._announce()
        return done

    def delete_selected(self) -> bool:
        """Delete key: delete the selected layer (after confirmation). False if none."""
        if self.sel.layer_id is None:
            return False
        layer_id = self.sel.layer_id
        self._clear_selection()
        self.delete_layer(layer_id)
        self._announce()
        return True


def added_message(command: AddLayer, layerset: LayerSet, trace: int, row: int) -> str:
    """Status line after a click added a layer: where it was seeded, which other layers were
    retraced with it in their stack, how many of its traces are flagged for review (F visits
    them) and, once the file holds several ``global`` layers, that tracing them together holds
    close layers best (a layer clicked follows the layers picked before it and moves only the
    layers it is beside or the stack shows off their place; retraced together, each follows
    them all)."""
    layer = command.layer
    text = f"{layer.name} traced from trace {trace}, sample {row}"
    if command.retraced:
        names = ", ".join(other.name for other in command.retraced)
        them = "it" if len(command.retraced) == 1 else "them"
        text += f"; {names} retraced with it in their stack (undo restores {them})"
    if command.reflagged:
        count = len(command.reflagged)
        layers = "layer" if count == 1 else "layers"
        text += f"; {count} other {layers} newly flagged where the stack shows them off their place"
    flagged = int(np.count_nonzero(layer.low_confidence & layer.valid))
    if flagged:
        traces = "trace" if flagged == 1 else "traces"
        text += f"; {flagged} {traces} flagged for review (F: next flagged stretch)"
    if sum(other.mode == "global" for other in layerset) >= 3:
        text += ". Once all layers are seeded, Edit > Retrace All Layers Together holds them best"
    return text + "."
