"""Propagation of layers from one file of a transect to the next (ALPS' Next File).

Each layer's pick at the last trace of file k seeds the first trace of file k+1 and is traced
there with the layer's own N, H, P, mode and polarity (thesis section 2.3.3). A layer that
ended (-1) before the last trace of file k is seeded from its last valid pick's row; a layer
without any pick is not propagated. Seed rows outside the next file's data are clipped into it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from os import PathLike
from pathlib import Path

import numpy as np

from alps_app.errors import ALPSError, ALPSParameterError
from alps_app.io import read_radargram
from alps_app.io.radargram import Radargram
from alps_app.picking.editing import clip_rows
from alps_app.picking.layers import Layer, LayerSet, TransectLink
from alps_app.picking.tracer import PreparedRadargram, trace_layer

RadargramSource = Radargram | str | PathLike[str]
Loader = Callable[[Path], Radargram]


class PropagationCancelled(ALPSError):
    """Raised by :func:`propagate_transect` when its ``cancel`` callback returns True."""


def continuation_row(layer: Layer) -> int | None:
    """Row at which ``layer`` continues into the next file, None when it has no pick.

    The pick of the last trace, or of the last trace that has one.
    """
    valid = np.flatnonzero(layer.picks >= 0)
    return None if valid.size == 0 else int(layer.picks[valid[-1]])


def propagate_layerset(
    previous: LayerSet, radargram: Radargram, *, keep_radargram: bool = True
) -> LayerSet:
    """Trace every layer of ``previous`` across the next file ``radargram``.

    Parameters
    ----------
    previous
        Layer set of file k (only its picks are needed, not its data).
    radargram
        File k+1.
    keep_radargram
        Keep ``radargram`` attached to the result (False: only its reference, to save memory
        on long transects).

    Returns
    -------
    LayerSet
        Layer set of file k+1 with the same layer ids, names, colours and tracing parameters,
        seeded at trace 0, and linked to ``previous``.
    """
    nxt = LayerSet(radargram=radargram)
    prepared = PreparedRadargram(radargram.data)
    layer_map = {}
    for layer in previous:
        row = continuation_row(layer)
        if row is None:
            continue
        row = int(clip_rows(row, radargram.n_samples))
        result = trace_layer(
            radargram.data,
            0,
            row,
            N=layer.N,
            H=layer.H,
            P=layer.P,
            mode=layer.mode,
            polarity=layer.polarity,
            prepared=prepared,
            # A reflector is continuous across the file boundary: in global mode the first
            # trace is pinned at the continuation row instead of snapping to a nearby peak,
            # which may be noise where a file starts in a noisy section.
            snap_seeds=layer.mode != "global",
        )
        nxt.insert(
            layer.copy(
                picks=result.picks,
                confidence=result.confidence,
                low_confidence=result.low_confidence,
                seeds=[(0, row)],
            )
        )
        layer_map[layer.id] = layer.id
    nxt.link = TransectLink(previous.ref.source, previous.uid, layer_map)
    if not keep_radargram:
        nxt.detach()
    return nxt


def _load(item: RadargramSource, loader: Loader | None) -> Radargram:
    if isinstance(item, Radargram):
        return item
    return (loader or read_radargram)(Path(item))


def propagate_transect(
    first: LayerSet,
    radargrams_or_paths: Sequence[RadargramSource],
    progress: Callable[[int, int], None] | None = None,
    cancel: Callable[[], bool] | None = None,
    *,
    loader: Loader | None = None,
    keep_radargrams: bool = True,
) -> list[LayerSet]:
    """Propagate the layers of ``first`` through the following files of a transect.

    Parameters
    ----------
    first
        Layer set of the first file.
    radargrams_or_paths
        The next files, in transect order, as radargrams or paths.
    progress
        Called as ``progress(done, total)`` after each file.
    cancel
        Polled before each file; returning True raises :class:`PropagationCancelled`.
    loader
        Reads a path into a radargram (default :func:`alps_app.io.read_radargram`); pass one
        that also applies a processing recipe to trace processed data.
    keep_radargrams
        Keep each file's radargram attached to its layer set (False saves memory).

    Returns
    -------
    list of LayerSet
        One per file of ``radargrams_or_paths``, each linked to the previous one.
    """
    if len(first) == 0:
        raise ALPSParameterError("there are no layers to propagate")
    total = len(radargrams_or_paths)
    out: list[LayerSet] = []
    previous = first
    for done, item in enumerate(radargrams_or_paths):
        if cancel is not None and cancel():
            raise PropagationCancelled(f"propagation cancelled after {done} of {total} files")
        previous = propagate_layerset(previous, _load(item, loader), keep_radargram=keep_radargrams)
        out.append(previous)
        if progress is not None:
            progress(done + 1, total)
    return out
