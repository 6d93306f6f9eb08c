"""Propagate to All Following Files: the layers of the current file through every later radargram
of the transect and its folder, opened or not, each file's result kept as soon as it is done.

Hundreds of files do not fit in memory together, and a cancelled or failed run must not lose
the files already done. So :func:`propagate_through_folder` writes the session of every file
that is not opened (the one session-path policy, :func:`~alps_app.picking.transect.session_path`:
``line2.DZT`` -> ``line2_layers.h5`` beside it) right after tracing it and drops its data;
opening the file later shows its layers. Files that are opened get their new layers as one
undoable step each, applied on the model's thread by :meth:`FolderPropagation.attach` (they are
saved with Save Layers, like any edit). A file that already has layers (opened, or a saved
session) keeps them and gets only the layers it does not have yet. A file that cannot be read
(damaged, not a radargram, an unreadable session) is reported and gone past, the next file
continuing from the last one done; the summary names every file skipped and why.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from alps_app.errors import ALPSParameterError
from alps_app.picking.propagation import PropagationCancelled
from alps_app.picking.session import save_session
from alps_app.picking.transect import Propagation, SkippedFile, Transect, session_path
from alps_app.progress import Task, ensure_task


@dataclass(frozen=True)
class FolderPropagation:
    """What :func:`propagate_through_folder` did.

    Attributes
    ----------
    done
        Indices (in :attr:`Transect.files`) of the files propagated, in order.
    saved
        Sessions written for files that are not opened.
    pending
        Results of opened files, to apply with :meth:`attach`.
    total
        Number of files the run was asked to propagate through.
    cancelled
        The run was cancelled before its last file.
    skipped
        The files that could not be read, each with its error, in order.
    """

    done: tuple[int, ...]
    saved: tuple[Path, ...]
    pending: tuple[Propagation, ...]
    total: int
    cancelled: bool
    skipped: tuple[SkippedFile, ...] = ()

    def attach(self, transect: Transect) -> int:
        """Give the opened files their new layers (one undoable step each, model's thread);
        returns how many got new layers."""
        return transect.attach_propagated(self.pending)

    def summary(self, transect: Transect) -> str:
        """One sentence for the status line."""
        names = ", ".join(transect.files[i].path.name for i in self.done) or "no file"
        text = f"Layers propagated through {len(self.done)} of {self.total} file(s) ({names})"
        if self.saved:
            text += f"; {len(self.saved)} session(s) written beside the radargrams"
        if self.skipped:
            unread = ", ".join(s.describe() for s in self.skipped)
            text += f"; skipped {len(self.skipped)} unreadable file(s): {unread}"
        if self.cancelled:
            text += "; cancelled, the files done so far keep their layers"
        return text + "."


def propagate_through_folder(
    transect: Transect, targets: Sequence[int] | None = None, task: Task | None = None
) -> FolderPropagation:
    """Propagate the current file's layers through ``targets`` (default: every following file
    of the transect and its folder, :meth:`Transect.following`), writing the session of each
    file that is not opened as soon as it is traced. Any thread; opened files are only changed
    by :meth:`FolderPropagation.attach`.

    A cancelled ``task`` stops before the next file and returns what was done. A file that
    cannot be read is reported (``task.progress`` names it and why) and gone past; it is listed
    in :attr:`FolderPropagation.skipped`.

    Raises
    ------
    ALPSParameterError
        The current file has no layers, or a following file has a session beside it that the
        transect does not read (``use_sessions=False``), which propagation would overwrite.
    ALPSError, OSError
        A session could not be written (the files before it are done).
    """
    task = ensure_task(task)
    targets = transect.following() if targets is None else list(targets)
    if not transect.use_sessions:
        for i in targets:
            own = session_path(transect.files[i].path)
            if not transect.files[i].loaded and own.is_file():
                raise ALPSParameterError(f"propagation would overwrite the session {own}")
    done: list[int] = []
    saved: list[Path] = []
    pending: list[Propagation] = []
    skipped: list[SkippedFile] = []
    cancelled = False
    results = transect.iter_propagate_following(
        targets, task, keep_radargrams=False, on_unreadable=skipped.append
    )
    try:
        for p in results:
            f = transect.files[p.index]
            if f.loaded:
                pending.append(p)
            elif p.new_layers:
                if transect.depth_model is not None:  # one depth model per transect
                    p.layerset.chosen_depth_model = transect.depth_model
                saved.append(save_session(session_path(f.path), p.layerset))
            done.append(p.index)
    except PropagationCancelled:
        cancelled = True
    return FolderPropagation(
        tuple(done), tuple(saved), tuple(pending), len(targets), cancelled, tuple(skipped)
    )
