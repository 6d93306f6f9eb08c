"""The files of a transect being picked, without Qt: ALPS' Load GPR File, Next File, Save Layers.

A :class:`Transect` holds the radargram files of one survey line in order and the one shown
(``current``). Each :class:`FileState` has its radargram (once opened), processing state (the
radargram's history), :class:`~alps_app.picking.layers.LayerSet` and
:class:`~alps_app.picking.commands.CommandStack`, so every file keeps its own undo history. The
transect is evented with psygnal (like napari's models): the GUI binds widgets to its signals
and to each file's stack, scripts and the command line call the same methods.

Policies held here, once:

* **Session path** (:func:`session_path`): the session of ``line1.DZT`` is ``line1_layers.h5``
  beside it (or in an output folder); Save Layers, opening a file and ``alps-cli propagate``
  all use it, so a session written by the command line is found when the file is opened.
* **Re-processing like the session** (:func:`process_like`): a reopened session and the next
  files of a transect get the processing steps of the data the layers were picked on.
* **Next in folder** (:func:`next_in_folder`): after the last listed file comes the next file
  by name with the same suffix in the same folder.
* **Propagation** (:meth:`Transect.read_next`, :meth:`Transect.propagate_following`): layers
  continue from the current file into the next one, or through every following file of the
  transect and folder, opened or not. A file that already has layers (opened, or with a saved
  session) keeps them; only layers it does not have yet are added, as one undoable step.
* **Depth model** (:attr:`Transect.depth_model`, :meth:`Transect.set_depth_model`): one per
  transect, held by every opened file's layers (so each session saves it); the first file
  opened brings the model of its session, every file opened after it gets the transect's, and
  a change is one undoable step (:class:`SetDepthModel`).
* **Recovery** (:meth:`Transect.autosave`, :meth:`Transect.recovered_layersets`): files with
  unsaved edits are written to a :class:`~alps_app.picking.session.RecoveryStore`; a clean save
  removes a file's recovery state. :mod:`alps_app.picking.autosave` says *when* to autosave.
* **Never over newer layers** (:meth:`Transect.save`): Save Layers refuses, with
  :class:`NewerSessionError`, to replace a session file written after the layers in memory
  were in step with it (a stale recovery accepted after the session was saved again, or
  another program's save); the caller asks, then saves with ``overwrite_newer=True``.

Long work (reading, processing, propagating) is split into a pure ``read_*`` / ``process``
part that may run on a worker thread and takes a :class:`~alps_app.progress.Task`, and an
``attach_*`` part that changes the model (on the thread that owns it).
"""

from __future__ import annotations

import json
import logging
import os
import time
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from psygnal import Signal

from alps_app.depth import DepthModel
from alps_app.errors import ALPSError, ALPSFormatError, ALPSParameterError
from alps_app.io import read_radargram
from alps_app.io.radargram import ProcessingStep, Radargram
from alps_app.picking.commands import Command, CommandStack, ImportLayers
from alps_app.picking.export import GIS_SUFFIXES, export_layers
from alps_app.picking.layer_sources import SESSION_SUFFIXES, read_layer_source
from alps_app.picking.layers import Layer, LayerSet
from alps_app.picking.propagation import PropagationCancelled, propagate_layerset
from alps_app.picking.reprocess import ReplaceData, map_layerset, with_source_traces
from alps_app.picking.session import RecoveryEntry, RecoveryStore, load_session, save_session
from alps_app.picking.tracer import warm_up
from alps_app.processing import Recipe, apply_recipe, recipe_from_history
from alps_app.progress import Task, ensure_task

log = logging.getLogger(__name__)

SESSION_SUFFIX = "_layers.h5"
"""Suffix of a radargram's session file (``line1.DZT`` -> ``line1_layers.h5``)."""

Reader = Callable[[Path], Radargram]
"""Reads a radargram file (default :func:`alps_app.io.read_radargram`)."""


# --- file policies -----------------------------------------------------------------------------
def session_path(
    radargram_path: str | os.PathLike[str], folder: str | os.PathLike[str] | None = None
) -> Path:
    """The session file of ``radargram_path``: ``<stem>_layers.h5`` beside it or in ``folder``."""
    p = Path(radargram_path)
    return (Path(folder) if folder is not None else p.parent) / f"{p.stem}{SESSION_SUFFIX}"


def write_layers(path: str | os.PathLike[str], layerset: LayerSet, crs: str | None = None) -> Path:
    """Write ``layerset`` to ``path``: a session for ``.h5``/``.hdf5``, else an export
    (:func:`~alps_app.picking.export.export_layers`: CSV, GeoJSON, KML, ALPS ``.mat``,
    GeoPackage, Shapefile; ``crs`` as there)."""
    if Path(path).suffix.lower() in SESSION_SUFFIXES:
        if crs is not None:
            raise ALPSParameterError("a session file keeps WGS84 positions; --crs does not apply")
        return save_session(path, layerset)
    return export_layers(path, layerset, crs)


