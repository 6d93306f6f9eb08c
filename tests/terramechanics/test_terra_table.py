"""The simulator's interpolated tables against the direct solver (error < 1 %)."""

from __future__ import annotations

import numpy as np
import pytest

from rover_tools.errors import ParameterError
from rover_tools.terramechanics import Terrain, Wheel, WheelForceTable, solve_wheel, wheel_forces


@pytest.fixture(scope="module")
def simulation_table(frostyboy_wheel: Wheel, poorly_bonded: Terrain) -> WheelForceTable:
    return WheelForceTable.build(
        frostyboy_wheel,
        poorly_bonded,
        sinkage_m=np.geomspace(0.002, 0.26, 60),
        slip=np.linspace(-1.0, 1.0, 81),
        k_kPa_per_m=np.linspace(15.0, 70.0, 4),
        c_kPa=np.linspace(0.4, 2.0, 3),
    )


def _random_queries(n: int = 60):
    rng = np.random.default_rng(5)
    return (
        rng.uniform(0.02, 0.25, n),
        rng.uniform(-0.9, 0.95, n),
        rng.uniform(15.0, 70.0, n),
        rng.uniform(0.4, 2.0, n),
    )


def test_table_forces_within_one_percent_of_the_direct_solution(
    simulation_table: WheelForceTable, frostyboy_wheel: Wheel, poorly_bonded: Terrain
) -> None:
    normal, pull, torque = simulation_table(*_random_queries())
    for n, (z, i, k, c) in enumerate(zip(*_random_queries(), strict=True)):
        direct = wheel_forces(
            frostyboy_wheel, poorly_bonded.with_values(k_kPa_per_m=k, c_kPa=c), z, i
        )
        assert normal[n] == pytest.approx(direct.normal_force_N, rel=0.01)
        if i >= 0:
            assert torque[n] == pytest.approx(direct.resistive_torque_Nm, rel=0.01)
        # braking torques and drawbar pulls cross zero: their errors are measured against the
        # load (and its moment about the axle at the rim)
        lever = frostyboy_wheel.radius_m * direct.normal_force_N
        assert abs(torque[n] - direct.resistive_torque_Nm) < 0.01 * lever
        assert abs(pull[n] - direct.drawbar_pull_N) < 0.01 * direct.normal_force_N


def test_table_equilibrium_sinkage_within_one_percent(
    simulation_table: WheelForceTable, frostyboy_wheel: Wheel, poorly_bonded: Terrain
) -> None:
    loads = np.array([80.0, 220.0, 300.0])
    slips = np.array([0.1, 0.25, 0.6])
    ks = np.array([20.0, 40.0, 65.0])
    cs = np.array([0.6, 1.2, 1.8])
    table_sinkage = simulation_table.equilibrium_sinkage(loads, slips, ks, cs)
    assert np.all(simulation_table.supports(loads, slips, ks, cs))
    for n in range(3):
        terrain = poorly_bonded.with_values(k_kPa_per_m=ks[n], c_kPa=cs[n])
        direct = solve_wheel(frostyboy_wheel, terrain, loads[n], slips[n])
        assert table_sinkage[n] == pytest.approx(direct.sinkage_m, rel=0.01)


def test_table_needs_increasing_axes(frostyboy_wheel: Wheel, poorly_bonded: Terrain) -> None:
    with pytest.raises(ParameterError, match="increasing"):
        WheelForceTable.build(
            frostyboy_wheel, poorly_bonded, [0.1, 0.05], [0.0, 0.5], [20.0, 40.0], [1.0, 2.0]
        )
