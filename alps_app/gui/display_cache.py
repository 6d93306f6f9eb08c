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
        """The detected surface of ``rg`` (:func:`detected_surface`), computed once."""
        for held, surface in self._surfaces:
            if held is rg:
                return surface
        surface = detected_surface(rg)
        self.add_surface(rg, surface)
        return surface

    def add_surface(self, rg: Radargram, surface: np.ndarray) -> None:
        """Keep ``surface`` as the detected surface of ``rg`` (computed elsewhere)."""
        self._surfaces = [*self._surfaces[-(self.size - 1) :], (rg, surface)]

    def add(
        self,
        rg: Radargram,
        transform: DisplayTransform,
        surface: np.ndarray,
        entry: tuple[DisplayPyramid, tuple[float, float]],
    ) -> None:
        """Keep ``entry`` (:func:`display_entry`, computed elsewhere, e.g. in a worker) as the
        display of ``rg`` through ``transform`` with ``surface``."""
        key = np.ascontiguousarray(surface, dtype=float).tobytes()
        self._images = [*self._images[-(self.size - 1) :], (rg, transform, key, entry)]

    def image(
        self, rg: Radargram, transform: DisplayTransform, surface: np.ndarray
    ) -> tuple[DisplayPyramid, tuple[float, float]]:
        """The display pyramid of ``rg`` through ``transform`` (time counted from ``surface``)
        and its colour levels, computed once per radargram, transform and surface."""
        key = np.ascontiguousarray(surface, dtype=float).tobytes()
        for held, t, k, value in self._images:
            if held is rg and t == transform and k == key:
                return value
        value = display_entry(rg, transform, surface)
        self.add(rg, transform, surface, value)
        return value


def detected_surface(rg: Radargram) -> np.ndarray:
    """The surface row of every trace of ``rg`` (its time-zero row where none is found);
    any thread."""
    try:
        return surface_rows(rg)
    except ALPSParameterError:
        return np.full(rg.n_traces, float(rg.time_zero_sample))


def display_entry(
    rg: Radargram, transform: DisplayTransform, surface: np.ndarray
) -> tuple[DisplayPyramid, tuple[float, float]]:
    """The display pyramid of ``rg`` through ``transform`` (time counted from ``surface``) and
    its colour levels; any thread."""
    shown = display_image(rg, transform, surface)
    return DisplayPyramid(shown), display_levels(shown, rg, transform, surface)
