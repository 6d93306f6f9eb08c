"""Qualitative results of thesis section 3.7 (figs. 3.6 and 3.7)."""

from __future__ import annotations

import numpy as np
import pytest

from rover_tools.terramechanics import Terrain
from rover_tools.wheel_design import sweep


@pytest.mark.parametrize(
    ("snow", "base"), [("well_bonded", (0.1, 0.2)), ("poorly_bonded", (0.2, 0.25))]
)
def test_wider_wheel_cuts_sinkage_more_per_unit_torque_than_larger_radius(
    request, snow: str, base: tuple[float, float]
) -> None:
    """Fig. 3.7: at constant load, widening the wheel lowers sinkage more per Nm of added
    resistive torque than enlarging its radius by the same amount."""
    terrain: Terrain = request.getfixturevalue(snow)
    width, radius = base
    result = sweep(terrain, [width, width + 0.2], [radius, radius + 0.2], [60.0, 90.0], 0.25)
    assert np.all(result.status == "ok")
    for m in range(2):
        z, torque = result.sinkage_m[m], result.resistive_torque_Nm[m]
        wider = (z[0, 0] - z[1, 0]) / max(torque[1, 0] - torque[0, 0], 1e-9)
        larger = (z[0, 0] - z[0, 1]) / max(torque[0, 1] - torque[0, 0], 1e-9)
        assert z[1, 0] < z[0, 0] and z[0, 1] < z[0, 0]
        assert wider > larger


def test_larger_radius_cuts_compaction_resistance_more_than_wider_wheel(
    poorly_bonded: Terrain,
) -> None:
    """Fig. 3.6a (and Wong): for the same 0.3 m increase, a larger radius lowers the compaction
    resistance more than a wider wheel in the poorly bonded snow."""
    result = sweep(poorly_bonded, [0.2, 0.5], [0.25, 0.55], [60.0], 0.25)
    assert np.all(result.status == "ok")
    compaction = result.compaction_resistance_N[0]
    assert compaction[0, 1] < compaction[1, 0] < compaction[0, 0]


def test_in_well_bonded_snow_a_wider_wheel_cuts_compaction_more(well_bonded: Terrain) -> None:
    """Departure from fig. 3.6b, documented in the README: with the Bekker rear region of
    eq. 3.5 as printed (theta_2 = -15 deg), widening the wheel 0.1 -> 0.4 m lowers the compaction
    resistance of a 60 kg rover more (60 %) than enlarging its radius 0.2 -> 0.5 m (47 %); the
    thesis' figure shows the opposite."""
    result = sweep(well_bonded, [0.1, 0.4], [0.2, 0.5], [60.0], 0.25)
    assert np.all(result.status == "ok")
    c = result.compaction_resistance_N[0]
    wider, larger = 1 - c[1, 0] / c[0, 0], 1 - c[0, 1] / c[0, 0]
    assert wider == pytest.approx(0.60, abs=0.02)
    assert larger == pytest.approx(0.47, abs=0.02)
