"""The recipe editor: build a processing recipe step by step and see it on the current view.

Steps are added from the list of :data:`~alps_app.processing.recipe.STEPS`, removed and
reordered; the selected step's parameters are edited in a table with their units ("auto" leaves
a parameter to the step, e.g. the band-pass derived from the antenna). Recipes are loaded from
and saved to TOML (or JSON) files. A preview applies the recipe to the raw data of the traces
shown in the main view (at most :data:`PREVIEW_TRACES` of them) a moment after the last change
(:data:`PREVIEW_DELAY_MS`), in a worker thread with progress and Cancel (the one
progress/cancel protocol, :class:`~alps_app.gui.common.TaskPanel`), display image included, so
editing never waits for it; a change while it runs cancels it and previews the new recipe. A
recipe that cannot work on the file says why there, naming the step. *Apply* processes the
whole file with the recipe, as the one undoable processing step of the file.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import (
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QListWidget,
    QPushButton,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from alps_app.errors import ALPSError
from alps_app.gui import dialogs
from alps_app.gui.common import TaskPanel, error_text, show_error
from alps_app.gui.display_cache import detected_surface, display_entry
from alps_app.gui.radargram_view import RadargramView, Section
from alps_app.io.radargram import ProcessingStep, Radargram
from alps_app.processing.crop import crop_distance
from alps_app.processing.display import DisplayTransform
from alps_app.processing.recipe import (
    SKIPPED_KEY,
    STEPS,
    Recipe,
    apply_recipe,
    load_recipe,
    recipe_from_history,
    save_recipe,
    validate_step,
)
from alps_app.processing.recipe_parameters import (
    format_value,
    parameter_unit,
    parse_value,
    step_defaults,
)
from alps_app.progress import Task

PREVIEW_TRACES = 1500
"""Most traces of the current view the preview processes (the middle ones of a wider view)."""

PREVIEW_DELAY_MS = 300
"""Pause after the last change before the preview is recomputed."""


class RecipeEditor(QDialog):
    """Edit a recipe, preview it on ``raw`` traces ``view_traces`` (half-open), apply it.

    Parameters
    ----------
    raw
        The current file's data as read (None: no preview).
    view_traces
        Traces of ``raw`` shown in the main view.
    display
        The main view's display transform, used for the preview too.
    """

    def __init__(
        self,
        recipe: Recipe,
        raw: Radargram | None = None,
        view_traces: tuple[int, int] = (0, 0),
        display: DisplayTransform | None = None,
        parent: QWidget | None = None,
    ) -> None:
        super().__init__(parent)
        self.setWindowTitle("Processing recipe")
        self.resize(1000, 640)
        self.name = recipe.name
        self._steps: list[tuple[str, dict[str, Any]]] = []
        self._raw, self._display = raw, display or DisplayTransform()
        self._view_traces = _preview_range(view_traces, raw)
        self.previewed: Radargram | None = None

        self.steps_list = QListWidget(self)
        self.step_choice = QComboBox(self)
        self.step_choice.addItems(list(STEPS))
        self.params = QTableWidget(0, 3, self)
        self.params.setHorizontalHeaderLabels(["Parameter", "Value", "Unit"])
        self.params.horizontalHeader().setStretchLastSection(True)
        self.params.verticalHeader().setVisible(False)
        self.message = QLabel("", self)
        self.message.setWordWrap(True)
        self.preview = RadargramView(self)
        self.preview.setMinimumSize(420, 300)
        self.preview.set_display(self._display)
        self.preview_tasks = TaskPanel(self)
        self._preview_due = False
        self.buttons = {
            name: QPushButton(text, self)
            for name, text in (
                ("add", "Add"),
                ("remove", "Remove"),
                ("up", "Up"),
                ("down", "Down"),
                ("load", "Load..."),
                ("save", "Save..."),
            )
        }
        self.box = QDialogButtonBox(self)
        self.apply_button = self.box.addButton("Apply", QDialogButtonBox.ButtonRole.AcceptRole)
        self.box.addButton(QDialogButtonBox.StandardButton.Cancel)
        self._layout()
        self._connect()
        self._preview_timer = QTimer(self, singleShot=True, interval=PREVIEW_DELAY_MS)
        self._preview_timer.timeout.connect(self.update_preview)
        self.set_recipe(recipe)

    def _layout(self) -> None:
        left = QGridLayout()
        left.addWidget(QLabel("Steps, in order:", self), 0, 0, 1, 3)
        left.addWidget(self.steps_list, 1, 0, 1, 3)
        left.addWidget(self.step_choice, 2, 0, 1, 2)
        left.addWidget(self.buttons["add"], 2, 2)
        for col, name in enumerate(("remove", "up", "down")):
            left.addWidget(self.buttons[name], 3, col)
        hint = QLabel("Parameters of the selected step ('auto': from the file):", self)
        left.addWidget(hint, 4, 0, 1, 3)
        left.addWidget(self.params, 5, 0, 1, 3)
        files = QHBoxLayout()
        files.addWidget(self.buttons["load"])
        files.addWidget(self.buttons["save"])
        left.addLayout(files, 6, 0, 1, 3)
        right = QVBoxLayout()
        right.addWidget(QLabel("Preview on the traces of the current view:", self))
        right.addWidget(self.preview, 1)
        right.addWidget(self.preview_tasks)
        right.addWidget(self.message)
        body = QHBoxLayout()
        body.addLayout(left, 2)
        body.addLayout(right, 3)
        outer = QVBoxLayout(self)
        outer.addLayout(body)
        outer.addWidget(self.box)

    def _connect(self) -> None:
        actions: dict[str, Callable[[], None]] = {
            "add": self.add_step,
            "remove": self.remove_step,
            "up": lambda: self.move_step(-1),
            "down": lambda: self.move_step(1),
            "load": self.load,
            "save": self.save,
        }
        for name, action in actions.items():
            self.buttons[name].clicked.connect(action)
        self.steps_list.currentRowChanged.connect(self._fill_params)
        self.params.itemChanged.connect(self._on_param_edited)
        self.box.accepted.connect(self._accept)
        self.box.rejected.connect(self.reject)
        self.finished.connect(self._stop_preview)
        self.preview_tasks.busyChanged.connect(self._preview_ended)

    # --- the recipe ------------------------------------------------------------------------------
    def recipe(self) -> Recipe:
        """The recipe as edited (validated)."""
        return Recipe(tuple(validate_step(n, p) for n, p in self._steps), self.name)

    def set_recipe(self, recipe: Recipe) -> None:
        self.name = recipe.name
        self._steps = [(s.name, dict(s.params)) for s in recipe.steps]
        self._fill_steps(0)

    def add_step(self) -> None:
        """Add the step chosen in the list after the selected one."""
        row = self.steps_list.currentRow() + 1 if self._steps else 0
        self._steps.insert(row, (self.step_choice.currentText(), {}))
        self._fill_steps(row)

    def remove_step(self) -> None:
        row = self.steps_list.currentRow()
        if 0 <= row < len(self._steps):
            del self._steps[row]
            self._fill_steps(min(row, len(self._steps) - 1))

    def move_step(self, by: int) -> None:
        """Move the selected step ``by`` places (-1 up, +1 down)."""
        row = self.steps_list.currentRow()
        new = row + by
        if 0 <= row < len(self._steps) and 0 <= new < len(self._steps):
            self._steps[row], self._steps[new] = self._steps[new], self._steps[row]
            self._fill_steps(new)

    def load(self) -> None:
        name = dialogs.open_file_name(self, "Load recipe", "", dialogs.RECIPE_FILTER)
        if name:
            try:
                self.set_recipe(load_recipe(name))
            except ALPSError as exc:
                show_error(self, exc)

    def save(self) -> None:
        name = dialogs.save_file_name(self, "Save recipe", self.name, dialogs.RECIPE_FILTER)
        if name:
            try:
                path = save_recipe(self.recipe(), name)
            except (ALPSError, OSError) as exc:
                show_error(self, exc)
                return
            self.name = path.stem
            self.message.setText(f"Saved {path.name}")

    def _accept(self) -> None:
        try:
            self.recipe()
        except ALPSError as exc:
            show_error(self, exc)
            return
        self.accept()

    # --- widgets ---------------------------------------------------------------------------------
    def _fill_steps(self, select: int) -> None:
        self.steps_list.blockSignals(True)
        self.steps_list.clear()
        self.steps_list.addItems([""] * len(self._steps))
        self._label_steps()
        self.steps_list.blockSignals(False)
        self.steps_list.setCurrentRow(select if self._steps else -1)
        self._fill_params(self.steps_list.currentRow())
        self._preview_timer.start()

    def _label_steps(self) -> None:
        for i, (name, params) in enumerate(self._steps):
            given = ", ".join(f"{k}={format_value(v)}" for k, v in params.items())
            self.steps_list.item(i).setText(f"{i + 1}. {name}" + (f" ({given})" if given else ""))

    def _fill_params(self, row: int) -> None:
        self.params.blockSignals(True)
        self.params.setRowCount(0)
        if 0 <= row < len(self._steps):
            name, params = self._steps[row]
            for i, (key, default) in enumerate(step_defaults(name).items()):
                self.params.insertRow(i)
                cells = (key, format_value(params.get(key, default)), parameter_unit(key))
                for col, text in enumerate(cells):
                    item = QTableWidgetItem(text)
                    if col != 1:
                        item.setFlags(item.flags() & ~Qt.ItemFlag.ItemIsEditable)
                    self.params.setItem(i, col, item)
        self.params.blockSignals(False)

    def _on_param_edited(self, item: QTableWidgetItem) -> None:
        row = self.steps_list.currentRow()
        if item.column() != 1 or not 0 <= row < len(self._steps):
            return
        name, params = self._steps[row]
        key = self.params.item(item.row(), 0).text()
        try:
            value = parse_value(name, key, item.text())
        except ALPSError as exc:
            self.message.setText(f"<font color='#b00000'>{exc}</font>")
            value = params.get(key, step_defaults(name)[key])
        else:
            if value is None:
                params.pop(key, None)
            else:
                params[key] = value
            self._label_steps()
            self._preview_timer.start()
        self.params.blockSignals(True)
        item.setText(format_value(params.get(key, value)))
        self.params.blockSignals(False)

    # --- preview ---------------------------------------------------------------------------------
    def update_preview(self) -> None:
        """Preview the recipe as it stands in a worker; if one is running, cancel it and
        start again when it has stopped."""
        if self._raw is None:
            return
        try:
            recipe = self.recipe()
        except ALPSError as exc:
            self.message.setText(f"<font color='#b00000'>Preview: {exc}</font>")
            return
        if self.preview_tasks.busy:
            self._preview_due = True
            self.preview_tasks.cancel()
            return
        self._preview_due = False
        raw, (t0, t1), display = self._raw, self._view_traces, self._display
        self.preview_tasks.run(
            lambda task: _preview(raw, t0, t1, recipe, display, task),
            self._show_preview,
            label="Preview",
            on_error=self._preview_failed,
        )

    def _preview_ended(self, busy: bool) -> None:
        if not busy and self._preview_due and self.isVisible():
            self.update_preview()

    def _stop_preview(self) -> None:
        self._preview_due = False
        self.preview_tasks.cancel()

    def _preview_failed(self, exc: BaseException) -> None:
        if not self._preview_due:
            self.message.setText(f"<font color='#b00000'>Preview: {error_text(exc)[0]}</font>")

    def _show_preview(self, result: tuple) -> None:
        if self._preview_due:  # the recipe changed while this ran: its preview comes next
            return
        part, done, surface, entry = result
        self.previewed = done
        self.preview.offer(done, surface, entry)
        section = Section(done, 0)
        self.preview.set_sections([section], section)
        self.preview.show_current()
        skipped = [s.name for s in done.history if isinstance(s, ProcessingStep) and _skipped(s)]
        note = f"; skipped: {', '.join(skipped)}" if skipped else ""
        t0, t1 = self._view_traces
        self.message.setText(
            f"Preview of traces {t0}-{t1 - 1}: {part.n_traces} traces x {part.n_samples} "
            f"samples -> {done.n_traces} x {done.n_samples}{note}"
        )


def _preview(
    raw: Radargram,
    t0: int,
    t1: int,
    recipe: Recipe,
    display: DisplayTransform,
    task: Task,
) -> tuple[Radargram, Radargram, np.ndarray, tuple]:
    """Traces ``t0..t1`` (half-open) of ``raw`` processed with ``recipe``, with the surface and
    display entry of the result through ``display`` (worker thread)."""
    part = crop_distance(raw, start_trace=t0, end_trace=t1)
    done = apply_recipe(part, recipe, task=task.sub(0.0, 0.8))
    task.check("preview")
    surface = detected_surface(done)
    task.progress(0.9, "Preview: display")
    return part, done, surface, display_entry(done, display, surface)


def _skipped(step: ProcessingStep) -> bool:
    return SKIPPED_KEY in step.params


def _preview_range(traces: tuple[int, int], raw: Radargram | None) -> tuple[int, int]:
    """The traces to preview: those of the view, at most :data:`PREVIEW_TRACES` in the middle."""
    if raw is None:
        return 0, 0
    t0, t1 = max(0, int(traces[0])), min(raw.n_traces, int(traces[1]))
    if t1 - t0 < 2:
        t0, t1 = 0, raw.n_traces
    if t1 - t0 > PREVIEW_TRACES:
        middle = (t0 + t1) // 2
        t0 = middle - PREVIEW_TRACES // 2
        t1 = t0 + PREVIEW_TRACES
    return t0, t1


def open_recipe_editor(tab: Any) -> RecipeEditor | None:
    """Open the editor on the picking tab's current file: its last recipe (the default preset
    when it was never processed), previewed on the traces in view; Apply processes the file
    (:meth:`~alps_app.gui.file_workflow.FileWorkflow.process`). The dialog is not modal and
    is kept as ``tab.recipe_editor``."""
    state = tab.state
    if state is None:
        return None
    shown = state.radargram
    raw = tab.transect.raw_data()
    history = [s for s in shown.history if s.name in STEPS]
    recipe = recipe_from_history(history, "current") if history else load_recipe("default")
    x0, x1 = (v - tab.current_offset() for v in tab.view.viewbox.viewRange()[0])
    traces = np.array([x0, x1])
    if shown is not raw and shown.source_trace is not None:
        index = np.arange(shown.n_traces, dtype=float)
        traces = np.interp(traces, index, np.asarray(shown.source_trace, dtype=float))
    editor = RecipeEditor(
        recipe, raw, (int(np.floor(traces[0])), int(np.ceil(traces[1])) + 1), tab.view.display, tab
    )
    editor.accepted.connect(lambda: tab.workflow.process(editor.recipe()))
    tab.recipe_editor = editor
    editor.open()
    return editor
