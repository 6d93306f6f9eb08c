"""The files the current file of a transect may cross: itself (a second pass), the other opened
files, and the sessions saved in its folder (``*_layers.h5``, :func:`~alps_app.picking.transect.
session_path`) whose radargram is not opened. Their crossings are found by
:func:`alps_app.picking.crossovers.crossovers_with`.

Saved sessions are read once per version of their file (path, size, modification time), so
looking again after an edit of the current file costs only the track comparison.
"""

from __future__ import annotations

from pathlib import Path

from alps_app.errors import ALPSError
from alps_app.picking.crossovers import DEFAULT_MAX_DISTANCE_M, FileCrossing, crossovers_with
from alps_app.picking.layers import LayerSet
from alps_app.picking.session import load_session
from alps_app.picking.transect import SESSION_SUFFIX, Transect, session_path


class SavedSessions:
    """Sessions of a folder, each read once per version of its file."""

    def __init__(self) -> None:
        self._read: dict[Path, tuple[tuple[int, int], LayerSet]] = {}

    def read(self, path: Path) -> LayerSet:
        """The layers of session ``path`` (raises ``ALPSError``/``OSError`` as it does)."""
        stat = path.stat()
        version = (stat.st_size, stat.st_mtime_ns)
        known = self._read.get(path)
        if known is None or known[0] != version:
            known = (version, load_session(path))
            self._read[path] = known
        return known[1]


def crossing_candidates(
    transect: Transect, sessions: SavedSessions | None = None
) -> tuple[list[tuple[str, LayerSet]], list[str]]:
    """``(file name, layers)`` of every file the current one may cross (itself first), and
    notes on saved sessions that could not be read."""
    state = transect.state
    if state is None or not state.loaded:
        return [], []
    sessions = sessions or SavedSessions()
    out = [(state.path.name, state.layers)]
    out += [(f.path.name, f.layers) for f in transect.files if f.loaded and f is not state]
    opened = {f.path.resolve() for f in transect.files if f.loaded}
    own = {session_path(p) for p in opened} | {
        f.session_path.resolve() for f in transect.files if f.loaded and f.session_path
    }
    notes = []
    for path in sorted(state.path.parent.glob(f"*{SESSION_SUFFIX}")):
        if path.resolve() in own:
            continue
        try:
            layerset = sessions.read(path)
        except (ALPSError, OSError) as exc:
            notes.append(f"{path.name}: not read ({exc})")
            continue
        source = Path(layerset.ref.source)
        if source.name and source.resolve() in opened:
            continue
        out.append((source.name or path.name, layerset))
    return out, notes


def current_crossings(
    transect: Transect,
    max_distance_m: float = DEFAULT_MAX_DISTANCE_M,
    sessions: SavedSessions | None = None,
) -> tuple[list[FileCrossing], list[str]]:
    """Crossings of the current file with every candidate (:func:`crossing_candidates`), and
    the notes (unreadable sessions)."""
    state = transect.state
    if state is None or not state.loaded:
        return [], []
    candidates, notes = crossing_candidates(transect, sessions)
    return crossovers_with(state.layers, candidates, max_distance_m), notes
