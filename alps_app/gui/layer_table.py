"""The layer table: one row per layer of the current file, editable through core commands.

A change of a tracing setting (N, H, P, mode, polarity) offers to retrace the layer with it
(:mod:`alps_app.gui.layer_settings`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from PySide6.QtCore import QAbstractTableModel, QModelIndex, QPersistentModelIndex, Qt, QTimer
from PySide6.QtGui import QColor
from PySide6.QtWidgets import QAbstractItemView, QColorDialog, QHeaderView, QTableView, QWidget

from alps_app.errors import ALPSError
from alps_app.gui.common import show_error
from alps_app.gui.layer_settings import CHOICES, POLARITY_LABELS, ChoiceDelegate, settings_command
from alps_app.picking.commands import TRACING_ATTRIBUTES, SetLayerParams
from alps_app.picking.layers import LayerSet

COLUMNS = ("Name", "Colour", "Visible", "N", "H", "P", "Mode", "Pol.", "Low conf.")
"""Column titles; N, H and P are the search, shift and peak windows in samples, Pol. the
polarity followed (+ maxima, - minima)."""

_ATTRIBUTE = {0: "name", 3: "N", 4: "H", 5: "P", 6: "mode", 7: "polarity"}
_LOW = COLUMNS.index("Low conf.")

ROW_UPDATE_MS = 100
"""Longest delay (ms) between a change of a layer and its row being redrawn."""

Index = QModelIndex | QPersistentModelIndex
_ROOT = QModelIndex()


def qcolor(colour: tuple[float, float, float]) -> QColor:
    """The ``QColor`` of an RGB colour in [0, 1]."""
    return QColor.fromRgbF(*colour)


class LayerTableModel(QAbstractTableModel):
    """Table model over a :class:`~alps_app.picking.layers.LayerSet`.

    Edits become :class:`~alps_app.picking.commands.SetLayerParams` commands handed to
    ``push(command)``, which records them on the undo stack. An invalid value (N = 0, ...) is
    refused with an error dialog. A new tracing setting is applied just after the edit ends
    (so the question whether to retrace is not asked while the cell editor is open), through
    :func:`~alps_app.gui.layer_settings.settings_command`.
    """

    def __init__(self, push: Callable[[Any], None], parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._push = push
        self.layerset: LayerSet | None = None
        self._pending: dict[tuple[int, str], Any] = {}
        self._changed_rows: set[int] = set()
        self._row_timer = QTimer(self, singleShot=True, interval=ROW_UPDATE_MS)
        self._row_timer.timeout.connect(self._update_rows)

    def set_layerset(self, layerset: LayerSet | None) -> None:
        """Show ``layerset`` (None: empty table)."""
        self.beginResetModel()
        self.layerset = layerset
        self.endResetModel()

    def refresh(self) -> None:
        """Re-read every row (after the layer set changed)."""
        self.beginResetModel()
        self.endResetModel()

    def layers_changed(self, ids: tuple[int, ...], *_traces: int) -> None:
        """The rows of layers ``ids`` changed (no row came or went): they are re-read within
        :data:`ROW_UPDATE_MS` (at most once per that interval, so a drag does not re-read and
        re-measure the table on every mouse step; :meth:`data` is always current)."""
        self._changed_rows.update(ids)
        if not self._row_timer.isActive():
            self._row_timer.start()

    def _update_rows(self) -> None:
        changed, self._changed_rows = self._changed_rows, set()
        for layer_id in changed:
            if self.layerset is not None and layer_id in self.layerset:
                row = self.row_of(layer_id)
                self.dataChanged.emit(self.index(row, 0), self.index(row, len(COLUMNS) - 1))

    def layer_id(self, row: int) -> int:
        """Id of the layer shown in ``row``."""
        return self.layerset.ids[row]

    def row_of(self, layer_id: int) -> int:
        return self.layerset.index_of(layer_id)

    def rowCount(self, parent: Index = _ROOT) -> int:
        return 0 if parent.isValid() or self.layerset is None else len(self.layerset)

    def columnCount(self, parent: Index = _ROOT) -> int:
        return 0 if parent.isValid() else len(COLUMNS)

    def headerData(self, section: int, orientation: Qt.Orientation, role: int = 0) -> Any:
        if role == Qt.ItemDataRole.DisplayRole and orientation == Qt.Orientation.Horizontal:
            return COLUMNS[section]
        return None

    def flags(self, index: Index) -> Qt.ItemFlag:
        base = Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsSelectable
        if index.column() in _ATTRIBUTE:
            return base | Qt.ItemFlag.ItemIsEditable
        if index.column() == 2:
            return base | Qt.ItemFlag.ItemIsUserCheckable
        return base

    def data(self, index: Index, role: int = Qt.ItemDataRole.DisplayRole) -> Any:
        if self.layerset is None or not index.isValid():
            return None
        layer = self.layerset[self.layer_id(index.row())]
        col = index.column()
        if role in (Qt.ItemDataRole.DisplayRole, Qt.ItemDataRole.EditRole):
            if col in _ATTRIBUTE:
                value = getattr(layer, _ATTRIBUTE[col])
                if _ATTRIBUTE[col] == "polarity" and role == Qt.ItemDataRole.DisplayRole:
                    return POLARITY_LABELS[value]
                return value
            if col == _LOW:
                return int(np.count_nonzero(layer.low_confidence & layer.valid))
            return None
        if role == Qt.ItemDataRole.DecorationRole and col == 1:
            return qcolor(layer.colour)
        if role == Qt.ItemDataRole.ToolTipRole and col == 1:
            return "Double-click to change the colour"
        if role == Qt.ItemDataRole.CheckStateRole and col == 2:
            return Qt.CheckState.Checked if layer.visible else Qt.CheckState.Unchecked
        if role == Qt.ItemDataRole.ToolTipRole and col == _LOW:
            return "Traces the tracer flagged for review (drawn with red crosses)"
        return None

    def setData(self, index: Index, value: Any, role: int = Qt.ItemDataRole.EditRole) -> bool:
        if self.layerset is None or not index.isValid():
            return False
        layer_id = self.layer_id(index.row())
        col = index.column()
        if col == 2 and role == Qt.ItemDataRole.CheckStateRole:
            visible = Qt.CheckState(value) == Qt.CheckState.Checked
            self._push(SetLayerParams(self.layerset, layer_id, visible=visible))
            return True
        if col in _ATTRIBUTE and role == Qt.ItemDataRole.EditRole:
            name = _ATTRIBUTE[col]
            new = str(value) if name in ("name", "mode") else int(value)
            if new == getattr(self.layerset[layer_id], name):
                return False
            try:
                command = SetLayerParams(self.layerset, layer_id, **{name: new})
            except ALPSError as exc:
                show_error(None, exc)
                return False
            if name not in TRACING_ATTRIBUTES:
                self._push(command)
                return True
            if not self._pending:
                QTimer.singleShot(0, self._apply_pending)
            self._pending[(layer_id, name)] = new
            return True
        return False

    def _apply_pending(self) -> None:
        """Apply the tracing settings typed in the table, offering to retrace."""
        pending, self._pending = self._pending, {}
        for (layer_id, name), value in pending.items():
            layerset = self.layerset
            if layerset is None or layer_id not in layerset:
                continue
            parent = self.parent() if isinstance(self.parent(), QWidget) else None
            try:
                command = settings_command(layerset, layer_id, {name: value}, parent)
            except ALPSError as exc:
                show_error(parent, exc)
                continue
            if command is not None:
                self._push(command)
        self.refresh()

    def set_colour(self, row: int, colour: tuple[float, float, float]) -> None:
        """Change the colour of the layer in ``row`` (RGB in [0, 1])."""
        self._push(SetLayerParams(self.layerset, self.layer_id(row), colour=colour))


class LayerTable(QTableView):
    """The view of a :class:`LayerTableModel`; double-click the colour cell to change it."""

    def __init__(self, model: LayerTableModel, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setModel(model)
        self.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.verticalHeader().setVisible(False)
        header = self.horizontalHeader()
        header.setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.Stretch)
        for col, name in _ATTRIBUTE.items():
            if name in CHOICES:
                self.setItemDelegateForColumn(col, ChoiceDelegate(CHOICES[name], self))
        self.doubleClicked.connect(self._on_double_click)

    def _on_double_click(self, index: QModelIndex) -> None:
        if index.column() != 1:
            return
        model: LayerTableModel = self.model()
        current = model.data(index, Qt.ItemDataRole.DecorationRole)
        chosen = QColorDialog.getColor(current, self, "Layer colour")
        if chosen.isValid():
            model.set_colour(index.row(), (chosen.redF(), chosen.greenF(), chosen.blueF()))