def _same_kind(path: Path) -> list[Path]:
    suffix = path.suffix.lower()
    return sorted(p for p in path.parent.iterdir() if p.suffix.lower() == suffix and p.is_file())


def next_in_folder(path: str | os.PathLike[str]) -> Path | None:
    """The file after ``path`` (by name) with the same suffix in its folder, or None."""
    later = following_in_folder(path)
    return later[0] if later else None


def following_in_folder(path: str | os.PathLike[str]) -> list[Path]:
    """Every file after ``path`` (by name) with the same suffix in its folder, in name order."""
    p = Path(path)
    return [s for s in _same_kind(p) if s.name > p.name]


def process_like(
    rg: Radargram, history: Sequence[ProcessingStep], task: Task | None = None
) -> Radargram:
    """Apply to freshly read data the processing steps of ``history`` it has not had yet.

    ``history`` is the processing history of the data the layers were picked on; it starts with
    the reading steps that ``rg`` has too. Processed data track the raw trace each of their
    traces comes from (``source_trace``), so layers map back to the raw data.
    """
    recipe = recipe_from_history(tuple(history)[len(rg.history) :])
    return apply_recipe(with_source_traces(rg), recipe, task=task) if len(recipe) else rg


class NewerSessionError(ALPSError):
    """Save Layers would replace a session file written after the layers in memory.

    Attributes
    ----------
    path
        The session file.
    saved_at
        Its modification time, POSIX s.
    synced_at
        Up to when the layers hold its saved states (None: they never did).
    recovered
        The layers come from a recovery file.
    """

    def __init__(
        self, path: Path, saved_at: float, synced_at: float | None, recovered: bool
    ) -> None:
        self.path, self.saved_at, self.synced_at = path, saved_at, synced_at
        self.recovered = recovered
        saved = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(saved_at))
        if recovered and synced_at is not None:
            when = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(synced_at))
            these = f"the recovered layers (autosaved {when})"
        elif synced_at is not None:
            these = "the layers being saved"
        else:
            these = "these new layers"
        super().__init__(
            f"{path} was saved {saved}, after {these}; saving would replace newer layers"
        )


def _modified_at(path: Path) -> float | None:
    """Modification time of ``path`` (POSIX s), None when there is no such file."""
    try:
        return path.stat().st_mtime
    except OSError:
        return None


# --- one file ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class OpenedFile:
    """A file read (off the model's thread) and ready for :meth:`Transect.attach`.

    Attributes
    ----------
    radargram, layerset
        The data as shown (processed like the layers) and its layers.
    session_path
        Session file the layers came from or, for recovered layers, belong to (None: new).
    recovered
        The layers come from a recovery file.
    synced_at
        POSIX time up to which the layers hold every saved state of ``session_path``: its
        modification time when read from it, the autosave time when recovered (None: new).
    propagated
        Layers continued from the previous file, added as one undoable step by ``attach``.
    raw
        The data as read when ``radargram`` is processed (a session's recipe re-applied), so
        the raw/processed switch works after reopening; None when the data are shown as read.
    """

    radargram: Radargram
    layerset: LayerSet
    session_path: Path | None = None
    recovered: bool = False
    propagated: tuple[Layer, ...] = ()
    synced_at: float | None = None
    raw: Radargram | None = None


def depth_model_key(model: DepthModel | None) -> str | None:
    """A comparable description of a depth model (None: each radargram's permittivity)."""
    return None if model is None else json.dumps(model.to_dict(), sort_keys=True, default=str)


@dataclass(eq=False)
class FileState:
    """One file of the transect: its data, its layers and their own undo history.

    Attributes
    ----------
    path
        The radargram file.
    stack
        Undo history of this file's edits (going to another file keeps it intact).
    radargram, layerset
        Loaded data and layers (None until the file is opened).
    session_path
        Session file the layers were loaded from or last saved to (None: never saved).
    recovered
        The layers were restored from a recovery file and not saved since.
    synced_at
        POSIX time up to which the layers hold every saved state of the session file (see
        :attr:`OpenedFile.synced_at`); a session file changed later is newer than them.
    saved_depth_model
        :func:`depth_model_key` of the depth model the saved layers hold: a transect-wide
        change of depth model leaves every opened file with another one unsaved.
    distance
        Along-track distance of every trace (m), cached when the data are attached.
    """

    path: Path
    stack: CommandStack = field(default_factory=CommandStack)
    radargram: Radargram | None = None
    layerset: LayerSet | None = None
    session_path: Path | None = None
    recovered: bool = False
    synced_at: float | None = None
    saved_depth_model: str | None = None
    distance: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def loaded(self) -> bool:
        return self.radargram is not None and self.layerset is not None

    @property
    def modified(self) -> bool:
        """True when the layers have edits that are not saved (a new depth model included)."""
        if not self.loaded:
            return False
        new_model = depth_model_key(self.layers.chosen_depth_model) != self.saved_depth_model
        return self.recovered or self.stack.modified or new_model

    @property
    def layers(self) -> LayerSet:
        """The layer set; raises :class:`ALPSParameterError` when the file is not opened."""
        if self.layerset is None:
            raise ALPSParameterError(f"{self.path.name} is not opened")
        return self.layerset

    @property
    def data(self) -> Radargram:
        """The radargram; raises :class:`ALPSParameterError` when the file is not opened."""
        if self.radargram is None:
            raise ALPSParameterError(f"{self.path.name} is not opened")
        return self.radargram

    def set_data(self, radargram: Radargram, layerset: LayerSet) -> None:
        """Attach loaded data and layers (and cache the along-track distance, m)."""
        self.radargram = radargram
        self.layerset = layerset
        self.distance = radargram.distance_m()


