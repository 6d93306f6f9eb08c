"""Wheel forces and the equilibrium solver against an independent adaptive-quadrature version of
thesis eqs. 3.3-3.13, closed-form limits and the thesis' own results."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from rover_tools.terramechanics import (
    STATUS_IMMOBILIZED,
    STATUS_OK,
    Terrain,
    Wheel,
    load_terrain,
    solve_wheel,
    wheel_forces,
)
from tests.terramechanics.conftest import FROSTYBOY_LOAD_N


def reference_forces(r, b, z, slip, k_kPa, zm, c_kPa, phi_deg, ks, theta2_deg, c1=0.18, c2=0.32):
    """Eqs. 3.3-3.13 for a Preston-Thomas, poorly bonded snow with scipy's adaptive quad."""
    theta1 = np.arccos(1 - z / r)
    thetam = (c1 + c2 * slip) * theta1
    theta2 = np.radians(theta2_deg)

    def pressure(depth):
        return 1e3 * k_kPa * zm * -np.log(1 - depth / zm)

    def sigma(theta):
        if theta >= thetam:
            return pressure(r * (np.cos(theta) - np.cos(theta1)))
        mirrored = theta1 - (theta - theta2) / (thetam - theta2) * (theta1 - thetam)
        return pressure(r * (np.cos(mirrored) - np.cos(theta1)))

    def tau(theta):
        j = r * ((theta1 - theta) - (1 - slip) * (np.sin(theta1) - np.sin(theta)))
        strength = 1e3 * c_kPa + sigma(theta) * np.tan(np.radians(phi_deg))
        return np.sign(j) * strength * (1 - np.exp(-abs(j) / ks))

    def integral(f):
        return (
            quad(f, theta2, thetam, epsabs=0, epsrel=1e-11)[0]
            + quad(f, thetam, theta1, epsabs=0, epsrel=1e-11)[0]
        )

    normal = r * b * integral(lambda t: sigma(t) * np.cos(t) + tau(t) * np.sin(t))
    thrust = r * b * integral(lambda t: tau(t) * np.cos(t))
    compaction = r * b * integral(lambda t: sigma(t) * np.sin(t))
    torque = r**2 * b * integral(tau)
    return normal, thrust, compaction, torque


@pytest.mark.parametrize(("z", "slip"), [(0.126, 0.25), (0.05, 0.6), (0.2, -0.3)])
def test_forces_match_adaptive_quadrature(poorly_bonded: Terrain, z: float, slip: float) -> None:
    wheel = Wheel(0.265, 0.45)
    forces = wheel_forces(wheel, poorly_bonded, z, slip)
    expected = reference_forces(0.265, 0.45, z, slip, 19.2, 0.54, 0.6, 9.0, 0.05, -15.0)
    got = (
        forces.normal_force_N,
        forces.thrust_N,
        forces.compaction_resistance_N,
        forces.resistive_torque_Nm,
    )
    np.testing.assert_allclose(got, expected, rtol=1e-4)


def test_frostyboy_case_of_the_thesis_code(poorly_bonded: Terrain) -> None:
    """90 kg, 4 wheels, b 0.45 m, r 0.265 m, table 3.3 poorly bonded, slip 0.25, theta_2 -15 deg:
    the thesis' code gives a sinkage of 0.126 m and a resistive torque of 23.4 Nm per wheel."""
    state = solve_wheel(Wheel(0.265, 0.45), poorly_bonded, FROSTYBOY_LOAD_N, 0.25)
    assert state.status == STATUS_OK
    assert state.sinkage_m == pytest.approx(0.126, rel=0.01)
    assert state.resistive_torque_Nm == pytest.approx(23.4, rel=0.01)


@pytest.mark.parametrize("snow", ["poorly_bonded", "well_bonded"])
@pytest.mark.parametrize(("load", "slip"), [(50.0, 0.0), (FROSTYBOY_LOAD_N, 0.25), (400.0, -0.4)])
def test_solved_sinkage_balances_the_load(request, snow: str, load: float, slip: float) -> None:
    terrain = request.getfixturevalue(snow)
    state = solve_wheel(Wheel(0.265, 0.45), terrain, load, slip)
    assert state.status == STATUS_OK
    assert state.normal_force_N == pytest.approx(load, rel=1e-3)


def test_array_solver_balances_every_load(well_bonded: Terrain) -> None:
    loads = np.array([[30.0], [150.0], [600.0]])
    slips = np.array([-0.5, 0.0, 0.3, 0.9])
    state = solve_wheel(Wheel(0.25, 0.3), well_bonded, loads, slips)
    assert state.sinkage_m.shape == (3, 4)
    np.testing.assert_allclose(state.normal_force_N, np.broadcast_to(loads, (3, 4)), rtol=1e-3)
    scalar = solve_wheel(Wheel(0.25, 0.3), well_bonded, 150.0, 0.3)
    assert state.sinkage_m[1, 2] == pytest.approx(scalar.sinkage_m, rel=1e-3)


