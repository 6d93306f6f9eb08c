"""The files of a transect as the picking tab holds them, and their placement on one axis."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from PySide6.QtGui import QUndoStack

from alps_app.gui.radargram_view import Section
from alps_app.io.radargram import Radargram, haversine_m
from alps_app.picking.layers import LayerSet

SESSION_SUFFIX = "_layers.h5"
"""Suffix of the session file saved next to a radargram (``line1.DZT`` -> ``line1_layers.h5``)."""


def default_session_path(radargram_path: str | Path) -> Path:
    """Where Save Layers writes the session of ``radargram_path``: beside it."""
    p = Path(radargram_path)
    return p.with_name(p.stem + SESSION_SUFFIX)


def next_in_folder(path: Path) -> Path | None:
    """The file after ``path`` (by name) with the same suffix in its folder, or None."""
    siblings = sorted(
        p for p in path.parent.iterdir() if p.suffix.lower() == path.suffix.lower() and p.is_file()
    )
    later = [p for p in siblings if p.name > path.name]
    return later[0] if later else None


@dataclass
class FileState:
    """One file of the transect: its data, its layers and their own undo history.

    Attributes
    ----------
    path
        The radargram file.
    radargram, layerset
        Loaded data and layers (None until the file is opened).
    undo
        Undo history of this file's edits (Prev File keeps it intact).
    session_path
        Session file the layers were loaded from or last saved to (None: never saved).
    recovered
        True when the layers were restored from a recovery file and not saved since.
    """

    path: Path
    undo: QUndoStack
    radargram: Radargram | None = None
    layerset: LayerSet | None = None
    session_path: Path | None = None
    recovered: bool = False
    distance: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def loaded(self) -> bool:
        return self.radargram is not None and self.layerset is not None

    @property
    def modified(self) -> bool:
        """True when the layers have edits that are not saved."""
        return self.loaded and (self.recovered or not self.undo.isClean())

    def set_data(self, radargram: Radargram, layerset: LayerSet) -> None:
        """Attach loaded data and layers (and cache the along-track distance, m)."""
        self.radargram = radargram
        self.layerset = layerset
        self.distance = radargram.distance_m()


def _gap_m(a: FileState, b: FileState) -> float:
    """Distance (m) from the last trace of ``a`` to the first trace of ``b``."""
    ra, rb = a.radargram, b.radargram
    if ra.has_gps and rb.has_gps:
        ia = np.flatnonzero(np.isfinite(ra.lat))[-1]
        ib = np.flatnonzero(np.isfinite(rb.lat))[0]
        gap = float(haversine_m(ra.lat[ia], ra.lon[ia], rb.lat[ib], rb.lon[ib]))
        if np.isfinite(gap):
            return gap
    d = a.distance[np.isfinite(a.distance)]
    return float(np.mean(np.diff(d))) if d.size > 1 else 0.0


def sections(files: list[FileState]) -> list[Section]:
    """Sections of the loaded files laid end to end (trace index and along-track distance)."""
    out: list[Section] = []
    x, dist = 0, 0.0
    previous: FileState | None = None
    for f in files:
        if not f.loaded:
            continue
        if previous is not None:
            d = previous.distance[np.isfinite(previous.distance)]
            dist += (float(d.max()) if d.size else 0.0) + _gap_m(previous, f)
        out.append(Section(f.radargram, x, dist))
        x += f.radargram.n_traces
        previous = f
    return out
