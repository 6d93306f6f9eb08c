"""The file side of the picking tab: open, Next/Prev File, propagate, process, save, import,
export, autosave and recovery, as dialogs and worker tasks around the Qt-free
:class:`~alps_app.picking.transect.Transect`.

Every decision about files, sessions and propagation is the transect's; this controller asks
the user, runs the long parts on a :class:`~alps_app.gui.common.TaskPanel` (which hands them an
:class:`~alps_app.progress.Task`) and reports the outcome.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Protocol

import numpy as np
from PySide6.QtWidgets import QWidget

from alps_app.errors import ALPSError
from alps_app.gui import dialogs
from alps_app.gui.common import TaskPanel, show_error
from alps_app.gui.settings import AppSettings
from alps_app.io import read_gps
from alps_app.io.geolocate import sibling_file
from alps_app.picking.commands import Command, ImportLayers
from alps_app.picking.export import export_layers
from alps_app.picking.folder_propagation import FolderPropagation, propagate_through_folder
from alps_app.picking.layer_import import ReplaceLayers, as_copies, loaded_twins
from alps_app.picking.layers import LayerSet
from alps_app.picking.transect import (
    NewerSessionError,
    Transect,
    read_layers_file,
    session_path,
)
from alps_app.processing import load_recipe
from alps_app.processing.recipe import Recipe
from alps_app.processing.summary import describe_change

log = logging.getLogger(__name__)

Track = tuple[np.ndarray, np.ndarray]


class Host(Protocol):
    """What the workflow needs of the tab that shows it."""

    def widget(self) -> QWidget: ...

    def say(self, message: str) -> None: ...

    def push(self, command: Command) -> bool: ...


def gps_track(path: Path) -> Track | None:
    """``(lat, lon)`` of the GPS record (.DZG, else .KML) beside a radargram, for the map."""
    for suffix in (".dzg", ".kml"):
        gps = sibling_file(path, suffix)
        if gps is not None:
            try:
                _, lat, lon, _ = read_gps(gps)
            except ALPSError as exc:
                log.warning("no track for the map: %s", exc)
                return None
            return lat, lon
    return None


class FileWorkflow:
    """User workflows on the files of ``transect``.

    Parameters
    ----------
    transect
        The model.
    tasks
        Runs the long parts off the GUI thread.
    host
        The tab (dialog parent, status messages, undoable edits).
    settings
        Last folder used.
    """

    def __init__(
        self, transect: Transect, tasks: TaskPanel, host: Host, settings: AppSettings
    ) -> None:
        self.transect = transect
        self.tasks = tasks
        self.host = host
        self.settings = settings
        self._gps: dict[Path, Track | None] = {}
        self.autosave_problem = ""
        """Why the last autosave failed ("" when it worked): shown until one succeeds."""
        self.before_close: Callable[[], None] = lambda: None
        """Called first by :meth:`confirm_close` (the tab lets its new layers land)."""

    @property
    def _parent(self) -> QWidget:
        return self.host.widget()

    def tracks(self) -> list[Track | None]:
        """GPS track of every file of the transect (from its data once opened), for the map."""
        out: list[Track | None] = []
        for f in self.transect.files:
            if f.loaded and f.radargram.has_gps:
                out.append((f.radargram.lat, f.radargram.lon))
            else:
                out.append(self._gps.get(f.path))
        return out

    # --- opening -------------------------------------------------------------------------------
    def choose_files(self) -> None:
        """Load GPR File: choose one or more radargrams (a transect, in name order)."""
        names = dialogs.open_file_names(
            self._parent, "Load GPR file(s)", self.settings.last_folder, dialogs.RADARGRAM_FILTER
        )
        if names:
            self.open_files([Path(n) for n in sorted(names)])

    def open_files(
        self,
        paths: Sequence[str | Path],
        layersets: dict[str, LayerSet] | None = None,
    ) -> bool:
        """Make ``paths`` the transect and open its first file in a worker thread.

        ``layersets``: recovered layers by radargram path, used instead of the saved sessions.
        False when the user cancelled (unsaved edits) or another task is running.
        """
        if not paths or self.tasks.busy or not self.confirm_close():
            return False
        paths = [Path(p) for p in paths]
        self.transect.set_paths(paths, layersets)
        self.settings.last_folder = str(paths[0].resolve().parent)
        name = paths[0].name

        def work(task):
            opened = self.transect.read(0, task)
            return opened, {p: gps_track(p) for p in paths}

        def done(result) -> None:
            opened, tracks = result
            self._gps.update(tracks)
            self.transect.attach(0, opened)
            self.transect.show(0)
            if opened.session_path is not None:
                self.host.say(f"Layers loaded from {opened.session_path.name}")

        return self.tasks.run(work, done, label=f"Loading {name}")

    # --- navigation ----------------------------------------------------------------------------
    def _leave_current(self) -> bool:
        """Before showing another file: offer to save unsaved edits (edits stay in memory)."""
        state = self.transect.state
        if state is None or not state.modified:
            return True
        answer = dialogs.ask_save_changes(self._parent, state.path.name)
        if answer == "cancel":
            return False
        if answer == "save":
            return self.save_layers()
        return True

    def prev_file(self) -> None:
        """Go back to the previous file, with its layers and undo history intact."""
        t = self.transect
        if t.current <= 0 or not t.files[t.current - 1].loaded:
            self.host.say("This is the first file of the transect.")
            return
        if self._leave_current():
            t.show(t.current - 1)

    def next_file(self) -> None:
        """Open the next file of the transect (listed, else next in the folder, else chosen),
        processed like the current one, with the layers propagated or imported onto it."""
        t = self.transect
        state = t.state
        if state is None or self.tasks.busy:
            return
        index = t.current + 1
        if index < len(t.files) and t.files[index].loaded:
            if self._leave_current():
                t.show(index)
            return
        if index >= len(t.files):
            path = t.next_path() or self._choose_next(state.path)
            if path is None:
                return
            t.add_file(path)
        name = t.files[index].path.name
        action = dialogs.ask_next_file_action(self._parent, name)
        if action == "cancel" or not self._leave_current():
            return

        def done(opened) -> None:
            t.attach(index, opened)
            t.show(index)
            if action == "import":
                self.choose_layer_file()

        self.tasks.run(
            lambda task: t.read_next(action == "propagate", task), done, label=f"Opening {name}"
        )

    def _choose_next(self, current: Path) -> Path | None:
        name = dialogs.open_file_name(
            self._parent, "Choose the next file", str(current.parent), dialogs.RADARGRAM_FILTER
        )
        return Path(name) if name else None

    def propagate_all(self) -> bool:
        """Propagate the layers through every following file of the transect and its folder,
        opened or not, in a worker thread with progress and Cancel
        (:func:`~alps_app.picking.folder_propagation.propagate_through_folder`): files not
        opened get their session written beside them as each is done, opened files get their
        new layers as one undoable step each. Cancel keeps the files done so far. A file that
        cannot be read is gone past (the progress line names it as it happens) and listed, with
        why, in the summary and a message box at the end. The current file stays displayed."""
        t = self.transect
        state = t.state
        if state is None or self.tasks.busy or not len(state.layerset):
            return False
        targets = t.following()
        if not targets:
            self.host.say("There is no file after this one.")
            return False

        def done(run: FolderPropagation) -> None:
            run.attach(t)
            summary = run.summary(t)
            self.host.say(summary + " Use Next File to review.")
            if run.skipped:
                dialogs.inform(self._parent, "Files skipped", summary)

        return self.tasks.run(
            lambda task: propagate_through_folder(t, targets, task),
            done,
            label=f"Propagating through {len(targets)} file(s)",
            keep_result_on_cancel=True,
        )

    # --- layers in and out ---------------------------------------------------------------------
    def choose_layer_file(self) -> None:
        """Import Layers: from a session (.h5) or an ALPS layer file (*_layers.mat)."""
        state = self.transect.state
        if state is None:
            return
        name = dialogs.open_file_name(
            self._parent, "Import layers", str(state.path.parent), dialogs.LAYER_FILTER
        )
        if name:
            self.import_layers(Path(name))

    def import_layers(self, path: Path) -> bool:
        """Add the layers of a session or ALPS layer file to the current file (undoable).

        When some of them are already loaded (:func:`~alps_app.picking.layer_import.loaded_twins`)
        the user chooses: replace those by the file's version, add them all as copies, or
        cancel.
        """
        layerset = self.transect.layerset
        if layerset is None:
            return False
        try:
            layers = read_layers_file(path, layerset)
        except (ALPSError, OSError) as exc:
            show_error(self._parent, exc)
            return False
        twins = loaded_twins(layerset, layers)
        if not twins:
            return self.host.push(ImportLayers(layerset, layers))
        answer = dialogs.ask_import_loaded(self._parent, Path(path).name, len(twins), len(layers))
        if answer == "replace":
            return self.host.push(ReplaceLayers(layerset, layers, twins))
        if answer == "copies":
            return self.host.push(ImportLayers(layerset, as_copies(layers)))
        return False

    def save_layers(self) -> bool:
        """Save Layers: write the session where it came from, else beside the radargram."""
        return self.transect.state is not None and self._save_to(None)

    def save_layers_as(self) -> bool:
        """Save Layers As: write the session anywhere."""
        state = self.transect.state
        if state is None:
            return False
        suggestion = str(state.session_path or session_path(state.path))
        name = dialogs.save_file_name(
            self._parent, "Save layers as", suggestion, dialogs.SESSION_FILTER
        )
        return bool(name) and self._save_to(Path(name))

    def _save_to(self, path: Path | None) -> bool:
        try:
            try:
                written = self.transect.save(path=path)
            except NewerSessionError as newer:
                if not dialogs.confirm(self._parent, "Replace a newer session?", str(newer)):
                    self.host.say("Not saved: every edit is kept in memory; try Save Layers As.")
                    return False
                written = self.transect.save(path=path, overwrite_newer=True)
        except (ALPSError, OSError) as exc:
            self.host.say("Not saved: every edit is kept in memory; try Save Layers As.")
            show_error(self._parent, exc)
            return False
        self.host.say(f"Layers saved to {written}")
        return True

    def export_dialog(self) -> None:
        """Export: CSV, GeoJSON, KML or ALPS layer file, chosen by the file name."""
        state = self.transect.state
        if state is None:
            return
        suggestion = str(state.path.with_suffix(".csv"))
        name = dialogs.save_file_name(
            self._parent, "Export layers", suggestion, dialogs.EXPORT_FILTER
        )
        if name:
            self.export(Path(name))

    def export(self, path: Path) -> bool:
        """Export the current file's layers to ``path`` (format from its suffix)."""
        try:
            export_layers(path, self.transect.layerset)
        except (ALPSError, OSError) as exc:
            show_error(self._parent, exc)
            return False
        self.host.say(f"Layers exported to {path}")
        return True

    # --- processing ----------------------------------------------------------------------------
    def choose_recipe(self) -> None:
        name = dialogs.open_file_name(
            self._parent, "Processing recipe", self.settings.last_folder, dialogs.RECIPE_FILTER
        )
        if name:
            self.process(name)

    def process(self, recipe_name_or_path: str | Recipe) -> bool:
        """Apply a recipe (preset name, file or :class:`Recipe`) to the current file in a
        worker thread.

        Processing is one undoable step that keeps the layers (mapped through the change of
        the trace axis); the status line says what changed.
        """
        t = self.transect
        state = t.state
        if state is None or self.tasks.busy:
            return False
        try:
            recipe = (
                recipe_name_or_path
                if isinstance(recipe_name_or_path, Recipe)
                else load_recipe(recipe_name_or_path)
            )
        except ALPSError as exc:
            show_error(self._parent, exc)
            return False
        index = t.current
        raw = t.raw_data(index)

        def done(opened) -> None:
            t.attach_processed(opened, index)
            change = describe_change(raw, opened.radargram).replace("\n", "; ")
            self.host.say(f"Processed with {recipe.name or 'recipe'}: {change}")

        return self.tasks.run(
            lambda task: t.process(recipe, index, task), done, label=f"Processing ({recipe.name})"
        )

    # --- data safety ---------------------------------------------------------------------------
    def autosave(self) -> None:
        """Write the recovery file of every file with unsaved edits; a failure is reported and
        the edits stay in memory."""
        failures = self.transect.autosave()
        if failures:
            names = ", ".join(f.path.name for f, _ in failures)
            self.autosave_problem = (
                f"Autosave failed for {names} ({failures[0][1]}); every edit is kept in memory: "
                "save the layers to keep them."
            )
            log.warning(self.autosave_problem)
            self.host.say(self.autosave_problem)
        else:
            self.autosave_problem = ""

    def offer_recovery(self) -> bool:
        """At start-up: offer to restore layers autosaved before a crash. True if restored."""
        t = self.transect
        entries = t.recovery_entries()
        if not entries:
            return False
        lines = [e.describe() for e in entries]
        if not dialogs.ask_restore(self._parent, "\n".join(lines)):
            t.discard_all_recovery()
            return False
        layersets, errors = t.recovered_layersets(entries)
        for exc in errors:
            show_error(self._parent, exc)
        if not layersets:
            return False
        return self.open_files(sorted(layersets), layersets=layersets)

    def confirm_close(self) -> bool:
        """Ask to save each file with unsaved edits; False when the user cancels."""
        self.before_close()
        t = self.transect
        for index, state in enumerate(t.files):
            if not state.modified:
                continue
            answer = dialogs.ask_save_changes(self._parent, state.path.name)
            if answer == "cancel":
                return False
            if answer == "save":
                t.show(index)
                if not self.save_layers():
                    return False
        t.discard_recovery()
        return True