def test_drawbar_pull_rises_with_slip_for_poorly_bonded_snow(poorly_bonded: Terrain) -> None:
    """In SI the cohesion term of the bulldozing resistance dominates and shrinks as theta_m
    moves forward with slip (eq. 3.3), so the drawbar pull rises with slip at every slip."""
    slips = np.linspace(0.0, 1.0, 11)
    si = poorly_bonded.with_values(bulldozing_model="si")
    state = solve_wheel(Wheel(0.265, 0.45), si, np.full(11, FROSTYBOY_LOAD_N), slips)
    assert np.all(np.diff(state.drawbar_pull_N) > 0)
    assert np.all(np.diff(state.thrust_N) > 0)


def test_thrust_at_zero_slip_vanishes_with_the_contact_angle(poorly_bonded: Terrain) -> None:
    """At i = 0, eq. 3.10 leaves j = r(theta_1 - theta - sin theta_1 + sin theta) = O(theta_1^3),
    against O(i theta_1) when slipping: with the exit at bottom dead centre the thrust ratio
    falls as theta_1^2."""
    wheel = Wheel(0.265, 0.45)
    terrain = poorly_bonded.with_values(theta2_deg=0.0)
    sinkages = np.array([0.001, 0.00025])
    rolling = wheel_forces(wheel, terrain, sinkages, 0.0).thrust_N
    slipping = wheel_forces(wheel, terrain, sinkages, 0.2).thrust_N
    ratio = rolling / slipping
    theta1 = np.arccos(1 - sinkages / 0.265)
    assert ratio[1] < 0.05
    assert ratio[0] / ratio[1] == pytest.approx((theta1[0] / theta1[1]) ** 2, rel=0.1)


def test_rear_region_uses_theta2(poorly_bonded: Terrain, well_bonded: Terrain) -> None:
    wheel = Wheel(0.265, 0.45)
    for terrain in (poorly_bonded, well_bonded):
        exit_at_bdc = wheel_forces(wheel, terrain.with_values(theta2_deg=0.0), 0.08, 0.2)
        exit_behind = wheel_forces(wheel, terrain, 0.08, 0.2)
        assert exit_behind.normal_force_N > 1.02 * exit_at_bdc.normal_force_N
        assert exit_behind.theta2_rad == pytest.approx(np.radians(-15.0))


def test_sinkage_ratio_gives_theta2_of_eq_6_14(poorly_bonded: Terrain) -> None:
    terrain = poorly_bonded.with_values(sinkage_ratio=0.07)
    forces = wheel_forces(Wheel(0.265, 0.45), terrain, 0.13, 0.2)
    # section 6.4: lambda = 0.07 gives about -15 deg at a sinkage of about 13 cm
    assert np.degrees(forces.theta2_rad) == pytest.approx(-15.0, abs=0.3)


def test_slip_sinkage_is_added_to_the_static_sinkage(poorly_bonded: Terrain) -> None:
    terrain = poorly_bonded.with_values(slip_sinkage="lyasko")
    state = solve_wheel(Wheel(0.265, 0.45), terrain, 100.0, 0.2)
    static = solve_wheel(Wheel(0.265, 0.45), poorly_bonded, 100.0, 0.2)
    assert state.static_sinkage_m == pytest.approx(static.sinkage_m, rel=1e-3)
    assert state.sinkage_m == pytest.approx(static.sinkage_m * (1 + 0.2 * 1.82), rel=1e-3)


def test_unsupportable_load_is_reported_as_immobilized(poorly_bonded: Terrain) -> None:
    state = solve_wheel(Wheel(0.2, 0.1), poorly_bonded, 5000.0, 0.2)
    assert state.status == STATUS_IMMOBILIZED
    assert state.sinkage_m == pytest.approx(0.2)
    assert np.isfinite(state.resistive_torque_Nm) and np.isfinite(state.drawbar_pull_N)
    mixed = solve_wheel(Wheel(0.2, 0.1), poorly_bonded, np.array([20.0, 5000.0]), 0.2)
    assert list(mixed.status) == [STATUS_OK, STATUS_IMMOBILIZED]
    assert not mixed.ok


@pytest.mark.parametrize("snow", ["bekker-3", "preston-1", "gp-data-4-bekker", "simulation"])
def test_solver_finds_the_shallowest_equilibrium_of_a_dense_scan(snow: str) -> None:
    """Across wheel sizes, loads and driving or braking slips, the static sinkage is the first
    sinkage of a fine scan (4000 steps) at which the snow carries the load."""
    terrain = load_terrain(snow)
    rng = np.random.default_rng(11)
    for _ in range(6):
        r, b = rng.uniform(0.15, 0.6), rng.uniform(0.08, 0.6)
        load, slip = rng.uniform(20.0, 800.0), rng.uniform(-1.0, 1.0)
        state = solve_wheel(Wheel(r, b), terrain, load, slip)
        z = np.linspace(0.0, r, 4001)[1:]
        carried = wheel_forces(Wheel(r, b), terrain, z, slip).normal_force_N >= load
        expected = z[np.argmax(carried)] if carried.any() else r
        assert state.static_sinkage_m == pytest.approx(expected, abs=z[0])
        if not carried.any():
            assert state.status == STATUS_IMMOBILIZED
