"""The "Layer picking" tab: the ALPS workflow of thesis section 2.3.3 on a whole transect.

Load a GPR file, trace layers by clicking near reflectors, fix them (retrace a region, move or
drag points, smooth, delete), go to the next file with the layers propagated, save the session
and export geolocated layers. Every edit is a core command on the file's undo stack; the tab
itself computes nothing about layers.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
from PySide6.QtCore import QDeadlineTimer, QEventLoop, Qt, QTimer, Signal
from PySide6.QtGui import QAction, QKeySequence, QUndoGroup, QUndoStack
from PySide6.QtWidgets import (
    QCheckBox,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QPlainTextEdit,
    QPushButton,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from alps_app.errors import ALPSError, ALPSParameterError
from alps_app.gui import dialogs
from alps_app.gui.common import CancelledCallback, ProgressCallback, TaskPanel, show_error
from alps_app.gui.control_panel import DisplaySettings, TracingSettings, side_panel
from alps_app.gui.demo import demo_seeds
from alps_app.gui.interaction import Mode, PickingInteraction
from alps_app.gui.layer_table import LayerTable, LayerTableModel
from alps_app.gui.loading import gps_track, load_file_with_layers, read_processed_like
from alps_app.gui.map_view import TrackMap
from alps_app.gui.navigation import mode_action, shortcuts_html, view_actions
from alps_app.gui.processing_command import SwapData
from alps_app.gui.radargram_view import LayerCurve, RadargramView, Section
from alps_app.gui.settings import AppSettings, recovery_dir
from alps_app.gui.transect import FileState, default_session_path, next_in_folder, sections
from alps_app.gui.undo import push_command
from alps_app.io.radargram import Radargram
from alps_app.picking.commands import AddLayer, ImportLayers
from alps_app.picking.export import export_layers
from alps_app.picking.layer_sources import read_layer_source
from alps_app.picking.layers import LayerSet
from alps_app.picking.propagation import propagate_layerset, propagate_transect
from alps_app.picking.reprocess import map_layerset, with_source_traces
from alps_app.picking.session import RecoveryStore, save_session
from alps_app.processing import apply_recipe, load_recipe
from alps_app.processing.display import DisplayTransform
from alps_app.processing.summary import describe_change

log = logging.getLogger(__name__)

TITLE = "Layer picking"

AUTOSAVE_DELAY_MS = 1500
"""Delay after the last edit before the recovery file is written."""


def _layer_colour(colour: tuple[float, float, float]) -> tuple[int, int, int]:
    r, g, b = (int(round(255 * c)) for c in colour)
    return r, g, b


class PickingTab(QWidget):
    """The layer-picking workspace: control panel, radargram, layer table and track map.

    Signals
    -------
    statusMessage(str)
        Cursor position and value, or the outcome of the last action (shown in the status bar).
    """

    statusMessage = Signal(str)

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.settings = AppSettings()
        self.recovery = RecoveryStore(recovery_dir())
        self.files: list[FileState] = []
        self.current = -1
        self.undo_group = QUndoGroup(self)
        self.task_panel = TaskPanel(self)
        self.task_panel.busyChanged.connect(self._on_busy)
        self.view = RadargramView(self)
        self.interaction = PickingInteraction(self.view, self, self)
        self.interaction.modeChanged.connect(self._on_mode)
        self.table_model = LayerTableModel(self.push, self)
        self.table = LayerTable(self.table_model, self)
        self.map = TrackMap(self)
        self._tracks: list[tuple[np.ndarray, np.ndarray] | None] = []
        self._highlight: int | None = None
        self._watched: LayerSet | None = None
        self._pending_layersets: dict[str, LayerSet] = {}
        self._autosave = QTimer(self)
        self._autosave.setSingleShot(True)
        self._autosave.setInterval(AUTOSAVE_DELAY_MS)
        self._autosave.timeout.connect(self.autosave)
        self._autosave_enabled = True
        self._last_action = ""
        self._raw: dict[Path, Radargram] = {}
        self._processed: dict[Path, Radargram] = {}
        self._make_actions()
        self._build_ui()
        self.view.cursorMoved.connect(self._on_cursor)
        self.interaction.set_mode(Mode.VIEW)
        self._update_enabled()

    # --- construction --------------------------------------------------------------------
    def _action(
        self, text: str, slot: Callable[[], Any], shortcut: Any = None, tip: str = ""
    ) -> QAction:
        action = QAction(text, self)
        action.triggered.connect(lambda _checked=False: slot())
        if shortcut is not None:
            shortcuts = shortcut if isinstance(shortcut, list) else [shortcut]
            action.setShortcuts([QKeySequence(s) for s in shortcuts])
        if tip:
            action.setStatusTip(tip)
            action.setToolTip(tip)
        return action

    def _make_actions(self) -> None:
        std = QKeySequence.StandardKey
        a = self._action
        self.act_open = a("&Load GPR File...", self.choose_files, std.Open, "Open radargrams")
        self.act_import = a("&Import Layers...", self.choose_layer_file, None, "Import layers")
        self.act_save = a("&Save Layers", self.save_layers, std.Save, "Save the session")
        self.act_save_as = a("Save Layers &As...", self.save_layers_as, "Ctrl+Shift+S")
        self.act_export = a("&Export Layers...", self.export_dialog, "Ctrl+E")
        self.act_prev = a("&Previous File", self.prev_file, "Ctrl+PgUp")
        self.act_next = a("&Next File", self.next_file, "Ctrl+PgDown")
        self.act_propagate_all = a(
            "Propagate to All Following Files",
            self.propagate_all,
            tip="Trace the layers through every following file of the transect",
        )
        self.act_process = a("Apply &Default Recipe", lambda: self.process("default"))
        self.act_process_file = a("Apply Recipe &File...", self.choose_recipe)
        self.act_undo = self.undo_group.createUndoAction(self, "&Undo")
        self.act_undo.setShortcuts([QKeySequence(std.Undo)])
        self.act_redo = self.undo_group.createRedoAction(self, "&Redo")
        self.act_redo.setShortcuts([QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")])
        self.mode_actions = {
            mode: mode_action(self, mode, lambda m=mode: self.set_mode(m)) for mode in Mode
        }
        self.view_actions = view_actions(
            self,
            {
                "fit": self.view.show_current,
                "fit_width": lambda: self.view.show_current("x"),
                "fit_height": lambda: self.view.show_current("y"),
                "box_zoom": self.arm_box_zoom,
            },
        )
        self.act_shortcuts = a("&Keyboard Shortcuts", self.show_shortcuts)
        self.act_escape = a("Cancel Mode", self.interaction.cancel, "Esc")
        self.act_apply = a("Retrace Region", self.interaction.apply, ["Return", "Enter"])
        self.act_delete = a("Delete Selected Layer", self.delete_selected, "Delete")
        for action in (self.act_escape, self.act_apply, self.act_delete):
            action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
            self.addAction(action)

    def menu_actions(self) -> list[tuple[str, list[QAction | None]]]:
        """Menus for the main window (see :mod:`alps_app.gui.main_window`)."""
        return [
            (
                "&File",
                [
                    self.act_open,
                    self.act_import,
                    None,
                    self.act_save,
                    self.act_save_as,
                    self.act_export,
                    None,
                    self.act_prev,
                    self.act_next,
                    self.act_propagate_all,
                ],
            ),
            ("&Edit", [self.act_undo, self.act_redo, None, *self.mode_actions.values()]),
            ("&View", list(self.view_actions.values())),
            ("&Processing", [self.act_process, self.act_process_file]),
            ("&Help", [self.act_shortcuts]),
        ]

    def _button(self, text: str, slot: Callable[[], Any]) -> QPushButton:
        button = QPushButton(text, self)
        button.clicked.connect(lambda _checked=False: slot())
        return button

    def _build_ui(self) -> None:
        b = self._button
        self.btn = {
            "load": b("Load GPR File", self.choose_files),
            "import": b("Import Layers", self.choose_layer_file),
            "add": b("Add Layer", lambda: self.set_mode(Mode.ADD)),
            "delete": b("Delete Layer", lambda: self.set_mode(Mode.DELETE)),
            "modify": b("Modify Layer", lambda: self.set_mode(Mode.MODIFY)),
            "smooth": b("Smooth Layer", lambda: self.set_mode(Mode.SMOOTH)),
            "move": b("Move Point", lambda: self.set_mode(Mode.MOVE)),
            "prev": b("Prev File", self.prev_file),
            "next": b("Next File", self.next_file),
            "save": b("Save Layers", self.save_layers),
            "save_as": b("Save Layers As", self.save_layers_as),
            "export": b("Export", self.export_dialog),
        }
        grid = QGridLayout()
        order = [
            ("load", "import"),
            ("add", "delete"),
            ("modify", "smooth"),
            ("prev", "next"),
            ("save", "save_as"),
            ("export", "move"),
        ]
        for key, mode in (
            ("add", Mode.ADD),
            ("delete", Mode.DELETE),
            ("modify", Mode.MODIFY),
            ("smooth", Mode.SMOOTH),
            ("move", Mode.MOVE),
        ):
            self.btn[key].setToolTip(self.mode_actions[mode].toolTip())
        for row, pair in enumerate(order):
            for col, key in enumerate(pair):
                if key is not None:
                    grid.addWidget(self.btn[key], row, col)

        self.tracing = TracingSettings(self.settings.default_nhp, self)
        self.tracing.changed.connect(self._on_nhp)
        self.display = DisplaySettings(self.settings.colormap, self)
        self.display.colormapChanged.connect(self._on_colormap)
        self.display.axesChanged.connect(self._on_axes)
        self.display.permittivityChanged.connect(self._on_permittivity)
        self.display.transformChanged.connect(self._on_display_transform)
        self.view.set_colormap(self.display.combo_cmap.currentText())

        self.mode_label = QLabel(self)
        self.mode_label.setStyleSheet("font-weight: bold; font-size: 13pt;")
        self.instructions = QLabel(self)
        self.instructions.setWordWrap(True)
        self.instructions.setMinimumHeight(70)
        self.instructions.setAlignment(Qt.AlignmentFlag.AlignTop)

        self.history = QPlainTextEdit(self)
        self.history.setReadOnly(True)
        self.history.setMaximumHeight(110)
        self.history.setPlaceholderText("Processing history of the current file")
        process_row = QHBoxLayout()
        process_row.addWidget(b("Process (default)", lambda: self.process("default")))
        process_row.addWidget(b("Recipe...", self.choose_recipe))
        self.raw_toggle = QCheckBox("Show raw data", self)
        self.raw_toggle.setToolTip("Switch between the data as read and as last processed")
        self.raw_toggle.toggled.connect(self.show_raw)

        panel = QWidget(self)
        pv = QVBoxLayout(panel)
        self.file_label = QLabel("No file loaded", self)
        self.file_label.setWordWrap(True)
        pv.addWidget(self.file_label)
        pv.addLayout(grid)
        pv.addWidget(self.tracing)
        pv.addWidget(self.mode_label)
        pv.addWidget(self.instructions)
        pv.addWidget(self.display)
        pv.addWidget(QLabel("Processing", self))
        pv.addLayout(process_row)
        pv.addWidget(self.raw_toggle)
        pv.addWidget(self.history)
        pv.addStretch(1)
        side = side_panel(panel, self)

        bottom = QSplitter(Qt.Orientation.Horizontal, self)
        bottom.addWidget(self.table)
        bottom.addWidget(self.map)
        bottom.setSizes([700, 260])
        right = QSplitter(Qt.Orientation.Vertical, self)
        right.addWidget(self.view)
        right.addWidget(bottom)
        right.setSizes([620, 200])
        outer = QHBoxLayout(self)
        outer.setContentsMargins(4, 4, 4, 4)
        outer.addWidget(side)
        outer.addWidget(right, 1)

    # --- PickingHost (used by the interaction) ---------------------------------------------
    @property
    def state(self) -> FileState | None:
        """The displayed file, or None."""
        return self.files[self.current] if 0 <= self.current < len(self.files) else None

    def current_layerset(self) -> LayerSet | None:
        state = self.state
        return None if state is None else state.layerset

    def current_offset(self) -> int:
        return self._section_of(self.current).x_offset if self.state is not None else 0

    def tracing_parameters(self) -> dict[str, Any]:
        """N, H, P (samples) and tracer mode for a new layer, from the Settings group."""
        return self.tracing.parameters()

    def push(self, command: Any) -> bool:
        """Do a core command and record it on the current file's undo stack.

        A command that fails (bad parameters, a seed outside the data) is shown in an error
        dialog and leaves the layers unchanged; returns False then.
        """
        state = self.state
        if state is None:
            return False
        try:
            push_command(state.undo, command)
        except ALPSError as exc:
            show_error(self, exc)
            return False
        result = getattr(command, "result", None)
        for warning in getattr(result, "warnings", ()):
            self.say(warning)
        return True

    def confirm(self, title: str, text: str) -> bool:
        return dialogs.confirm(self, title, text)

    def set_highlight(self, layer_id: int | None) -> None:
        self._highlight = layer_id
        self._draw_layers()
        layerset = self.current_layerset()
        if layer_id is not None and layerset is not None and layer_id in layerset:
            self.table.selectRow(layerset.index_of(layer_id))

    def say(self, message: str) -> None:
        """Report the outcome of an action; it stays in the status line (after the cursor
        read-out) until the next action."""
        self._last_action = message
        self.statusMessage.emit(message)

    def arm_box_zoom(self) -> None:
        """The next left drag in the view zooms to the rectangle dragged (also: Shift+drag)."""
        self.view.viewbox.box_zoom_armed = True
        self.say("Box zoom: drag a rectangle over the radargram.")

    def show_shortcuts(self) -> None:
        """Help > Keyboard Shortcuts: every key and mouse gesture of the picking tab."""
        actions = [*self.mode_actions.values(), *self.view_actions.values()]
        actions += [self.act_escape, self.act_apply, self.act_delete, self.act_undo]
        actions += [self.act_redo, self.act_open, self.act_save, self.act_prev, self.act_next]
        dialogs.inform(self, "Keyboard shortcuts", shortcuts_html(actions))

    def set_mode(self, mode: Mode | str) -> None:
        """Enter a picking mode (``"view"``, ``"add"``, ``"delete"``, ``"modify"``, ...)."""
        self.interaction.set_mode(mode)
        self.view.setFocus()

    def delete_selected(self) -> None:
        """Delete key: the layer selected in the view, else the one selected in the table."""
        if self.interaction.delete_selected():
            return
        rows = self.table.selectionModel().selectedRows() if self.table.selectionModel() else []
        if rows and self.current_layerset() is not None:
            self.interaction.delete_layer(self.table_model.layer_id(rows[0].row()))

    def pick_demo_layers(self) -> int:
        """Trace the resolvable layers of the sample transect on the displayed file.

        Seeds come from the sample's ground truth at the middle trace; returns the number of
        layers added (0 for a file that is not part of the sample transect).
        """
        state = self.state
        if state is None:
            return 0
        seeds = demo_seeds(state.path, state.layerset.n_traces // 2)
        params = self.tracing_parameters()
        return sum(self.push(AddLayer(state.layerset, seed, **params)) for seed in seeds)

    def stage_demo_selection(self) -> None:
        """Show the current mode in action on the first layer (for documentation screenshots).

        *modify*: the layer's point at the middle trace is chosen and a box drawn around it;
        *move*: that point is picked up; *delete* and *smooth*: the layer is highlighted as
        while the confirmation is asked.
        """
        layerset = self.current_layerset()
        if layerset is None or not len(layerset):
            return
        layer = next(iter(layerset))
        mid = layerset.n_traces // 2
        x, y = mid + self.current_offset(), float(layer.picks[mid])
        mode = self.interaction.mode
        if mode in (Mode.MODIFY, Mode.MOVE):
            self.interaction.on_click(x, y, Qt.MouseButton.LeftButton, Qt.KeyboardModifier(0))
        if mode == Mode.MODIFY:
            width = max(layerset.n_traces // 8, 1)
            self.interaction.select_region(int(x) - width, int(x) + width)
        elif mode in (Mode.DELETE, Mode.SMOOTH):
            self.set_highlight(layer.id)

    # --- opening files -------------------------------------------------------------------
    def choose_files(self) -> None:
        """Load GPR File: choose one or more radargrams (a transect, in name order)."""
        names = dialogs.open_file_names(
            self, "Load GPR file(s)", self.settings.last_folder, dialogs.RADARGRAM_FILTER
        )
        if names:
            self.open_files([Path(n) for n in sorted(names)])

    def open_files(
        self,
        paths: Sequence[str | Path],
        wait: bool = False,
        layersets: dict[str, LayerSet] | None = None,
    ) -> bool:
        """Open the files of a transect and display the first one.

        Parameters
        ----------
        paths
            Radargram files in transect order.
        wait
            Block (processing events) until the first file is loaded.
        layersets
            Recovered layer sets by radargram path, used instead of the saved sessions.

        Returns
        -------
        bool
            False when the user cancelled (unsaved edits) or another task is running.
        """
        if not paths or self.task_panel.busy or not self.confirm_close():
            return False
        self._disconnect_layerset()
        for state in self.files:
            self.undo_group.removeStack(state.undo)
            state.undo.deleteLater()
        self.files = [FileState(Path(p), QUndoStack(self)) for p in paths]
        self.current = -1
        self._tracks = [None] * len(self.files)
        self._pending_layersets = dict(layersets or {})
        self.settings.last_folder = str(Path(paths[0]).resolve().parent)
        started = self._load_index(0, on_loaded=lambda: self.show_file(0))
        if started and wait:
            self.wait_idle()
        return started

    def _load_index(self, index: int, on_loaded: Callable[[], None]) -> bool:
        state = self.files[index]
        recovered = self._pending_layersets.pop(str(state.path), None)

        paths = [f.path for f in self.files] if index == 0 else []

        def work(progress: ProgressCallback, cancelled: CancelledCallback):
            progress(0.0, f"Loading {state.path.name}")
            return (*load_file_with_layers(state.path, recovered), [gps_track(p) for p in paths])

        def done(result: tuple[Radargram, LayerSet, Path | None, list]) -> None:
            rg, layerset, session, tracks = result
            for i, track in enumerate(tracks):
                self._tracks[i] = track
            self._attach_loaded(state, rg, layerset)
            state.session_path = session
            state.recovered = recovered is not None
            on_loaded()
            if session is not None:
                self.say(f"Layers loaded from {session.name}")

        return self.task_panel.run(work, done, label=f"Loading {state.path.name}")

    def wait_idle(self, timeout_s: float = 120.0) -> None:
        """Process events until the running task (if any) has finished."""
        deadline = QDeadlineTimer(int(timeout_s * 1000))
        loop = QEventLoop()
        while self.task_panel.busy and not deadline.hasExpired():
            loop.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 50)

    def show_file(self, index: int) -> None:
        """Display loaded file ``index`` (with the previous file adjacent when it is loaded)."""
        self._disconnect_layerset()
        self.current = index
        state = self.files[index]
        self.undo_group.setActiveStack(state.undo)
        layerset = state.layerset
        layerset.layer_added.connect(self._on_layers_changed)
        layerset.layer_removed.connect(self._on_layers_changed)
        layerset.layer_changed.connect(self._on_layers_changed)
        self._watched = layerset
        rg = state.radargram
        self.display.show_permittivity(rg.permittivity)
        self._show_sections()
        self.interaction.set_mode(self.interaction.mode)
        self._init_contrast(rg)
        self.view.show_current()
        self.table_model.set_layerset(layerset)
        self.map.set_tracks(self._tracks, index)
        self.history.setPlainText(
            "\n".join(f"{i + 1}. {s.name} {s.params}" for i, s in enumerate(rg.history))
            or "(raw data: no processing)"
        )
        self.raw_toggle.blockSignals(True)
        self.raw_toggle.setChecked(not rg.history)
        self.raw_toggle.setEnabled(state.path in self._processed)
        self.raw_toggle.blockSignals(False)
        self._update_title()
        self._update_enabled()

    def _show_sections(self) -> None:
        shown = [i for i in (self.current - 1, self.current) if i >= 0 and self.files[i].loaded]
        all_sections = sections(self.files)
        loaded = [i for i, f in enumerate(self.files) if f.loaded]
        by_index = dict(zip(loaded, all_sections))
        surfaces = [self.files[i].layerset.ref.surface_rows() for i in shown]
        self.view.set_sections([by_index[i] for i in shown], by_index[self.current], surfaces)
        self._draw_layers()

    def _section_of(self, index: int) -> Section:
        loaded = [i for i, f in enumerate(self.files) if f.loaded]
        return sections(self.files)[loaded.index(index)]

    def _disconnect_layerset(self) -> None:
        if self._watched is not None:
            for signal in (
                self._watched.layer_added,
                self._watched.layer_removed,
                self._watched.layer_changed,
            ):
                signal.disconnect(self._on_layers_changed)
        self._watched = None

    def _init_contrast(self, rg: Radargram) -> None:
        transform = self.settings.display_of(self.state.path) or DisplayTransform()
        self.display.show_transform(transform)
        self.view.set_display(transform)
        self.display.show_levels(self.view.levels)

    # --- layers on screen ----------------------------------------------------------------
    def _on_layers_changed(self, *_args: Any) -> None:
        self._draw_layers()
        self.table_model.refresh()

    def _draw_layers(self) -> None:
        curves = []
        index_of = {id(f.radargram): i for i, f in enumerate(self.files) if f.loaded}
        for section in self.view.sections:
            index = index_of.get(id(section.radargram))
            if index is None:
                continue
            layerset = self.files[index].layerset
            x = np.arange(layerset.n_traces) + section.x_offset
            for layer in layerset:
                curves.append(
                    LayerCurve(
                        key=(index, layer.id),
                        name=layer.name,
                        color=_layer_colour(layer.colour),
                        x=x,
                        picks=layer.picks,
                        low_confidence=layer.low_confidence,
                        visible=layer.visible,
                        highlighted=index == self.current and layer.id == self._highlight,
                    )
                )
        self.view.set_layers(curves)

    # --- navigation ----------------------------------------------------------------------
    def _leave_current(self) -> bool:
        """Before showing another file: offer to save unsaved edits (edits stay in memory)."""
        state = self.state
        if state is None or not state.modified:
            return True
        answer = dialogs.ask_save_changes(self, state.path.name)
        if answer == "cancel":
            return False
        if answer == "save":
            return self.save_layers()
        return True

    def prev_file(self) -> None:
        """Go back to the previous file, with its layers and undo history intact."""
        if self.current <= 0 or not self.files[self.current - 1].loaded:
            self.say("This is the first file of the transect.")
            return
        if self._leave_current():
            self.show_file(self.current - 1)

    def next_file(self) -> None:
        """Open the next file of the transect, propagating or importing layers onto it.

        The next file gets the processing of the current one, so layers continue on the same
        kind of data.
        """
        state = self.state
        if state is None or self.task_panel.busy:
            return
        index = self.current + 1
        if index < len(self.files) and self.files[index].loaded:
            if self._leave_current():
                self.show_file(index)
            return
        if index >= len(self.files):
            path = next_in_folder(state.path) or self._choose_next()
            if path is None:
                return
            self.files.append(FileState(path, QUndoStack(self)))
            self._tracks.append(None)
        name = self.files[index].path.name
        action = dialogs.ask_next_file_action(self, name)
        if action == "cancel" or not self._leave_current():
            return
        previous = state.layerset if action == "propagate" else None
        self._open_next(index, previous, then_import=action == "import")

    def _choose_next(self) -> Path | None:
        name = dialogs.open_file_name(
            self, "Choose the next file", str(self.state.path.parent), dialogs.RADARGRAM_FILTER
        )
        return Path(name) if name else None

    def _open_next(self, index: int, previous: LayerSet | None, then_import: bool) -> None:
        target = self.files[index]
        history = self.state.radargram.history

        def work(progress: ProgressCallback, cancelled: CancelledCallback):
            progress(0.0, f"Loading {target.path.name}")
            rg = read_processed_like(target.path, history)
            layerset = LayerSet(radargram=rg)
            layerset.prepared()
            propagated = None
            if previous is not None:
                progress(0.5, f"Propagating {len(previous)} layer(s)")
                propagated = propagate_layerset(previous, rg)
                layerset.link = propagated.link
            return rg, layerset, propagated

        def done(result: tuple[Radargram, LayerSet, LayerSet | None]) -> None:
            rg, layerset, propagated = result
            self._attach_loaded(target, rg, layerset)
            if propagated is not None and len(propagated):
                self._push_on(target, propagated)
            self.show_file(index)
            if then_import:
                self.choose_layer_file()

        self.task_panel.run(work, done, label=f"Opening {target.path.name}")

    def _attach_loaded(self, target: FileState, rg: Radargram, layerset: LayerSet) -> None:
        target.set_data(rg, layerset)
        self.undo_group.addStack(target.undo)
        target.undo.cleanChanged.connect(self._update_title)
        target.undo.indexChanged.connect(self._edited)
        self._tracks[self.files.index(target)] = (rg.lat, rg.lon) if rg.has_gps else None

    def _push_on(self, target: FileState, propagated: LayerSet) -> None:
        command = ImportLayers(target.layerset, propagated.snapshot())
        command.text = f"Propagate {len(propagated)} layer(s)"
        push_command(target.undo, command)

    def propagate_all(self) -> bool:
        """Propagate the layers through every following file not opened yet (worker thread).

        Files are taken from the transect list, then from the folder (next names). Each file
        gets its propagation as one undoable step; the current file stays displayed.
        """
        state = self.state
        if state is None or self.task_panel.busy or not len(state.layerset):
            return False
        while self.files[-1].loaded and (nxt := next_in_folder(self.files[-1].path)) is not None:
            self.files.append(FileState(nxt, QUndoStack(self)))
            self._tracks.append(None)
        targets = []
        for f in self.files[self.current + 1 :]:
            if f.loaded:
                break
            targets.append(f)
        if not targets:
            self.say("There is no unopened file after this one.")
            return False
        first, history = state.layerset, state.radargram.history

        def work(progress: ProgressCallback, cancelled: CancelledCallback):
            def report(done: int, total: int) -> None:
                progress(done / total, f"Propagated {done} of {total} files")

            return propagate_transect(
                first,
                [t.path for t in targets],
                progress=report,
                cancel=cancelled,
                loader=lambda path: read_processed_like(path, history),
            )

        def done(results: list[LayerSet]) -> None:
            for target, propagated in zip(targets, results):
                rg = propagated.radargram
                self._attach_loaded(target, rg, LayerSet(radargram=rg, link=propagated.link))
                self._push_on(target, propagated)
            self.map.set_tracks(self._tracks, self.current)
            self._update_title()
            self.say(f"Layers propagated through {len(results)} file(s); use Next File to review.")

        return self.task_panel.run(work, done, label="Propagating")

    # --- layers in and out ---------------------------------------------------------------
    def choose_layer_file(self) -> None:
        """Import Layers: from a session (.h5) or an ALPS layer file (*_layers.mat)."""
        if self.state is None:
            return
        name = dialogs.open_file_name(
            self, "Import layers", str(self.state.path.parent), dialogs.LAYER_FILTER
        )
        if name:
            self.import_layers(Path(name))

    def import_layers(self, path: Path) -> bool:
        """Add the layers of a session, ALPS layer file or ImpDAR file to the current file."""
        layerset = self.current_layerset()
        try:
            source = read_layer_source(path, layerset.radargram)
            if source.n_traces != layerset.n_traces:
                raise ALPSParameterError(
                    f"{path.name} has layers over {source.n_traces} traces, "
                    f"the radargram has {layerset.n_traces}"
                )
        except (ALPSError, OSError) as exc:
            show_error(self, exc)
            return False
        return self.push(ImportLayers(layerset, source.snapshot()))

    def save_layers(self) -> bool:
        """Save Layers: write the session next to the radargram (or where it was saved)."""
        state = self.state
        if state is None:
            return False
        path = state.session_path or default_session_path(state.path)
        return self._save_to(path)

    def save_layers_as(self) -> bool:
        """Save Layers As: write the session anywhere."""
        state = self.state
        if state is None:
            return False
        suggestion = str(state.session_path or default_session_path(state.path))
        name = dialogs.save_file_name(self, "Save layers as", suggestion, dialogs.SESSION_FILTER)
        return bool(name) and self._save_to(Path(name))

    def _save_to(self, path: Path) -> bool:
        state = self.state
        try:
            save_session(path, state.layerset)
        except (ALPSError, OSError) as exc:
            show_error(self, exc)
            return False
        state.session_path = path
        state.recovered = False
        state.undo.setClean()
        self.recovery.discard(state.layerset.uid)
        self._update_title()
        self.say(f"Layers saved to {path}")
        return True

    def export_dialog(self) -> None:
        """Export: CSV, GeoJSON, KML or ALPS layer file, chosen by the file name."""
        state = self.state
        if state is None:
            return
        suggestion = str(state.path.with_suffix(".csv"))
        name = dialogs.save_file_name(self, "Export layers", suggestion, dialogs.EXPORT_FILTER)
        if name:
            self.export(Path(name))

    def export(self, path: Path) -> bool:
        """Export the current file's layers to ``path`` (format from its suffix)."""
        try:
            export_layers(path, self.state.layerset)
        except (ALPSError, OSError) as exc:
            show_error(self, exc)
            return False
        self.say(f"Layers exported to {path}")
        return True

    # --- processing ----------------------------------------------------------------------
    def choose_recipe(self) -> None:
        name = dialogs.open_file_name(
            self, "Processing recipe", self.settings.last_folder, dialogs.RECIPE_FILTER
        )
        if name:
            self.process(name)

    def process(self, recipe_name_or_path: str) -> bool:
        """Apply a recipe (preset name or file) to the current file in a worker thread.

        Processing is one undoable step that keeps the layers: their picks are mapped
        through the change of the trace axis (stacking, distance normalisation, cropping).
        The status line says what changed ("1000 traces -> 143 traces, 20.9 m spacing").
        """
        state = self.state
        if state is None or self.task_panel.busy:
            return False
        try:
            recipe = load_recipe(recipe_name_or_path)
        except ALPSError as exc:
            show_error(self, exc)
            return False
        raw = self._raw_of(state)
        before, layerset = state.radargram, state.layerset

        def work(progress: ProgressCallback, cancelled: CancelledCallback):
            n = max(len(recipe), 1)
            out = apply_recipe(
                with_source_traces(raw),
                recipe,
                progress=lambda i, _n, name: progress(i / n, name),
                cancel=cancelled,
            )
            mapped = map_layerset(layerset, before, out)
            mapped.prepared()
            return out, mapped

        def done(result: tuple[Radargram, LayerSet]) -> None:
            out, mapped = result
            change = describe_change(raw, out)
            self._processed[state.path] = out
            self._swap(state, out, mapped, f"Process with {recipe.name or 'recipe'}")
            self.say(f"Processed with {recipe.name or 'recipe'}: {change.replace(chr(10), '; ')}")

        return self.task_panel.run(work, done, label=f"Processing ({recipe.name})")

    def _raw_of(self, state: FileState) -> Radargram:
        """The file's data as read (kept when it is first processed)."""
        return self._raw.setdefault(state.path, state.radargram)

    def _swap(self, state: FileState, rg: Radargram, layerset: LayerSet, text: str) -> None:
        self._disconnect_layerset()
        self.push(SwapData(state, (rg, layerset), text, self._after_swap))

    def _after_swap(self) -> None:
        state = self.state
        rg = state.radargram
        self._tracks[self.current] = (rg.lat, rg.lon) if rg.has_gps else None
        self.show_file(self.current)

    def show_raw(self, raw: bool) -> bool:
        """The raw/processed toggle: show the file as read, or as last processed (undoable;
        the layers follow). False when there is nothing to switch to."""
        state = self.state
        if state is None or self.task_panel.busy:
            return False
        target = self._raw.get(state.path) if raw else self._processed.get(state.path)
        if target is None or target is state.radargram:
            return False
        mapped = map_layerset(state.layerset, state.radargram, target)
        self._swap(state, target, mapped, "Show raw data" if raw else "Show processed data")
        self.say(("Raw data" if raw else "Processed data") + f": {target.n_traces} traces")
        return True

    # --- data safety ---------------------------------------------------------------------
    def _edited(self, *_args: Any) -> None:
        self._update_title()
        if self._autosave_enabled:
            self._autosave.start()

    def set_autosave(self, enabled: bool) -> None:
        """Turn the recovery-file autosave on or off (off for throwaway runs: screenshots)."""
        self._autosave_enabled = enabled
        if not enabled:
            self._autosave.stop()

    def autosave(self) -> None:
        """Write the recovery file of every file with unsaved edits."""
        for state in self.files:
            if state.modified:
                try:
                    self.recovery.save(state.layerset, session_path=state.session_path)
                except (ALPSError, OSError) as exc:
                    log.warning("autosave failed: %s", exc)
                    self.say(f"Autosave failed ({exc}); your edits are kept in memory: save them")
            elif state.loaded:
                self.recovery.discard(state.layerset.uid)

    def offer_recovery(self) -> bool:
        """At start-up: offer to restore layers autosaved before a crash. True if restored."""
        entries = self.recovery.entries()
        if not entries:
            return False
        lines = [e.describe() for e in entries]
        if not dialogs.ask_restore(self, "\n".join(lines)):
            self.recovery.discard_all()
            return False
        layersets = {}
        for entry in entries:
            try:
                layersets[entry.source] = self.recovery.load(entry)
            except ALPSError as exc:
                show_error(self, exc)
        if not layersets:
            return False
        return self.open_files(sorted(layersets), layersets=layersets)

    def confirm_close(self) -> bool:
        """Ask to save each file with unsaved edits; False when the user cancels."""
        for index, state in enumerate(self.files):
            if not state.modified:
                continue
            answer = dialogs.ask_save_changes(self, state.path.name)
            if answer == "cancel":
                return False
            if answer == "save":
                self.show_file(index)
                if not self.save_layers():
                    return False
        for state in self.files:
            if state.loaded:
                self.recovery.discard(state.layerset.uid)
        return True

    # --- display settings ----------------------------------------------------------------
    def _on_colormap(self, name: str) -> None:
        self.view.set_colormap(name)
        self.settings.colormap = name

    def _on_axes(self, x_mode: str, y_mode: str) -> None:
        if x_mode == "distance" and self.state is not None and not self.view.has_distance():
            self.say(
                "No moving GPS track in this file (no positions, or a stationary recording): "
                "the distance axis is not available."
            )
            x_mode = "trace"
        self.view.set_axis_modes(x_mode, y_mode)

    def _on_permittivity(self, value: float) -> None:
        state = self.state
        if state is None or value == state.radargram.permittivity:
            return
        rg = replace(state.radargram, permittivity=float(value))
        state.radargram = rg
        state.layerset.attach(rg)
        self._show_sections()

    def _on_display_transform(self, transform: DisplayTransform) -> None:
        """The Display group changed: redraw (display only) and remember it for this file."""
        self.view.set_display(transform)
        self.display.show_levels(self.view.levels)
        if self.state is not None:
            self.settings.set_display_of(self.state.path, transform)

    def _on_nhp(self) -> None:
        self.settings.default_nhp = self.tracing.nhp()

    def _on_mode(self, mode: str, title: str, text: str) -> None:
        self.mode_label.setText(f"Mode: {title}")
        self.instructions.setText(text)

    def _on_busy(self, busy: bool) -> None:
        self._update_enabled()

    def _update_enabled(self) -> None:
        loaded = self.state is not None and not self.task_panel.busy
        for key, button in self.btn.items():
            button.setEnabled(loaded or key == "load")
        for action in (
            self.act_import,
            self.act_save,
            self.act_save_as,
            self.act_export,
            self.act_prev,
            self.act_next,
            self.act_propagate_all,
            self.act_process,
            self.act_process_file,
            *self.mode_actions.values(),
        ):
            action.setEnabled(loaded)

    def _update_title(self, *_args: Any) -> None:
        state = self.state
        if state is None:
            self.file_label.setText("No file loaded")
            return
        mark = " (unsaved edits)" if state.modified else ""
        self.file_label.setText(
            f"<b>{state.path.name}</b>{mark}<br>file {self.current + 1} of {len(self.files)}, "
            f"{state.radargram.n_traces} traces x {state.radargram.n_samples} samples"
        )
        window = self.window()
        if window is not self:
            window.setWindowModified(state.modified)

    # --- cursor read-out -----------------------------------------------------------------
    def _on_cursor(self, x: float, y: float) -> None:
        section = self.view.section_at(x)
        if section is None:
            return
        rg = section.radargram
        state = next(f for f in self.files if f.radargram is rg)
        trace = int(round(x)) - section.x_offset
        row = int(np.clip(round(y), 0, rg.n_samples - 1))
        parts = [state.path.name, f"trace {trace} (transect {int(round(x))})"]
        d = state.distance[trace]
        if np.isfinite(d):
            parts.append(f"{(d + section.distance_offset_m) / 1000:.3f} km")
        ref = state.layerset.ref
        at = np.array([trace])
        parts += [
            f"sample {row}",
            f"{float(ref.twtt_below_surface_ns(np.array([row]), at)[0]):.1f} ns",
            f"{float(state.layerset.depth_m(np.array([row]), at)[0]):.2f} m below the surface",
        ]
        lat = rg.lat[trace] if rg.lat is not None else np.nan
        lon = rg.lon[trace] if rg.lon is not None else np.nan
        if np.isfinite(lat) and np.isfinite(lon):
            parts.append(f"{lat:.5f}, {lon:.5f}")
        parts.append(f"amplitude {rg.data[row, trace]:.4g}")
        if self._last_action:
            parts.append(f"|   {self._last_action}")
        self.statusMessage.emit("   ".join(parts))
        self.map.set_cursor(lat, lon)


def create_tab(parent: QWidget | None = None) -> PickingTab:
    """The "Layer picking" tab (see :mod:`alps_app.gui.tabs`)."""
    return PickingTab(parent)
