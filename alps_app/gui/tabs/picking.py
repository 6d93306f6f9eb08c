"""The "Layer picking" tab: the ALPS workflow of thesis section 2.3.3 on a whole transect.

Load a GPR file, trace layers by clicking near reflectors, fix them (retrace a region, move or
drag points, smooth, delete), go to the next file with the layers propagated, save the session
and export geolocated layers. The tab is a view of the Qt-free
:class:`~alps_app.picking.transect.Transect`: every edit is a core command on the current
file's :class:`~alps_app.picking.commands.CommandStack` (Ctrl+Z/Ctrl+Y run that stack), the
file workflows live in :mod:`alps_app.gui.file_workflow`, the widgets are built by
:mod:`alps_app.gui.picking_layout`.
"""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import QDeadlineTimer, QEventLoop, Qt, Signal
from PySide6.QtWidgets import QWidget

from alps_app.depth import ConstantPermittivity, DepthModel
from alps_app.errors import ALPSError
from alps_app.gui import dialogs
from alps_app.gui.autosave_timer import AutosaveTimer
from alps_app.gui.common import TaskPanel, show_error
from alps_app.gui.file_workflow import FileWorkflow
from alps_app.gui.interaction import Mode, PickingInteraction
from alps_app.gui.layer_settings import retrace_in_worker
from alps_app.gui.layer_table import LayerTable, LayerTableModel
from alps_app.gui.map_view import TrackMap
from alps_app.gui.navigation import shortcuts_html
from alps_app.gui.picking_layout import build_actions, build_layout, file_actions
from alps_app.gui.radargram_view import RadargramView
from alps_app.gui.recipe_editor import open_recipe_editor
from alps_app.gui.settings import AppSettings, recovery_dir
from alps_app.gui.transect_view import cursor_readout, layer_curves, sections
from alps_app.gui.undo_actions import UndoActions
from alps_app.io.radargram import Radargram
from alps_app.picking.commands import AddLayers, Command, RetraceAllLayers, RetraceWithSettings
from alps_app.picking.layers import LayerSet
from alps_app.picking.session import RecoveryStore
from alps_app.picking.transect import FileState, SetDepthModel, Transect
from alps_app.processing.display import DisplayTransform
from alps_app.sample_truth import truth_seeds

TITLE = "Layer picking"

_WORKFLOW = (
    "choose_files",
    "prev_file",
    "next_file",
    "propagate_all",
    "choose_layer_file",
    "import_layers",
    "save_layers",
    "save_layers_as",
    "export_dialog",
    "export",
    "choose_recipe",
    "process",
    "autosave",
    "offer_recovery",
    "confirm_close",
)
"""Methods of :class:`FileWorkflow` the tab offers as its own (menus, app start-up, tests)."""


