"""Reading radargrams with their layers, off the GUI thread (functions run by a TaskPanel)."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from alps_app.errors import ALPSError
from alps_app.gui.transect import default_session_path
from alps_app.io import read_gps, read_radargram
from alps_app.io.radargram import Radargram
from alps_app.picking.layers import LayerSet
from alps_app.picking.session import load_session
from alps_app.processing import apply_recipe, recipe_from_history

log = logging.getLogger(__name__)


def reprocess_like(rg: Radargram, layerset: LayerSet) -> Radargram:
    """Re-apply the processing recorded in a saved session to freshly read data."""
    recipe = recipe_from_history(layerset.ref.history[len(rg.history) :])
    return apply_recipe(rg, recipe) if len(recipe) else rg


def load_file_with_layers(
    path: Path, layerset: LayerSet | None = None
) -> tuple[Radargram, LayerSet, Path | None]:
    """Read a radargram and its layers (worker-thread function).

    The layers are, in order of preference: ``layerset`` (a recovered one), the session saved
    next to the file (its processing is re-applied), or a new empty set. The tracer's cache
    is built here so the first click traces at once.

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
        rg = reprocess_like(rg, layerset)
        layerset.attach(rg)
    layerset.prepared()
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
