"""Importing a layer file whose layers are already loaded: find them, replace them or add copies.

Importing the same session or ALPS layer file twice used to add every layer again. A layer of
the file *is loaded* when a layer of the set has the same pick on at least
:data:`SAME_LAYER_SHARE` of the traces where the imported layer has one (the same layer,
possibly edited since, or renamed). :func:`loaded_twins` finds them, so the caller can ask:
:class:`ReplaceLayers` puts the file's version in place of each twin (keeping the twin's id and
place, so the transect links stay) and adds the others; :func:`as_copies` names the layers as
copies for a plain :class:`~alps_app.picking.commands.ImportLayers`.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np

from alps_app.picking.commands import Command, ImportLayers
from alps_app.picking.layers import Layer, LayerSet

SAME_LAYER_SHARE = 0.5
"""Share of an imported layer's picked traces on which a loaded layer must have the same row
for the two to be the same layer."""


def _shared(a: Layer, b: Layer) -> float:
    picked = a.valid
    if a.n_traces != b.n_traces or not picked.any():
        return 0.0
    return float(np.count_nonzero(picked & (a.picks == b.picks)) / np.count_nonzero(picked))


def loaded_twins(layerset: LayerSet, layers: Iterable[Layer]) -> dict[int, int]:
    """``{index in layers: id of the loaded layer it duplicates}`` (each loaded layer is the
    twin of at most one imported layer: the one sharing most picks)."""
    twins: dict[int, int] = {}
    taken: set[int] = set()
    for k, layer in enumerate(layers):
        scores = [(_shared(layer, own), own.id) for own in layerset if own.id not in taken]
        best = max(scores, default=(0.0, -1))
        if best[0] >= SAME_LAYER_SHARE:
            twins[k] = best[1]
            taken.add(best[1])
    return twins


def as_copies(layers: Iterable[Layer]) -> list[Layer]:
    """The layers named "<name> (copy)", for importing them beside their loaded twins."""
    return [layer.copy(name=f"{layer.name or f'Layer {layer.id}'} (copy)") for layer in layers]


class ReplaceLayers(Command):
    """Import ``layers``, each one in ``twins`` in place of its loaded twin (same id and place in
    the set), the others added as :class:`~alps_app.picking.commands.ImportLayers` does."""

    def __init__(
        self, layerset: LayerSet, layers: Iterable[Layer], twins: Mapping[int, int]
    ) -> None:
        layers = list(layers)
        super().__init__(layerset, f"Replace {len(twins)} layer(s) from a file")
        self.replacements = [(twins[k], layers[k].copy(id=twins[k])) for k in sorted(twins)]
        others = [layer for k, layer in enumerate(layers) if k not in twins]
        self.added = ImportLayers(layerset, others)
        self._old: list[tuple[Layer, int]] = []

    def do(self) -> None:
        self._old = []
        for layer_id, layer in self.replacements:
            old, index = self.layerset.remove(layer_id)
            self._old.append((old, index))
            self.layerset.insert(layer.copy(), index)
        self.added.do()

    def undo(self) -> None:
        self.added.undo()
        for (layer_id, _), (old, index) in zip(
            reversed(self.replacements), reversed(self._old), strict=True
        ):
            self.layerset.remove(layer_id)
            self.layerset.insert(old, index)
