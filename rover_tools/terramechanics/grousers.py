"""Grouser count needed to suppress the forward soil flow ahead of the rim (thesis eq. 3.16)."""

from __future__ import annotations

import numpy as np


def minimum_grousers(
    radius_m: np.ndarray, grouser_height_m: np.ndarray, sinkage_m: np.ndarray, slip: np.ndarray
) -> np.ndarray:
    """Smallest number of grousers for which each grouser enters the snow before the rim.

    ``n_g > 2 pi (1 - i) / (sqrt(1 - (1 - z)^2) - sqrt((1 - h)^2 - (1 - z)^2))`` with ``h`` and
    ``z`` the grouser height and sinkage divided by the radius to the grouser tips. The
    denominator is the horizontal distance between where a grouser tip and where the rim enter
    the snow. Thesis eq. 3.16 prints the two square roots the other way round, which makes the
    denominator negative; with them in this order, FrostyBoy (h = 0.05, z = 0.09 m / 0.265 m)
    needs ``n_g > 92.4 (1 - i)``, so its 68 grousers suffice only above about 26 % slip.

    Parameters
    ----------
    radius_m
        Wheel radius to the grouser tips, m.
    grouser_height_m
        Grouser height, m (> 0).
    sinkage_m
        Sinkage, m.
    slip
        Slip ratio, in [-1, 1].

    Returns
    -------
    numpy.ndarray
        The bound on ``n_g`` (a count is sufficient when it is larger); ``inf`` when the tips and
        the rim enter together (no grousers, or no sinkage).
    """
    h = np.asarray(grouser_height_m, dtype=float) / radius_m
    depth = 1.0 - np.asarray(sinkage_m, dtype=float) / radius_m
    tip = np.sqrt(np.clip(1.0 - depth**2, 0.0, None))
    rim = np.sqrt(np.clip((1.0 - h) ** 2 - depth**2, 0.0, None))
    gap = tip - rim
    with np.errstate(divide="ignore"):
        return np.where(gap > 0, 2.0 * np.pi * (1.0 - np.asarray(slip)) / gap, np.inf)
