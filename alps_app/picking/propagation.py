"""Propagation of layers from one file of a transect to the next (ALPS' Next File).

Each layer's pick at the last trace of file k seeds the first trace of file k+1 and is traced
there with the layer's own N, H, P, mode and polarity (thesis section 2.3.3). A layer that
ended (-1) before the last trace of file k is seeded from its last valid pick's row; a layer
without any pick is not propagated. The seed keeps the two-way time of that pick (files of a
transect may be cropped by different time-zero corrections, so the same reflector can sit at
different rows); seed rows outside the next file's data are clipped into it. The seed is then
re-anchored on the next file: moved to the extremum of the layer's polarity of the raw data
within ``P/2`` rows. The ``global`` layers are traced together, keeping their order in the
stack (:mod:`alps_app.picking.joint_tracing`). In ``global`` mode the new picks carry the next
file's own review flags (:mod:`alps_app.picking.confidence`), which mark the stretches where
the carried-over layer may have left its reflector.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from os import PathLike
from pathlib import Path

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.io import read_radargram
from alps_app.io.radargram import Radargram
from alps_app.picking.editing import clip_rows
from alps_app.picking.layers import Layer, LayerSet, RadargramRef, TransectLink
from alps_app.picking.tracer import PreparedRadargram, trace_layers
from alps_app.progress import Cancelled, Task, ensure_task

RadargramSource = Radargram | str | PathLike[str]
Loader = Callable[[Path], Radargram]


class PropagationCancelled(Cancelled):
    """Raised by :func:`propagate_transect` when its task was cancelled."""


def continuation_row(layer: Layer) -> int | None:
    """Row at which ``layer`` continues into the next file, None when it has no pick.

    The pick of the last trace, or of the last trace that has one.
    """
    valid = np.flatnonzero(layer.picks >= 0)
    return None if valid.size == 0 else int(layer.picks[valid[-1]])


def next_file_row(row: int, previous: RadargramRef, radargram: Radargram) -> int:
    """Row of ``radargram`` at the two-way time of ``row`` of the previous file, clipped into it.

    Rows are matched by two-way travel time (ns); when the previous file's sample interval is
    unknown (an imported ALPS layer file) by the index in the full recorded trace instead.
    """
    position: float
    if previous.sample_interval_ns is None:
        position = row + previous.first_sample - radargram.first_sample
    else:
        twtt_ns = float(previous.twtt_ns(np.asarray(row)))
        position = twtt_ns / radargram.sample_interval_ns + radargram.time_zero_sample
    return int(clip_rows(int(np.floor(position + 0.5)), radargram.n_samples))


def propagate_layerset(
    previous: LayerSet, radargram: Radargram, *, keep_radargram: bool = True
) -> LayerSet:
    """Trace every layer of ``previous`` across the next file ``radargram``.

    Parameters
    ----------
    previous
        Layer set of file k (its picks and radargram reference; its data are not needed).
    radargram
        File k+1.
    keep_radargram
        Keep ``radargram`` attached to the result (False: only its reference, to save memory
        on long transects).

    Returns
    -------
    LayerSet
        Layer set of file k+1 with the same layer ids, names, colours and tracing parameters,
        seeded at trace 0 (row from :func:`next_file_row`), and linked to ``previous``.
    """
    nxt = LayerSet(radargram=radargram, depth_model=previous.chosen_depth_model)
    carried = []
    for layer in previous:
        row = continuation_row(layer)
        if row is not None:
            carried.append((layer, next_file_row(row, previous.ref, radargram)))
    results = trace_layers(
        PreparedRadargram(radargram.data),
        [(0, row) for _, row in carried],
        N=[layer.N for layer, _ in carried],
        H=[layer.H for layer, _ in carried],
        P=[layer.P for layer, _ in carried],
        mode=[layer.mode for layer, _ in carried],
        polarity=[layer.polarity for layer, _ in carried],
    )
    layer_map = {}
    for (layer, row), result in zip(carried, results):
        nxt.insert(
            layer.copy(
                picks=result.picks,
                confidence=result.confidence,
                low_confidence=result.low_confidence,
                seeds=[(0, row)],
                edited=False,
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
    task: Task | None = None,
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
    task
        Progress and cancellation (:mod:`alps_app.progress`): ``progress(done / total, ...)``
        after each file; a cancelled task raises :class:`PropagationCancelled` before the next.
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
    task = ensure_task(task)
    total = len(radargrams_or_paths)
    out: list[LayerSet] = []
    previous = first
    for done, item in enumerate(radargrams_or_paths):
        if task.cancelled:
            raise PropagationCancelled(f"propagation cancelled after {done} of {total} files")
        previous = propagate_layerset(previous, _load(item, loader), keep_radargram=keep_radargrams)
        out.append(previous)
        task.progress((done + 1) / total, f"propagated {done + 1} of {total} files")
    return out
