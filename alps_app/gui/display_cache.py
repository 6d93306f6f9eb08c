"""Display images (as level-of-detail pyramids), colour levels and detected surfaces of the
radargrams shown last."""

from __future__ import annotations

import numpy as np

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import Radargram
from alps_app.processing.display import DisplayTransform, display_image, display_levels
from alps_app.processing.display_pyramid import DisplayPyramid
from alps_app.processing.surface import surface_rows


class DisplayCache:
    """Display pyramids, levels and detected surfaces of recently shown radargrams.

    Keyed by the radargram object (held, so its id stays unique) and the transform; the last
    :attr:`size` images are kept (the two files shown side by side; a 4096 x 20,000 image
    takes 330 MB, its pyramid as much again and more as zoom levels are visited).
    """

    size = 2

    def __init__(self) -> None:
        self._images: list[tuple[Radargram, DisplayTransform, bytes, tuple]] = []
        self._surfaces: list[tuple[Radargram, np.ndarray]] = []

    def surface(self, rg: Radargram) -> np.ndarray:
        for held, surface in self._surfaces:
            if held is rg:
                return surface
        try:
            surface = surface_rows(rg)
        except ALPSParameterError:
            surface = np.full(rg.n_traces, float(rg.time_zero_sample))
        self._surfaces = [*self._surfaces[-(self.size - 1) :], (rg, surface)]
        return surface

    def image(
        self, rg: Radargram, transform: DisplayTransform, surface: np.ndarray
    ) -> tuple[DisplayPyramid, tuple[float, float]]:
        """The display pyramid of ``rg`` through ``transform`` (time counted from ``surface``)
        and its colour levels, computed once per radargram, transform and surface."""
        key = np.ascontiguousarray(surface, dtype=float).tobytes()
        for held, t, k, value in self._images:
            if held is rg and t == transform and k == key:
                return value
        shown = display_image(rg, transform, surface)
        value = (DisplayPyramid(shown), display_levels(shown, rg, transform, surface))
        self._images = [*self._images[-(self.size - 1) :], (rg, transform, key, value)]
        return value