class PickingTab(QWidget):
    """The layer-picking workspace: control panel, radargram, layer table and track map.

    Attributes
    ----------
    transect
        The model shown.
    workflow
        Its file workflows (open, next, save, ...), also offered as methods of the tab.

    Signals
    -------
    statusMessage(str)
        Cursor position and value, or the outcome of the last action (shown in the status bar).
    """

    statusMessage = Signal(str)

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.settings = AppSettings()
        self.transect = Transect(RecoveryStore(recovery_dir()))
        self.task_panel = TaskPanel(self)
        self.task_panel.busyChanged.connect(lambda _busy: self._update_enabled())
        self.workflow = FileWorkflow(self.transect, self.task_panel, self, self.settings)
        for name in _WORKFLOW:
            setattr(self, name, getattr(self.workflow, name))
        self.view = RadargramView(self)
        self.interaction = PickingInteraction(self.view, self, self)
        self.interaction.modeChanged.connect(self._on_mode)
        self.table_model = LayerTableModel(self.push, self)
        self.table = LayerTable(self.table_model, self)
        self.map = TrackMap(self)
        self.undo_actions = UndoActions(self)
        self.act_undo, self.act_redo = self.undo_actions.undo, self.undo_actions.redo
        self.autosave_timer = AutosaveTimer(self._autosave_due, parent=self)
        self._highlight: int | None = None
        self._last_action = ""
        self._watched: LayerSet | None = None
        build_actions(self)
        build_layout(self)
        self.tracing.changed.connect(self._on_nhp)
        self.display.colormapChanged.connect(self._on_colormap)
        self.display.axesChanged.connect(self._on_axes)
        self.display.permittivityChanged.connect(self._on_permittivity)
        self.display.transformChanged.connect(self._on_display_transform)
        self.display.depth_model.modelChosen.connect(self.set_depth_model)
        self.display.depth_model.failed.connect(lambda message: show_error(self, message))
        self.view.cursorMoved.connect(self._on_cursor)
        self.transect.file_loaded.connect(self._on_file_loaded)
        self.transect.current_changed.connect(self._show_current)
        self.transect.file_state_changed.connect(self._update_title)
        self.transect.files_changed.connect(self._update_map)
        self.transect.depth_model_changed.connect(self._show_depth_model)
        self.interaction.set_mode(Mode.VIEW)
        self._update_enabled()

    def menu_actions(self) -> list[tuple[str, list[Any]]]:
        """Menus for the main window (see :mod:`alps_app.gui.main_window`)."""
        file_menu = [self.act_open, self.act_import, None, self.act_save, self.act_save_as]
        file_menu += [self.act_export, None, self.act_prev, self.act_next, self.act_propagate_all]
        return [
            ("&File", file_menu),
            (
                "&Edit",
                [
                    self.act_undo,
                    self.act_redo,
                    None,
                    *self.mode_actions.values(),
                    None,
                    self.act_next_flag,
                    self.act_retrace_all,
                ],
            ),
            ("&View", list(self.view_actions.values())),
            ("&Processing", [self.act_process, self.act_process_file, self.act_edit_recipe]),
            ("&Help", [self.act_shortcuts]),
        ]

    # --- the model, as the tests and the interaction see it --------------------------------
    @property
    def files(self) -> list[FileState]:
        return self.transect.files

    @property
    def current(self) -> int:
        return self.transect.current

    @property
    def state(self) -> FileState | None:
        """The displayed file, or None."""
        return self.transect.state

    def widget(self) -> QWidget:
        return self

    def current_layerset(self) -> LayerSet | None:
        return self.transect.layerset

    def current_offset(self) -> int:
        return self._sections()[self.current].x_offset if self.state is not None else 0

    def tracing_parameters(self) -> dict[str, Any]:
        """N, H, P (samples) and tracer mode for a new layer, from the Settings group."""
        return self.tracing.parameters()

    def push(self, command: Command) -> bool:
        """Do a core command and record it on the current file's undo stack.

        A command that fails (bad parameters, a seed outside the data) is shown in an error
        dialog and leaves the layers unchanged; returns False then. No edit is made while a
        worker runs (it may be reading the layers); a retrace with new settings is traced in
        one first (:func:`~alps_app.gui.layer_settings.retrace_in_worker`).
        """
        if self.state is None:
            return False
        if self.task_panel.busy:
            self.say("Wait for the running task to finish (or cancel it) before editing.")
            return False
        if isinstance(command, (RetraceWithSettings, RetraceAllLayers)) and not command.traced:
            return retrace_in_worker(self, command)
        try:
            self.transect.push(command)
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

    def show_raw(self, raw: bool) -> bool:
        """The raw/processed toggle: show the file as read or as last processed (undoable;
        the layers follow)."""
        if self.state is None or self.task_panel.busy or not self.transect.show_raw(raw):
            return False
        rg = self.state.radargram
        self.say(("Raw data" if raw else "Processed data") + f": {rg.n_traces} traces")
        return True

    def edit_recipe(self) -> None:
        """Open the recipe editor on the current file (Apply processes it, undoably)."""
        open_recipe_editor(self)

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

    def set_autosave(self, enabled: bool) -> None:
        """Turn the recovery-file autosave on or off (off for throwaway runs: screenshots)."""
        self.autosave_timer.set_enabled(enabled)

    def open_files(self, paths, wait: bool = False, layersets=None) -> bool:
        """Open the files of a transect and show the first one (see
        :meth:`FileWorkflow.open_files`); ``wait`` blocks until it is shown."""
        started = self.workflow.open_files(paths, layersets)
        if started and wait:
            self.wait_idle()
        return started

    def wait_idle(self, timeout_s: float = 120.0) -> None:
        """Process events until the running task (if any) has finished."""
        deadline = QDeadlineTimer(int(timeout_s * 1000))
        loop = QEventLoop()
        while (self.task_panel.busy or self.new_layers.busy) and not deadline.hasExpired():
            loop.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 50)

    # --- demo ------------------------------------------------------------------------------
    def pick_demo_layers(self) -> int:
        """Trace the resolvable layers of the sample transect on the displayed file.

        Seeds come from the sample's ground truth at the middle trace; the layers are traced
        together (one undo step). Returns the number of layers added (0 for a file that is
        not part of the sample transect).
        """
        state = self.state
        if state is None:
            return 0
        seeds = truth_seeds(state.path, state.layerset.n_traces // 2)
        if not seeds:
            return 0
        params = self.tracing_parameters()
        return len(seeds) if self.push(AddLayers(state.layerset, seeds, **params)) else 0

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

    # --- showing the model -----------------------------------------------------------------
    def _on_file_loaded(self, index: int) -> None:
        stack = self.files[index].stack
        stack.index_changed.connect(self._edited, unique=True)
        stack.clean_changed.connect(self._update_title, unique=True)
        if index == self.current:
            self._show_current(index)
        self._update_map()

    def _autosave_due(self) -> None:
        self.workflow.autosave()
        self._update_title()

    def _edited(self, *_args: Any) -> None:
        self._update_title()
        self.autosave_timer.edited()

    def _show_current(self, index: int) -> None:
        """Display file ``index`` (with the previous file adjacent when it is loaded)."""
        self._disconnect_layerset()
        state = self.files[index]
        self.undo_actions.bind(state.stack)
        layerset = state.layerset
        for signal in (layerset.layer_added, layerset.layer_removed):
            signal.connect(self._on_layers_changed)
        layerset.layer_changed.connect(self._on_layers_edited)
        layerset.surface_changed.connect(self._on_surface_edited)
        self._watched = layerset
        rg = state.radargram
        self._show_depth_model(self.transect.depth_model, quiet=True)
        self._show_sections()
        self.interaction.set_mode(self.interaction.mode)
        self._init_contrast(rg)
        self.view.show_current()
        self.table_model.set_layerset(layerset)
        self._update_map()
        self.history.setPlainText(
            "\n".join(f"{i + 1}. {s.name} {s.params}" for i, s in enumerate(rg.history))
            or "(raw data: no processing)"
        )
        self.raw_toggle.blockSignals(True)
        self.raw_toggle.setChecked(not rg.history)
        self.raw_toggle.setEnabled(self.transect.has_processed())
        self.raw_toggle.blockSignals(False)
        self._update_title()
        self._update_enabled()

    def show_file(self, index: int) -> None:
        """Show opened file ``index``."""
        self.transect.show(index)

    def _sections(self):
        return sections(self.files)

    def _show_sections(self) -> None:
        by_index = self._sections()
        indices = [i for i in (self.current - 1, self.current) if i in by_index]
        shown = [by_index[i] for i in indices]
        surfaces = [self.files[i].layerset.ref.surface_rows() for i in indices]
        self.view.set_sections(shown, by_index[self.current], surfaces)
        self._draw_layers()

    def _disconnect_layerset(self) -> None:
        if self._watched is not None:
            w = self._watched
            for signal in (w.layer_added, w.layer_removed):
                signal.disconnect(self._on_layers_changed)
            w.layer_changed.disconnect(self._on_layers_edited)
            w.surface_changed.disconnect(self._on_surface_edited)
        self._watched = None

    def _init_contrast(self, rg: Radargram) -> None:
        transform = self.settings.display_of(self.state.path) or DisplayTransform()
        self.display.show_transform(transform)
        self.view.set_display(transform)
        self.display.show_levels(self.view.levels)

    def _on_display_transform(self, transform: DisplayTransform) -> None:
        """The Display group changed: redraw (display only) and remember it for this file."""
        self.view.set_display(transform)
        self.display.show_levels(self.view.levels)
        if self.state is not None:
            self.settings.set_display_of(self.state.path, transform)

    def _on_layers_changed(self, *_args: Any) -> None:
        self._draw_layers()
        self.table_model.refresh()

    def _on_layers_edited(self, ids: tuple[int, ...], *_traces: int) -> None:
        """Picks or attributes of layers ``ids`` changed: redraw them, re-read their rows."""
        self._draw_layers()
        self.table_model.layers_changed(ids)

    def _on_surface_edited(self) -> None:
        self.view.set_surface(self.view.current, self.state.layerset.ref.surface_rows())

    def _draw_layers(self) -> None:
        self.view.set_layers(
            layer_curves(self.files, self.view.sections, self.current, self._highlight)
        )

    def _update_map(self, *_args: Any) -> None:
        self.map.set_tracks(self.workflow.tracks(), self.current)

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
        """The Permittivity box: a constant-permittivity depth model for the whole transect."""
        if self.state is not None and value != self.state.layerset.depth_model.to_dict().get(
            "permittivity"
        ):
            self.set_depth_model(ConstantPermittivity(value))

    def set_depth_model(self, model: DepthModel | None) -> None:
        """Make ``model`` the depth model of the transect (None: each file's permittivity), for
        the depth axis, the read-out and every export; one undoable step."""
        if self.state is not None:
            self.push(SetDepthModel(self.transect, model))

    def _show_depth_model(self, model: DepthModel | None, quiet: bool = False) -> None:
        state = self.state
        if state is None:
            return
        effective = state.layerset.depth_model.to_dict()
        self.display.show_permittivity(effective.get("permittivity", state.radargram.permittivity))
        self.display.depth_model.show_model(model)
        self.view.set_depth_model(model)
        if not quiet:
            self.say(f"Depth model: {state.layerset.depth_model.description}")

    def _on_nhp(self) -> None:
        self.settings.default_nhp = self.tracing.nhp()

    def _on_mode(self, mode: str, title: str, text: str) -> None:
        self.mode_label.setText(f"Mode: {title}")
        self.instructions.setText(text)

    def _update_enabled(self) -> None:
        loaded = self.state is not None and not self.task_panel.busy
        self.undo_actions.set_blocked(self.task_panel.busy)
        for key, button in self.btn.items():
            button.setEnabled(loaded or key == "load")
        for action in file_actions(self):
            action.setEnabled(loaded)
        self.table.setEnabled(loaded)  # no layer edit while a worker reads the layers

    def _update_title(self, *_args: Any) -> None:
        state = self.state
        if state is None:
            self.file_label.setText("No file loaded")
            return
        mark = " (unsaved edits)" if state.modified else ""
        problem = self.workflow.autosave_problem
        warning = f"<br><font color='#b00000'>{problem}</font>" if problem else ""
        self.file_label.setText(
            f"<b>{state.path.name}</b>{mark}<br>file {self.current + 1} of {len(self.files)}, "
            f"{state.radargram.n_traces} traces x {state.radargram.n_samples} samples{warning}"
        )
        window = self.window()
        if window is not self:
            window.setWindowModified(state.modified)

    def _on_cursor(self, x: float, y: float) -> None:
        section = self.view.section_at(x)
        if section is None:
            return
        text, lat, lon = cursor_readout(self.files, section, x, y)
        if self._last_action:
            text += f"   |   {self._last_action}"
        self.statusMessage.emit(text)
        self.map.set_cursor(lat, lon)


def create_tab(parent: QWidget | None = None) -> PickingTab:
    """The "Layer picking" tab (see :mod:`alps_app.gui.tabs`)."""
    return PickingTab(parent)
