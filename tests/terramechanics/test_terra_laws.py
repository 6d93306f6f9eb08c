"""Pressure-sinkage, shear, bulldozing, slip-sinkage and grouser laws against closed forms and
published values."""

from __future__ import annotations

import numpy as np
import pytest

from rover_tools.terramechanics import (
    Bekker,
    PoorlyBonded,
    PrestonThomas,
    WellBonded,
    minimum_grousers,
    slip_sinkage,
    terzaghi_factors,
)
from rover_tools.terramechanics.terrain import DENSE_LAYER_BLEND


def test_preston_thomas_is_linear_with_slope_k_for_small_sinkage() -> None:
    law = PrestonThomas(k_kPa_per_m=19.2, zm_m=0.54)
    z = np.array([1e-5, 1e-4, 1e-3])
    ratio = law.pressure_Pa(z, 0.45) / (19.2e3 * z)
    # -ln(1 - x) = x + x^2/2 + ...: the relative departure from k z is z / (2 zm) to first order
    np.testing.assert_allclose(ratio - 1.0, z / (2 * 0.54), rtol=1e-2)


def test_preston_thomas_matches_the_log_law_and_stays_finite_past_the_dense_layer() -> None:
    law = PrestonThomas(k_kPa_per_m=40.0, zm_m=0.3)
    z = np.linspace(0.01, 0.29, 8)
    np.testing.assert_allclose(law.pressure_Pa(z, 0.2), -40e3 * 0.3 * np.log(1 - z / 0.3))
    deep = law.pressure_Pa(np.array([0.3, 0.35, 0.5]), 0.2)
    assert np.all(np.isfinite(deep)) and np.all(np.diff(deep) > 0)
    join = (1 - DENSE_LAYER_BLEND) * 0.3
    below, above = law.pressure_Pa(np.array([join - 1e-9, join + 1e-9]), 0.2)
    assert above == pytest.approx(below, rel=1e-6)


def test_bekker_law_is_eq_3_2_in_pascal() -> None:
    law = Bekker(kc=2.49, kphi=245.9, n=1.6)
    assert law.pressure_Pa(np.array(0.1), 0.45) == pytest.approx(
        1e3 * (2.49 / 0.45 + 245.9) * 0.1**1.6
    )


def test_poorly_bonded_shear_tends_to_mohr_coulomb() -> None:
    law = PoorlyBonded(c_kPa=0.6, phi_deg=9.0, Ks_m=0.05)
    sigma = 2000.0
    strength = 600.0 + sigma * np.tan(np.radians(9.0))
    assert law.shear_stress_Pa(sigma, 10.0) == pytest.approx(strength)
    assert law.shear_stress_Pa(sigma, 0.05) == pytest.approx(strength * (1 - np.exp(-1)))
    assert law.shear_stress_Pa(sigma, -10.0) == pytest.approx(-strength)


def test_well_bonded_shear_peaks_at_kw_and_decays_to_the_residual_ratio() -> None:
    law = WellBonded(c_kPa=6.0, phi_deg=23.0, Kw_m=0.022, Kr=0.66)
    strength = 6000.0
    j = np.linspace(1e-4, 0.2, 4001)
    tau = law.shear_stress_Pa(0.0, j)
    assert j[np.argmax(tau)] == pytest.approx(0.022, abs=2e-4)
    assert law.shear_stress_Pa(0.0, 0.022) == pytest.approx(strength, rel=1e-9)
    assert law.shear_stress_Pa(0.0, 2.0) == pytest.approx(0.66 * strength, rel=1e-6)


@pytest.mark.parametrize(
    ("phi", "n_c"),
    # Terzaghi's bearing capacity factor N_c from the published table (Terzaghi 1943)
    [(0.0, 5.70), (10.0, 9.61), (20.0, 17.69), (30.0, 37.16)],
)
def test_terzaghi_nc_matches_the_published_table(phi: float, n_c: float) -> None:
    assert float(terzaghi_factors(phi)[0]) == pytest.approx(n_c, rel=5e-3)


def test_slip_sinkage_lyasko_and_modified_eq_6_13() -> None:
    z0 = 0.1
    assert slip_sinkage(z0, 0.3, 1.82, "lyasko") == pytest.approx(0.3 * 1.82 * z0)
    assert slip_sinkage(z0, 0.2, 1.82, "modified") == pytest.approx(0.2 * 1.82 * z0)
    # section 6.3.3: the modified law adds about 90 % of z0 at full slip instead of about 180 %
    assert slip_sinkage(z0, 1.0, 1.82, "modified") / z0 == pytest.approx(0.9, abs=0.02)
    assert slip_sinkage(z0, 1.0, 1.82, "lyasko") / z0 == pytest.approx(1.82)
    assert slip_sinkage(z0, -0.5, 1.82, "lyasko") == 0.0
    assert slip_sinkage(z0, 0.5, 1.82, "none") == 0.0


def test_grouser_criterion_for_frostyboy_reads_92_4_times_one_minus_slip() -> None:
    # eq. 3.16 with its square roots the right way round, h = 5 % of r, z = 0.09 m (section 3.7)
    slips = np.array([0.0, 0.2, 0.5])
    bound = minimum_grousers(0.265, 0.05 * 0.265, 0.09, slips)
    np.testing.assert_allclose(bound, 92.4 * (1 - slips), rtol=2e-3)
    # 68 grousers suffice only above about 26 % slip
    assert minimum_grousers(0.265, 0.05 * 0.265, 0.09, 0.25) > 68
    assert minimum_grousers(0.265, 0.05 * 0.265, 0.09, 0.27) < 68
