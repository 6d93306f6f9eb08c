"""Editing a layer's tracing settings in the layer table: choices for mode and polarity, and the
offer to retrace the layer with the new settings.

A change of N, H, P, mode or polarity of a layer in the table asks whether to retrace the layer
with the new settings, through all its seeds (the first one and those of its region retraces).
Retracing is one undoable :class:`~alps_app.picking.commands.RetraceWithSettings` step, traced
in a worker with progress and Cancel (undo restores the old picks and settings together);
"Keep the picks" changes only the settings (:class:`~alps_app.picking.commands.SetLayerParams`).
Edit > Retrace All Layers Together (:func:`retrace_all`) retraces every ``global`` layer of the
file jointly in the same worker, one undoable step.
"""

from __future__ import annotations

from typing import Any, Protocol

from PySide6.QtCore import QAbstractItemModel, QModelIndex, QPersistentModelIndex, Qt
from PySide6.QtWidgets import QComboBox, QStyledItemDelegate, QStyleOptionViewItem, QWidget

from alps_app.errors import ALPSError
from alps_app.gui import dialogs
from alps_app.gui.common import TaskPanel, show_error
from alps_app.picking.commands import (
    TRACING_ATTRIBUTES,
    RetraceAllLayers,
    RetraceWithSettings,
    SetLayerParams,
)
from alps_app.picking.layers import LayerSet
from alps_app.picking.tracer import MODES

POLARITY_LABELS = {1: "+", -1: "-"}
"""How the table shows a layer's polarity (+1 maxima, -1 minima)."""

CHOICES: dict[str, dict[Any, str]] = {
    "mode": {mode: mode for mode in MODES},
    "polarity": POLARITY_LABELS,
}
"""Values and labels of the layer attributes edited with a drop-down list."""

Index = QModelIndex | QPersistentModelIndex


def describe_change(layerset: LayerSet, layer_id: int, changes: dict[str, Any]) -> str:
    """``"P 4 -> 8"``: the settings changed, old and new values."""
    layer = layerset[layer_id]

    def show(name: str, value: Any) -> str:
        return POLARITY_LABELS[value] if name == "polarity" else str(value)

    return ", ".join(
        f"{name} {show(name, getattr(layer, name))} -> {show(name, value)}"
        for name, value in changes.items()
    )


def settings_command(
    layerset: LayerSet, layer_id: int, changes: dict[str, Any], parent: QWidget | None = None
) -> SetLayerParams | RetraceWithSettings | None:
    """The command for a change of layer attributes typed in the table (None: cancelled).

    A change of a tracing setting of a layer that has a seed asks
    (:func:`~alps_app.gui.dialogs.ask_retrace`) whether to retrace it with the new settings.
    Invalid values raise :class:`~alps_app.errors.ALPSParameterError` (nothing asked).
    """
    plain = SetLayerParams(layerset, layer_id, **changes)  # validates the values
    if not set(changes) <= set(TRACING_ATTRIBUTES) or not layerset[layer_id].seeds:
        return plain
    name = layerset[layer_id].name
    answer = dialogs.ask_retrace(parent, name, describe_change(layerset, layer_id, changes))
    if answer == "retrace":
        return RetraceWithSettings(layerset, layer_id, **changes)
    return plain if answer == "settings" else None


class RetraceHost(Protocol):
    """What :func:`retrace_in_worker` needs of the picking tab."""

    task_panel: TaskPanel

    @property
    def current(self) -> int: ...

    def current_layerset(self) -> LayerSet | None: ...

    def push(self, command: Any) -> bool: ...

    def widget(self) -> QWidget: ...


def retrace_all(host: RetraceHost) -> bool:
    """Edit > Retrace All Layers Together: every ``global`` layer of the file shown traced
    again jointly through its seeds and pins, in a worker with progress and Cancel; one
    undoable step (:class:`~alps_app.picking.commands.RetraceAllLayers`). False (with the
    reason shown) when there is nothing to retrace or another task runs."""
    layerset = host.current_layerset()
    if layerset is None:
        return False
    try:
        command = RetraceAllLayers(layerset)
    except ALPSError as exc:
        show_error(host.widget(), exc)
        return False
    return host.push(command)


def retrace_in_worker(host: RetraceHost, command: RetraceWithSettings | RetraceAllLayers) -> bool:
    """Trace ``command`` (its ``trace(task)``: a retrace with new settings, or of all layers
    together) on a worker thread with progress and Cancel, then push it (one undoable step)
    if the file shown and its layers are still those it was made on. Cancel, or a failure
    (shown in an error dialog), changes nothing. False when another task is running."""
    index = host.current

    def traced(_result: object) -> None:
        if host.current == index and host.current_layerset() is command.layerset:
            host.push(command)  # traced: recorded at once, its warnings said

    label = "Retracing " + command.text.removeprefix("Retrace ")
    return host.task_panel.run(command.trace, traced, label=label)


class ChoiceDelegate(QStyledItemDelegate):
    """Edits a cell with a drop-down list of ``choices`` (value -> label)."""

    def __init__(self, choices: dict[Any, str], parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.choices = choices

    def createEditor(self, parent: QWidget, option: QStyleOptionViewItem, index: Index) -> QWidget:
        combo = QComboBox(parent)
        for value, label in self.choices.items():
            combo.addItem(label, value)
        combo.activated.connect(lambda _i: self._chosen(combo))
        return combo

    def _chosen(self, combo: QComboBox) -> None:
        self.commitData.emit(combo)
        self.closeEditor.emit(combo)

    def setEditorData(self, editor: QWidget, index: Index) -> None:
        value = index.data(Qt.ItemDataRole.EditRole)
        editor.setCurrentIndex(max(editor.findData(value), 0))

    def setModelData(self, editor: QWidget, model: QAbstractItemModel, index: Index) -> None:
        model.setData(index, editor.currentData(), Qt.ItemDataRole.EditRole)
