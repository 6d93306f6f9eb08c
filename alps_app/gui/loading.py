"""Reading radargrams with their layers, off the GUI thread (functions run by a TaskPanel)."""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from alps_app.errors import ALPSError
from alps_app.gui.transect import default_session_path
from alps_app.io import read_gps, read_radargram
from alps_app.io.radargram import ProcessingStep, Radargram
from alps_app.picking.layers import LayerSet
from alps_app.picking.session import load_session
from alps_app.picking.tracer import warm_up
from alps_app.processing import apply_recipe, recipe_from_history

log = logging.getLogger(__name__)


def process_like(rg: Radargram, history: Sequence[ProcessingStep]) -> Radargram:
    """Apply to freshly read data the processing steps of ``history`` it has not had yet.

    Used so that a reopened session, and the next files of a transect, show the same processed
    data the layers were picked on. ``history`` starts with the reading steps of ``rg``.
    """
    recipe = recipe_from_history(tuple(history)[len(rg.history) :])
    return apply_recipe(rg, recipe) if len(recipe) else rg


def read_processed_like(path: Path, history: Sequence[ProcessingStep]) -> Radargram:
    """Read ``path`` and process it as the radargram whose history is ``history``."""
    return process_like(read_radargram(path), history)


def load_file_with_layers(
    path: Path, layerset: LayerSet | None = None
) -> tuple[Radargram, LayerSet, Path | None]:
    """Read a radargram and its layers (worker-thread function).

    The layers are, in order of preference: ``layerset`` (a recovered one), the session saved
    next to the file (its processing is re-applied), or a new empty set. The tracer's cache
    is built here, and the tracer warmed up, so the first click traces at once.

    Returns
    -------
    radargram, layerset, session_path
        ``session_path`` is the session file the layers came from (None otherwise).
    """
    rg = read_radargram(path)
    session = default_session_path(path)
    source: Path | None = None
    if layerset is None and session.is_file():
        layerset, source = load_session(session), session
    if layerset is None:
        layerset = LayerSet(radargram=rg)
    else:
        rg = process_like(rg, layerset.ref.history)
        layerset.attach(rg)
    layerset.prepared()
    warm_up()
    return rg, layerset, source


def gps_track(path: Path) -> tuple[np.ndarray, np.ndarray] | None:
    """``(lat, lon)`` of the GPS record (.DZG, else .KML) beside a radargram, for the map."""
    for suffix in (".DZG", ".dzg", ".KML", ".kml"):
        gps = path.with_suffix(suffix)
        if gps.is_file():
            try:
                _, lat, lon, _ = read_gps(gps)
            except ALPSError as exc:
                log.warning("no track for the map: %s", exc)
                return None
            return lat, lon
    return None