def read_layers_file(path: str | os.PathLike[str], layerset: LayerSet) -> tuple[Layer, ...]:
    """The layers of a session, ALPS layer file or ImpDAR file, to import into ``layerset``.

    Raises
    ------
    ALPSFormatError, ALPSParameterError
        Unreadable file, or layers over another number of traces than ``layerset``.
    """
    p = Path(path)
    source = read_layer_source(p, layerset.radargram)
    if source.n_traces != layerset.n_traces:
        raise ALPSParameterError(
            f"{p.name} has layers over {source.n_traces} traces, "
            f"the radargram has {layerset.n_traces}"
        )
    return source.snapshot()


def propagate_command(layerset: LayerSet, layers: Iterable[Layer]) -> ImportLayers:
    """The undoable step adding propagated ``layers`` to ``layerset``."""
    command = ImportLayers(layerset, layers)
    command.text = f"Propagate {len(command.layers)} layer(s)"
    return command


@dataclass(frozen=True)
class Propagation:
    """The layers of one following file after :meth:`Transect.propagate_following`.

    Attributes
    ----------
    index
        The file in :attr:`Transect.files`.
    radargram
        The file as read and processed (None when it was already opened, or not kept).
    layerset
        Its layers after propagation: those it had plus the new ones, linked to the previous
        file (what a session of the file holds).
    new_layers
        The propagated layers it did not have.
    session_path
        Session the existing layers came from (None: none).
    raw
        The file as read when ``radargram`` was processed from it (None: shown as read, or
        not kept), so the raw/processed switch works once the file is attached.
    """

    index: int
    radargram: Radargram | None
    layerset: LayerSet
    new_layers: tuple[Layer, ...]
    session_path: Path | None = None
    raw: Radargram | None = None


@dataclass(frozen=True)
class SkippedFile:
    """A following file that propagation could not read and went past.

    Attributes
    ----------
    index
        The file in :attr:`Transect.files`.
    path
        The radargram file.
    error
        Why: the typed error of reading the file, processing it or reading its session.
    """

    index: int
    path: Path
    error: ALPSError | OSError

    @property
    def reason(self) -> str:
        """What is wrong with the file, without its path (it is in :attr:`path`)."""
        exc = self.error
        if isinstance(exc, ALPSFormatError):
            where = "" if Path(exc.path) == self.path else f"{Path(exc.path).name}: "
            return where + exc.reason
        if isinstance(exc, OSError) and exc.strerror:
            return exc.strerror
        return str(exc)

    def describe(self) -> str:
        """``"line2.DZT (truncated after 12 traces)"``."""
        return f"{self.path.name} ({self.reason})"


class SetDepthModel(Command):
    """Make ``model`` the depth model of a transect and of every opened file's layers.

    ``model`` None is the constant permittivity of each radargram's header. Undo gives every
    file the model it had (files opened since then: the transect's previous model).
    """

    def __init__(self, transect: Transect, model: DepthModel | None) -> None:
        layerset = transect.layerset
        if layerset is None:
            raise ALPSParameterError("open a file before choosing its depth model")
        super().__init__(layerset, "Set the depth model")
        self.transect = transect
        self.model = model
        self.previous = transect.depth_model
        self.before = {id(ls): ls.chosen_depth_model for ls in transect.opened_layersets()}

    def do(self) -> None:
        self.transect.apply_depth_model(self.model, lambda _layerset: self.model)

    def undo(self) -> None:
        self.transect.apply_depth_model(
            self.previous, lambda layerset: self.before.get(id(layerset), self.previous)
        )


