"""Fixtures of the terramechanics tests: the thesis' FrostyBoy wheel and the two snows of
thesis table 3.3."""

from __future__ import annotations

import pytest

from rover_tools.terramechanics import Terrain, Wheel, load_terrain

FROSTYBOY_LOAD_N = 90.0 * 9.81 / 4
"""Weight per wheel of the 90 kg, four-wheel FrostyBoy, N."""


@pytest.fixture(scope="session")
def poorly_bonded() -> Terrain:
    """Poorly bonded, low stiffness snow of thesis table 3.3 (theta_2 -15 deg, no slip-sinkage)."""
    return load_terrain("poorly-bonded-low-stiffness")


@pytest.fixture(scope="session")
def well_bonded() -> Terrain:
    """Well bonded, high stiffness snow of thesis table 3.3."""
    return load_terrain("well-bonded-high-stiffness")


@pytest.fixture(scope="session")
def frostyboy_wheel() -> Wheel:
    """FrostyBoy's wheel (thesis section 3.7): r = 0.265 m, b = 0.45 m, 68 grousers of 5 % r."""
    return Wheel(radius_m=0.265, width_m=0.45, n_grousers=68, grouser_height_m=0.05 * 0.265)
