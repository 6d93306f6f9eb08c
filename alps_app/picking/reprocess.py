"""Layers that survive processing: picks mapped through the change of the trace axis.

Stacking, distance normalisation and cropping replace the traces by averages or subsets of
them, and time-zero correction or a time crop removes rows at the top. A processed radargram
carries, per trace, its position among the traces it was made from
(:attr:`~alps_app.io.radargram.Radargram.source_trace`), and the rows keep their index in the
full recorded trace (``first_sample``). A pick therefore moves to the new traces by
interpolation along those positions and to the new rows by the ``first_sample`` shift, in both
directions (raw -> processed and back), so processing never loses the layers.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Protocol

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import Radargram
from alps_app.picking.commands import Command
from alps_app.picking.layers import Layer, LayerSet, RadargramRef


def with_source_traces(rg: Radargram) -> Radargram:
    """``rg`` tracking its traces' positions (0, 1, 2, ... unless already tracked)."""
    if rg.source_trace is not None:
        return rg
    return replace(rg, source_trace=np.arange(rg.n_traces, dtype=float))


def source_positions(rg: Radargram) -> np.ndarray:
    """Position of every trace of ``rg`` among the traces of the raw file."""
    if rg.source_trace is None:
        return np.arange(rg.n_traces, dtype=float)
    return np.asarray(rg.source_trace, dtype=float)


def map_picks(
    picks: np.ndarray, before: Radargram, after: Radargram
) -> tuple[np.ndarray, np.ndarray]:
    """Picks (rows, -1 = none) of ``before`` on the traces and rows of ``after``.

    A trace of ``after`` gets the pick interpolated at its position between the picks of
    ``before``; it gets none a whole trace of ``before`` or more away from every pick
    (beyond the layer, in its gaps) or where the row falls outside ``after``'s rows. Returns
    the picks and the index of the nearest trace of ``after`` for each trace of ``before``.
    """
    old_pos, new_pos = source_positions(before), source_positions(after)
    valid = picks >= 0
    out = np.full(after.n_traces, -1, dtype=np.int64)
    nearest = np.clip(np.searchsorted(new_pos, old_pos), 0, max(after.n_traces - 1, 0))
    if not valid.any() or after.n_traces == 0:
        return out, nearest
    p, rows = old_pos[valid], picks[valid].astype(float) + before.first_sample - after.first_sample
    spacing = float(np.median(np.diff(new_pos))) if new_pos.size > 1 else 1.0
    old_spacing = float(np.median(np.diff(old_pos))) if old_pos.size > 1 else 1.0
    inside = (new_pos >= p[0] - spacing / 2) & (new_pos <= p[-1] + spacing / 2)
    # nothing a whole old trace or more away from a pick (beyond the layer or in its gaps)
    idx = np.clip(np.searchsorted(p, new_pos), 1, max(p.size - 1, 1))
    near = np.minimum(np.abs(p[idx] - new_pos), np.abs(p[idx - 1] - new_pos))
    inside &= near < old_spacing * (1 - 1e-9)
    mapped = np.rint(np.interp(new_pos, p, rows))
    inside &= (mapped >= 0) & (mapped < after.n_samples)
    out[inside] = mapped[inside].astype(np.int64)
    return out, nearest


def map_layerset(layerset: LayerSet, before: Radargram, after: Radargram) -> LayerSet:
    """A layer set on ``after`` with every layer of ``layerset`` (picked on ``before``)
    mapped by :func:`map_picks`; ids, names, colours, parameters and the transect link stay,
    the tracer's confidence (which belonged to the old traces) is dropped. A surface edited by
    hand is carried over the same way (interpolated at the new traces); otherwise the new data's
    surface is detected."""
    layers = []
    for layer in layerset:
        picks, nearest = map_picks(layer.picks, before, after)
        shift = before.first_sample - after.first_sample
        seeds = [(int(nearest[t]), int(s + shift)) for t, s in layer.seeds if 0 <= t < nearest.size]
        layers.append(_moved(layer, picks, seeds))
    ref = None
    if layerset.ref.surface_edited:  # the user's surface, not a new detection
        shift = before.first_sample - after.first_sample
        surface = layerset.ref.surface_rows() + shift
        mapped = np.interp(source_positions(after), source_positions(before), surface)
        ref = RadargramRef.from_radargram(after, surface_row=mapped)
        ref.surface_edited = True
    return LayerSet(
        ref,
        radargram=after,
        layers=layers,
        link=layerset.link,
        uid=layerset.uid,
        depth_model=layerset.chosen_depth_model,
    )


def _moved(layer: Layer, picks: np.ndarray, seeds: list[tuple[int, int]]) -> Layer:
    n = np.asarray(picks).size
    return replace(
        layer,
        picks=picks,
        confidence=np.full(n, np.nan),
        low_confidence=np.zeros(n, bool),
        seeds=seeds,
    )


class HoldsData(Protocol):
    """A file of a transect as :class:`ReplaceData` changes it."""

    radargram: Radargram | None
    layerset: LayerSet | None

    def set_data(self, radargram: Radargram, layerset: LayerSet) -> None: ...


class ReplaceData(Command):
    """Replace a file's radargram and layers (processing, or the raw/processed switch) as one
    undoable step; undo puts the earlier data and layers back exactly.

    Parameters
    ----------
    file
        The file (its ``set_data`` is called).
    radargram, layerset
        What the file shows after the step (layers mapped with :func:`map_layerset`).
    text
        For the undo menu ("Process with default").
    changed
        Called after every swap (the model announces the new data).
    """

    def __init__(
        self,
        file: HoldsData,
        radargram: Radargram,
        layerset: LayerSet,
        text: str,
        changed: Callable[[], None],
    ) -> None:
        super().__init__(layerset, text)
        self.file = file
        if file.radargram is None or file.layerset is None:
            raise ALPSParameterError("open the file before replacing its data")
        self.before = (file.radargram, file.layerset)
        self.after = (radargram, layerset)
        self._changed = changed

    def do(self) -> None:
        self.file.set_data(*self.after)
        self._changed()

    def undo(self) -> None:
        self.file.set_data(*self.before)
        self._changed()