# --- the transect ------------------------------------------------------------------------------
class Transect:
    """The files of one transect, the current one, and what is done to them.

    Parameters
    ----------
    recovery
        Where autosaves go (None: no autosave).
    reader
        Reads a radargram file (default :func:`alps_app.io.read_radargram`); it may process.
    use_sessions
        Open a file with the session saved beside it (:func:`session_path`) when there is one.
    undo_limit
        Maximum commands in each file's undo history (0: unlimited).

    Signals
    -------
    files_changed()
        The list of files changed (opened, or extended from the folder).
    current_changed(index)
        Another file is shown.
    file_loaded(index)
        File ``index`` got its data and layers.
    file_state_changed(index)
        Saved, recovered or re-processed: titles and "unsaved" marks must be refreshed.
    depth_model_changed(model)
        The transect's depth model changed (None: each radargram's permittivity).
    """

    depth_model_changed = Signal(object)
    files_changed = Signal()
    current_changed = Signal(int)
    file_loaded = Signal(int)
    file_state_changed = Signal(int)

    def __init__(
        self,
        recovery: RecoveryStore | None = None,
        *,
        reader: Reader | None = None,
        use_sessions: bool = True,
        undo_limit: int = 0,
    ) -> None:
        self.recovery = recovery
        self.reader: Reader = reader or read_radargram
        self.use_sessions = use_sessions
        self.undo_limit = undo_limit
        self.files: list[FileState] = []
        self.current = -1
        self.depth_model: DepthModel | None = None
        self._recovered: dict[str, LayerSet] = {}
        self._recovery_entries: dict[str, RecoveryEntry] = {}
        self._raw: dict[Path, Radargram] = {}
        self._processed: dict[Path, Radargram] = {}

    @classmethod
    def continuing(
        cls,
        layerset: LayerSet,
        paths: Sequence[str | os.PathLike[str]],
        *,
        reader: Reader | None = None,
        use_sessions: bool = True,
    ) -> Transect:
        """A transect whose current file is known by its layers only (a session, its data not
        loaded), followed by ``paths``: what ``alps-cli propagate`` works on."""
        transect = cls(reader=reader, use_sessions=use_sessions)
        first = FileState(Path(layerset.ref.source), layerset=layerset)
        transect.files = [first, *(transect._new_file(p) for p in paths)]
        transect.current = 0
        transect.depth_model = layerset.chosen_depth_model
        return transect

    @classmethod
    def of_layers(cls, layersets: Sequence[LayerSet]) -> Transect:
        """A transect of files known by their layers only (sessions, their data not loaded),
        the first one current, with its depth model: what ``alps-cli export`` writes."""
        if not layersets:
            raise ALPSParameterError("a transect needs the layers of at least one file")
        transect = cls(use_sessions=False)
        transect.files = [FileState(Path(ls.ref.source), layerset=ls) for ls in layersets]
        transect.current = 0
        transect.depth_model = layersets[0].chosen_depth_model
        return transect

    # --- access -------------------------------------------------------------------------------
    @property
    def state(self) -> FileState | None:
        """The current file, or None."""
        return self.files[self.current] if 0 <= self.current < len(self.files) else None

    @property
    def layerset(self) -> LayerSet | None:
        """Layers of the current file, or None."""
        state = self.state
        return None if state is None else state.layerset

    def _file(self, index: int | None) -> FileState:
        i = self.current if index is None else index
        if not 0 <= i < len(self.files):
            raise ALPSParameterError(f"there is no file {i} in a transect of {len(self.files)}")
        return self.files[i]

    def _loaded(self, index: int | None) -> FileState:
        f = self._file(index)
        if not f.loaded:
            raise ALPSParameterError(f"{f.path.name} is not opened")
        return f

    def __len__(self) -> int:
        return len(self.files)

    def _new_file(self, path: str | os.PathLike[str]) -> FileState:
        return FileState(Path(path), CommandStack(self.undo_limit))

    # --- opening ------------------------------------------------------------------------------
    def set_paths(
        self,
        paths: Sequence[str | os.PathLike[str]],
        recovered: Mapping[str, LayerSet] | None = None,
    ) -> None:
        """Make ``paths`` the files of the transect (none opened yet).

        ``recovered`` maps a radargram path to layers restored from a recovery file; they are
        used instead of the saved session when that file is opened.
        """
        self.files = [self._new_file(p) for p in paths]
        self.current = -1
        self.depth_model = None
        self._recovered = {str(Path(k)): v for k, v in (recovered or {}).items()}
        self.files_changed.emit()

    def read(
        self, index: int, task: Task | None = None, history: Sequence[ProcessingStep] | None = None
    ) -> OpenedFile:
        """Read file ``index`` with its layers (does not change the model; any thread).

        The layers are, in order of preference: recovered ones, the session saved beside the
        file (its processing is re-applied), or a new empty set on the data processed like
        ``history`` (default: as read). The tracer's cache is built and the tracer warmed up,
        so the first click traces at once.
        """
        task = ensure_task(task)
        path = self._file(index).path
        task.progress(0.0, f"Loading {path.name}")
        rg = read = self.reader(path)
        layerset = self._recovered.get(str(path))
        recovered = layerset is not None
        source, synced = None, None
        entry = self._recovery_entries.get(str(path)) if recovered else None
        if entry is not None:
            source, synced = entry.session_path, entry.saved_at
        own = session_path(path)
        if layerset is None and self.use_sessions and own.is_file():
            synced = _modified_at(own)
            layerset, source = load_session(own), own
        if layerset is None:
            if history is not None:
                rg = process_like(rg, history, task.sub(0.1, 0.9))
            layerset = LayerSet(radargram=rg)
        else:
            rg = process_like(rg, layerset.ref.history, task.sub(0.1, 0.9))
            layerset.attach(rg)
        layerset.prepared()
        layerset.content_hash()  # here, not in the first autosave: ~1 s per 300 MB of data
        warm_up()
        task.progress(1.0, f"Loaded {path.name}")
        raw = None if rg is read else read
        return OpenedFile(rg, layerset, source, recovered, synced_at=synced, raw=raw)

    def attach(self, index: int, opened: OpenedFile) -> FileState:
        """Give file ``index`` the data and layers read by :meth:`read` or :meth:`read_next`."""
        f = self._file(index)
        if self.depth_model is None and not self.opened_layersets():
            self.depth_model = opened.layerset.chosen_depth_model
        saved = opened.layerset.chosen_depth_model if opened.session_path else self.depth_model
        f.saved_depth_model = depth_model_key(saved)
        opened.layerset.chosen_depth_model = self.depth_model
        f.set_data(opened.radargram, opened.layerset)
        self._raw.pop(f.path, None)
        self._processed.pop(f.path, None)
        if opened.raw is not None:  # a session's processing re-applied: both sides known
            self._raw[f.path] = opened.raw
            self._processed[f.path] = opened.radargram
        f.session_path = opened.session_path
        f.recovered = opened.recovered
        f.synced_at = opened.synced_at
        self._recovered.pop(str(f.path), None)
        if opened.propagated:
            f.stack.push(propagate_command(opened.layerset, opened.propagated))
        self.file_loaded.emit(index)
        return f

    def load(self, index: int, task: Task | None = None) -> FileState:
        """Read and attach file ``index`` (headless use)."""
        return self.attach(index, self.read(index, task))

    def show(self, index: int) -> None:
        """Make opened file ``index`` the current one."""
        self._loaded(index)
        self.current = index
        self.current_changed.emit(index)

    def open(
        self,
        paths: Sequence[str | os.PathLike[str]],
        recovered: Mapping[str, LayerSet] | None = None,
        task: Task | None = None,
    ) -> FileState:
        """Make ``paths`` the transect and open and show its first file (headless use)."""
        self.set_paths(paths, recovered)
        state = self.load(0, task)
        self.show(0)
        return state

    # --- next file ------------------------------------------------------------------------------
    def next_path(self) -> Path | None:
        """The file after the current one: the next listed one, else the next in the folder."""
        state = self._file(None)
        i = self.current + 1
        if i < len(self.files):
            return self.files[i].path
        return next_in_folder(state.path)

    def add_file(self, path: str | os.PathLike[str]) -> int:
        """Append ``path`` to the transect; returns its index."""
        self.files.append(self._new_file(path))
        self.files_changed.emit()
        return len(self.files) - 1

    def ensure_next(self, path: str | os.PathLike[str] | None = None) -> int | None:
        """Index of the file after the current one, appending ``path`` or the folder's next file
        when the list ends there; None when there is none."""
        i = self.current + 1
        if i < len(self.files):
            return i
        nxt = Path(path) if path is not None else self.next_path()
        return None if nxt is None else self.add_file(nxt)

    def read_next(self, propagate: bool = True, task: Task | None = None) -> OpenedFile:
        """Read the file after the current one, processed like it, with its layers continued.

        With ``propagate``, every layer of the current file that the next file does not have
        yet (by id) is traced across it (:func:`~alps_app.picking.propagation.propagate_layerset`)
        and added by :meth:`attach` as one undoable step. Does not change the model.
        """
        task = ensure_task(task)
        index = self.current + 1
        current = self._loaded(None).layers
        opened = self.read(index, task.sub(0.0, 0.5), history=current.ref.history)
        if not propagate or not len(current):
            return opened
        task.progress(0.5, f"Propagating {len(current)} layer(s)")
        propagated = propagate_layerset(current, opened.radargram)
        new = tuple(layer for layer in propagated if layer.id not in opened.layerset)
        if opened.layerset.link is None and not len(opened.layerset):
            opened.layerset.link = propagated.link
        task.progress(1.0, f"Propagated {len(new)} layer(s)")
        return replace(opened, propagated=new)

    def open_next(self, propagate: bool = True, task: Task | None = None) -> FileState:
        """Open and show the file after the current one (headless use of ALPS' Next File).

        An already opened next file is only shown.
        """
        index = self.ensure_next()
        if index is None:
            raise ALPSParameterError(f"there is no file after {self._file(None).path.name}")
        if not self.files[index].loaded:
            self.attach(index, self.read_next(propagate, task))
        self.show(index)
        return self.files[index]

    # --- propagation through the following files -------------------------------------------------
    def following(self, include_folder: bool = True) -> list[int]:
        """Indices of the files after the current one; with ``include_folder`` the folder's later
        files are appended to the transect first (by name, after the last listed file)."""
        self._file(None)
        if include_folder and self.files:
            later = following_in_folder(self.files[-1].path)
            if later:
                self.files.extend(self._new_file(p) for p in later)
                self.files_changed.emit()
        return list(range(self.current + 1, len(self.files)))

    def propagate_following(
        self,
        targets: Sequence[int] | None = None,
        task: Task | None = None,
        *,
        keep_radargrams: bool = True,
        reader: Reader | None = None,
    ) -> list[Propagation]:
        """Propagate the current file's layers through the files ``targets`` (default: all
        following ones, :meth:`following`), in order: :meth:`iter_propagate_following`, all
        files at once."""
        return list(
            self.iter_propagate_following(
                targets, task, keep_radargrams=keep_radargrams, reader=reader
            )
        )

    def iter_propagate_following(
        self,
        targets: Sequence[int] | None = None,
        task: Task | None = None,
        *,
        keep_radargrams: bool = True,
        reader: Reader | None = None,
        on_unreadable: Callable[[SkippedFile], None] | None = None,
    ) -> Iterator[Propagation]:
        """Propagate the current file's layers through the files ``targets`` (default: all
        following ones, :meth:`following`), yielding each file's :class:`Propagation` as soon
        as it is done. Does not change the model; any thread.

        Each file continues from the one before it as it will be after propagation: a file that
        has layers (opened, or with a saved session) keeps them and gets only the layers it does
        not have, and its own edits are what the next file continues from. Unopened files are
        read with the transect's reader and processed like the current file's layers, or read
        and processed by ``reader`` alone when one is given.

        With ``on_unreadable``, a file that cannot be read (its radargram, its processing or its
        session raises :class:`~alps_app.errors.ALPSError` or ``OSError``) is handed to it as a
        :class:`SkippedFile` and gone past: the next file continues from the last file done.
        Without it, that error is raised (the files before it are done).

        Raises
        ------
        PropagationCancelled
            ``task`` was cancelled (before a file).
        ALPSParameterError
            The current file has no layers.
        ALPSError, OSError
            A file could not be read (only without ``on_unreadable``).
        """
        task = ensure_task(task)
        first = self._file(None).layerset
        if first is None or not len(first):
            raise ALPSParameterError("there are no layers to propagate")
        targets = self.following() if targets is None else list(targets)
        history = first.ref.history
        previous = first
        for k, index in enumerate(targets):
            if task.cancelled:
                raise PropagationCancelled(
                    f"propagation cancelled after {k} of {len(targets)} files"
                )
            f = self.files[index]
            existing, source, read = f.layerset, f.session_path, None
            if f.loaded:
                rg = f.data
            else:
                try:
                    rg, read, existing, source = self._read_unopened(f.path, history, reader)
                except (ALPSError, OSError) as exc:
                    if on_unreadable is None or isinstance(exc, PropagationCancelled):
                        raise
                    skipped = SkippedFile(index, f.path, exc)
                    on_unreadable(skipped)
                    task.progress((k + 1) / len(targets), f"Skipped {skipped.describe()}")
                    continue
            propagated = propagate_layerset(previous, rg)
            if existing is None:
                chain, new = propagated, propagated.snapshot()
            else:
                new = tuple(layer for layer in propagated if layer.id not in existing)
                chain = LayerSet(
                    radargram=rg,
                    layers=[layer.copy() for layer in (*existing.snapshot(), *new)],
                    link=existing.link or propagated.link,
                    uid=existing.uid,
                )
            kept = None if f.loaded or not keep_radargrams else rg
            raw = read if kept is not None and read is not rg else None
            if not keep_radargrams:
                chain.detach()
            previous = chain
            yield Propagation(index, kept, chain, new, source, raw)  # the caller keeps it, then:
            task.progress(
                (k + 1) / len(targets),
                f"Propagated {k + 1} of {len(targets)} files ({f.path.name})",
            )

    def _read_unopened(
        self, path: Path, history: Sequence[ProcessingStep], reader: Reader | None
    ) -> tuple[Radargram, Radargram | None, LayerSet | None, Path | None]:
        """A file not opened, read and processed for propagation; the data as read (None when
        ``reader`` read and processed it alone), its saved session's layers attached to it
        (None without one) and that session's path."""
        own = session_path(path)
        existing = load_session(own) if self.use_sessions and own.is_file() else None
        source = own if existing is not None else None
        read = None
        if reader is not None:
            rg = reader(path)
        else:
            hist = existing.ref.history if existing is not None else history
            read = self.reader(path)
            rg = process_like(read, hist)
        if existing is not None:
            existing.attach(rg)
        return rg, read, existing, source

    def attach_propagated(self, results: Iterable[Propagation]) -> int:
        """Add the layers of :meth:`propagate_following` to the files, one undoable step each.

        Unopened files get their data and layers (they must have been read with
        ``keep_radargrams``); returns the number of files that got new layers.
        """
        changed = 0
        for p in results:
            f = self.files[p.index]
            if not f.loaded:
                if p.radargram is None:
                    raise ALPSParameterError(f"{f.path.name} was propagated without its data")
                new_ids = {layer.id for layer in p.new_layers}
                kept = [layer.copy() for layer in p.layerset if layer.id not in new_ids]
                layerset = LayerSet(
                    radargram=p.radargram, layers=kept, link=p.layerset.link, uid=p.layerset.uid
                )
                layerset.prepared()
                self.attach(p.index, OpenedFile(p.radargram, layerset, p.session_path, raw=p.raw))
            if p.new_layers:
                f.stack.push(propagate_command(f.layers, p.new_layers))
                changed += 1
        return changed

    def propagate_all(self, task: Task | None = None) -> int:
        """Propagate through every following file of the transect and folder (headless use)."""
        return self.attach_propagated(self.propagate_following(task=task))

    # --- depth model ------------------------------------------------------------------------------
    def opened_layersets(self) -> list[LayerSet]:
        """The layers of every opened file."""
        return [f.layers for f in self.files if f.loaded]

    def set_depth_model(self, model: DepthModel | None) -> None:
        """Make ``model`` the depth model of the transect (None: each radargram's permittivity),
        as one undoable step of the current file."""
        self.push(SetDepthModel(self, model))

    def apply_depth_model(
        self, model: DepthModel | None, of_file: Callable[[LayerSet], DepthModel | None]
    ) -> None:
        """Set the transect's model and each opened file's (``of_file(layers)``); the step
        :class:`SetDepthModel` does and undoes."""
        self.depth_model = model
        for layerset in self.opened_layersets():
            layerset.chosen_depth_model = of_file(layerset)
        self.depth_model_changed.emit(model)
        for i, f in enumerate(self.files):
            if f.loaded:  # saved with another model: unsaved now (or saved again after undo)
                self.file_state_changed.emit(i)

    # --- editing, processing ----------------------------------------------------------------------
    def push(self, command: Command, index: int | None = None) -> None:
        """Do ``command`` on file ``index`` (default: the current one) and record it for undo."""
        self._loaded(index).stack.push(command)

    def raw_data(self, index: int | None = None) -> Radargram:
        """The file's data as read (kept when the file is first processed)."""
        f = self._loaded(index)
        return self._raw.setdefault(f.path, f.data)

    def process(
        self, recipe: Recipe, index: int | None = None, task: Task | None = None
    ) -> OpenedFile:
        """The file's raw data processed with ``recipe``, with the layers mapped through the
        change of the trace axis (:mod:`alps_app.picking.reprocess`); the model is not changed.
        """
        f = self._loaded(index)
        rg = apply_recipe(with_source_traces(self.raw_data(index)), recipe, task=task)
        layerset = map_layerset(f.layers, f.data, rg)
        layerset.prepared()
        return OpenedFile(rg, layerset)

    def attach_processed(self, opened: OpenedFile, index: int | None = None) -> None:
        """Show :meth:`process`'s data and layers, as one undoable step of the file."""
        i = self.current if index is None else index
        f = self._loaded(i)
        self._processed[f.path] = opened.radargram
        self._replace(i, opened.radargram, opened.layerset, "Process the radargram")

    def has_processed(self, index: int | None = None) -> bool:
        """True when the file has been processed (the raw/processed switch has two sides)."""
        return self._loaded(index).path in self._processed

    def show_raw(self, raw: bool, index: int | None = None) -> bool:
        """Switch the file to its data as read (``raw``) or as last processed, undoably, the
        layers following; False when it shows that already or was never processed."""
        i = self.current if index is None else index
        f = self._loaded(i)
        target = self._raw.get(f.path) if raw else self._processed.get(f.path)
        if target is None or target is f.data:
            return False
        layerset = map_layerset(f.layers, f.data, target)
        self._replace(i, target, layerset, "Show raw data" if raw else "Show processed data")
        return True

    def _replace(self, i: int, rg: Radargram, layerset: LayerSet, text: str) -> None:
        f = self.files[i]

        def changed() -> None:
            self.file_loaded.emit(i)
            self.file_state_changed.emit(i)

        f.stack.push(ReplaceData(f, rg, layerset, text, changed))

    # --- exporting ------------------------------------------------------------------------------
    def export(self, path: str | os.PathLike[str], crs: str | None = None) -> Path:
        """Write the layers of the transect's files to ``path``, the format by its suffix.

        A GeoPackage/Shapefile holds every file that has layers, projected to the CRS ``crs``
        names for all their positions together (WGS84 without it); any other format
        (:func:`write_layers`) holds one file's layers, so only a transect of one such file
        can be written to it. Returns the file written (the picks Shapefile for ``.shp``).
        """
        layersets = [f.layerset for f in self.files if f.layerset is not None]
        if not layersets:
            raise ALPSParameterError("no file of the transect has layers to export")
        if Path(path).suffix.lower() in GIS_SUFFIXES:
            from alps_app.picking.gis_export import transect_crs, write_gis

            return write_gis(path, layersets, transect_crs(layersets, crs))
        if len(layersets) > 1:
            raise ALPSParameterError(
                f"the layers of several files are exported together to "
                f"{' or '.join(GIS_SUFFIXES)} only"
            )
        return write_layers(path, layersets[0], crs)

    # --- saving and recovery ----------------------------------------------------------------------
    def save(
        self,
        index: int | None = None,
        path: str | os.PathLike[str] | None = None,
        *,
        overwrite_newer: bool = False,
    ) -> Path:
        """Save the layers of a file as a session: to ``path``, else where they were loaded from,
        belong to (recovered layers) or were last saved, else :func:`session_path`. The
        recovery state of the file is removed.

        Without ``path`` (Save Layers), a session file written after the layers were in step
        with it (:attr:`FileState.synced_at`) is not replaced unless ``overwrite_newer``: a
        stale recovery accepted after a later save would otherwise destroy the newer layers.
        An explicit ``path`` (Save As, whose dialog asks) is written as given.

        Raises
        ------
        NewerSessionError
            The session file is newer than the layers (nothing written; ask, then save again
            with ``overwrite_newer=True``).
        ALPSError, OSError
            The save failed; everything in memory is as it was, the edits still unsaved.
        """
        i = self.current if index is None else index
        f = self._loaded(i)
        target = Path(path) if path is not None else (f.session_path or session_path(f.path))
        if path is None and not overwrite_newer:
            saved_at = _modified_at(target)
            if saved_at is not None and (f.synced_at is None or saved_at > f.synced_at):
                raise NewerSessionError(target, saved_at, f.synced_at, f.recovered)
        written = save_session(target, f.layers)
        f.session_path = written
        f.recovered = False
        f.synced_at = _modified_at(written)
        f.saved_depth_model = depth_model_key(f.layers.chosen_depth_model)
        f.stack.set_clean()
        self._discard(f.layers.uid)
        self.file_state_changed.emit(i)
        return written

    def _discard(self, uid: str) -> None:
        """Remove a recovery state; failing to is logged (the saved session is what counts)."""
        if self.recovery is None:
            return
        try:
            self.recovery.discard(uid)
        except (ALPSError, OSError) as exc:
            log.warning("could not remove the recovery file of %s: %s", uid, exc)

    def autosave(self) -> list[tuple[FileState, Exception]]:
        """Write the recovery state of every file with unsaved edits, and remove that of the
        others. Returns the files whose recovery state could not be written, with the error
        (their edits stay in memory)."""
        failures: list[tuple[FileState, Exception]] = []
        if self.recovery is None:
            return failures
        for f in self.files:
            if not f.loaded:
                continue
            try:
                if f.modified:
                    self.recovery.save(f.layers, session_path=f.session_path)
                else:
                    self.recovery.discard(f.layers.uid)
            except (ALPSError, OSError) as exc:
                failures.append((f, exc))
        return failures

    def recovery_entries(self) -> list[RecoveryEntry]:
        """The recoverable sessions of the store (newest first)."""
        return [] if self.recovery is None else self.recovery.entries()

    def recovered_layersets(
        self, entries: Iterable[RecoveryEntry]
    ) -> tuple[dict[str, LayerSet], list[ALPSError]]:
        """The layers of recovery ``entries`` by radargram path (for :meth:`set_paths`), and the
        errors of the entries that could not be read."""
        found: dict[str, LayerSet] = {}
        errors: list[ALPSError] = []
        for entry in entries:
            if entry.source in found or self.recovery is None:
                continue
            try:
                found[entry.source] = self.recovery.load(entry)
            except ALPSError as exc:
                errors.append(exc)
                continue
            self._recovery_entries[str(Path(entry.source))] = entry
        return found, errors

    def discard_recovery(self) -> None:
        """Remove the recovery state of every opened file (after the user chose not to save)."""
        for f in self.files:
            if f.loaded:
                self._discard(f.layers.uid)

    def discard_all_recovery(self) -> None:
        """Remove every recovery file of the store (the user declined to restore)."""
        if self.recovery is not None:
            try:
                self.recovery.discard_all()
            except (ALPSError, OSError) as exc:
                log.warning("could not remove the recovery files: %s", exc)
