"""Depth models against hand-derived limits: constant density, two layers, monotony, bad files."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from alps_app.depth import (
    ConstantPermittivity,
    DensityDepthModel,
    depth_model_from_dict,
    parse_depth_model,
)
from alps_app.depth.density import (
    ExponentialDensity,
    HerronLangwayDensity,
    MeasuredDensity,
    read_density_csv,
)
from alps_app.errors import ALPSFormatError, ALPSParameterError

C = 0.299792458  # m/ns
TWTT = np.linspace(-20.0, 1200.0, 611)


def write(tmp_path, text, name="profile.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def kovacs_index(rho_kg_m3):
    """sqrt(eps) of Kovacs et al. (1995), written out: 1 + 0.845 rho[g/cm^3]."""
    return 1.0 + 0.845 * rho_kg_m3 / 1000.0


@pytest.mark.parametrize("relation", ["kovacs", "looyenga"])
def test_constant_density_profile_equals_constant_permittivity(tmp_path, relation):
    path = write(tmp_path, "depth_m,density_kg_m3\n0,400\n3.5,400\n12,400\n")
    model = DensityDepthModel(read_density_csv(path), relation)
    if relation == "kovacs":
        eps = kovacs_index(400.0) ** 2
    else:  # Looyenga: eps^(1/3) = 1 + (rho / 917) (3.15^(1/3) - 1)
        eps = (1 + 400 / 917 * (3.15 ** (1 / 3) - 1)) ** 3
    constant = ConstantPermittivity(eps)
    np.testing.assert_allclose(model.depth_m(TWTT), constant.depth_m(TWTT), rtol=1e-12, atol=1e-12)
    # and the closed form itself, with the velocity c / sqrt(eps)
    np.testing.assert_allclose(constant.depth_m(TWTT), TWTT * C / (2 * math.sqrt(eps)))


@pytest.mark.parametrize("extend", ["last", "herron-langway"])
def test_two_layer_profile_is_piecewise_linear_by_hand(tmp_path, extend):
    # 300 kg/m^3 down to 5 m, then 600 kg/m^3 (a step at 5 m); below 20 m: the last density
    # (the fitted Herron-Langway slope is used only for "herron-langway")
    path = write(tmp_path, "depth_m,density_kg_m3\n0,300\n5,300\n5,600\n20,600\n")
    model = DensityDepthModel(read_density_csv(path, extend="last"))
    n1, n2 = 1 + 0.845 * 0.3, 1 + 0.845 * 0.6
    t1 = 2 * 5.0 * n1 / C  # two-way time to the step
    t = np.linspace(0, 400, 401)
    by_hand = np.where(t <= t1, t * C / (2 * n1), 5.0 + (t - t1) * C / (2 * n2))
    np.testing.assert_allclose(model.depth_m(t), by_hand, rtol=0, atol=1e-9)
    assert model.depth_m(t1) == pytest.approx(5.0)
    assert "last density 600 kg/m^3" in model.description
    if extend == "herron-langway":
        fitted = DensityDepthModel(read_density_csv(path))
        assert "Herron-Langway curve fitted" in fitted.description
        # identical above the last row, denser (so shallower) below it
        np.testing.assert_allclose(fitted.depth_m(t[t < 190]), by_hand[t < 190], atol=1e-9)
        deep = 2 * (5 * n1 + 15 * n2) / C + 100
        assert fitted.depth_m(deep) < model.depth_m(deep)
        assert fitted.profile.density(np.array([50.0]))[0] > 600


def test_herron_langway_density_by_hand():
    # Herron and Langway (1980) eqs. 7 and 9, evaluated here from the paper's formulas
    hl = HerronLangwayDensity(360.0, 248.0, 0.3)
    k0 = 11 * math.exp(-10160 / (8.314 * 248.0))
    rho_i = 0.917
    z = 5.0
    zeta = math.exp(rho_i * k0 * z) * 0.36 / (rho_i - 0.36)
    assert hl.density(np.array([z]))[0] == pytest.approx(1000 * rho_i * zeta / (1 + zeta))
    h55 = (math.log(0.55 / (rho_i - 0.55)) - math.log(0.36 / (rho_i - 0.36))) / (rho_i * k0)
    assert hl.critical_depth_m == pytest.approx(h55)
    assert hl.density(np.array([h55]))[0] == pytest.approx(550.0)
    # stage 2: k1 = 575 exp(-21400 / RT), rate rho_i k1 / sqrt(A)
    k1 = 575 * math.exp(-21400 / (8.314 * 248.0))
    zeta2 = math.exp(rho_i * k1 * 30 / math.sqrt(0.3)) * 0.55 / (rho_i - 0.55)
    rho_deep = hl.density(np.array([h55 + 30]))[0]
    assert rho_deep == pytest.approx(1000 * rho_i * zeta2 / (1 + zeta2))


@pytest.mark.parametrize(
    "profile",
    [
        HerronLangwayDensity(340.0, 244.0, 0.25),
        ExponentialDensity(350.0, 25.0),
        MeasuredDensity([0, 1, 2.5, 7, 15], [320, 380, 420, 480, 540]),
    ],
    ids=["herron-langway", "exponential", "measured"],
)
def test_depth_agrees_with_an_independent_integration(profile):
    """Integrate dz/dt = c / (2 sqrt(eps(rho(z)))) with an ODE solver, independent of the grid."""
    model = DensityDepthModel(profile)

    def rate(_t, z):
        return [C / (2 * kovacs_index(profile.density(np.array([max(z[0], 0.0)]))[0]))]

    t = np.linspace(0, 1000, 51)
    ode = solve_ivp(rate, (0, 1000), [0.0], t_eval=t, rtol=1e-10, atol=1e-10, max_step=2.0)
    np.testing.assert_allclose(model.depth_m(t), ode.y[0], atol=2e-4)


@given(
    rho=st.lists(st.floats(50, 917), min_size=1, max_size=8),
    steps=st.lists(st.floats(0, 10), min_size=8, max_size=8),
    relation=st.sampled_from(["kovacs", "looyenga"]),
    extend=st.sampled_from(["last", "herron-langway"]),
)
def test_depth_never_decreases_with_time(rho, steps, relation, extend):
    depth = np.cumsum(steps[: len(rho)]) - steps[0]
    model = DensityDepthModel(MeasuredDensity(depth, rho, extend), relation)
    d = model.depth_m(TWTT)
    assert np.all(np.diff(d) >= 0)
    assert d[TWTT == 0] == 0
    # never faster than light in vacuum, never slower than in ice
    t = TWTT[TWTT > 0]
    assert np.all(model.depth_m(t) <= t * C / 2 + 1e-9)
    assert np.all(model.depth_m(t) >= t * C / (2 * kovacs_index(917.0)) - 1e-9)


def test_density_uncertainty_of_a_constant_profile_by_hand():
    model = DensityDepthModel(MeasuredDensity([0, 10], [400, 400], "last"), density_sigma_kg_m3=25)
    t = np.array([0.0, 100.0, 500.0])
    lighter = t * C / (2 * kovacs_index(375.0))
    denser = t * C / (2 * kovacs_index(425.0))
    np.testing.assert_allclose(model.depth_sigma_m(t), 0.5 * (lighter - denser))
    assert ConstantPermittivity(2.0).depth_sigma_m(t) is None


def test_exponential_profile_limits():
    p = ExponentialDensity(330.0, 20.0, 900.0)
    rho = p.density(np.array([0.0, 20.0, 1000.0]))
    assert rho[0] == pytest.approx(330.0)
    assert rho[1] == pytest.approx(900 - 570 / math.e)
    assert rho[2] == pytest.approx(900.0)


@pytest.mark.parametrize(
    ("text", "line", "reason"),
    [
        ("depth_m,density_kg_m3\n0,300\n1,\n", 3, "density_kg_m3 missing"),
        ("depth_m,density_kg_m3\n0,300\n,350\n", 3, "depth_m missing"),
        ("depth_m,density_kg_m3\n0,300\n-1,350\n", 3, "negative depth"),
        ("depth_m,density_kg_m3\n0,300\n2,350\n1.5,360\n", 4, "above the previous row"),
        ("depth_m,density_kg_m3\n0,30\n", 2, "outside 50-917"),
        ("depth_m,density_kg_m3\n0,300\n1,950\n", 3, "outside 50-917"),
        ("depth_m,density_kg_m3\n0,abc\n", 2, "not a number"),
        ("depth,rho\n0,300\n", 1, "header must name depth_m and density_kg_m3"),
    ],
)
def test_bad_density_csv_names_file_line_and_reason(tmp_path, text, line, reason):
    path = write(tmp_path, text)
    with pytest.raises(ALPSFormatError) as info:
        read_density_csv(path)
    message = str(info.value)
    assert str(path) in message and f"line {line}" in message and reason in message
    with pytest.raises(ALPSFormatError, match="line"):
        parse_depth_model(str(path))


def test_parse_depth_model_values_and_files(tmp_path):
    assert parse_depth_model("3.15") == ConstantPermittivity(3.15)
    csv_path = write(tmp_path, "depth_m,density_kg_m3\n0,350\n10,500\n", "core.csv")
    assert isinstance(parse_depth_model(str(csv_path)).profile, MeasuredDensity)
    toml = write(
        tmp_path,
        'model = "profile"\nfile = "core.csv"\nextend = "last"\nrelation = "looyenga"\n',
        "m.toml",
    )
    model = parse_depth_model(str(toml))
    assert model.relation == "looyenga" and model.profile.extend == "last"
    hl = write(
        tmp_path,
        'model = "herron-langway"\nsurface_density_kg_m3 = 350.0\ntemperature_K = 244\n'
        "accumulation_m_we_per_yr = 0.25\ndensity_sigma_kg_m3 = 20\n",
        "hl.toml",
    )
    model = parse_depth_model(str(hl))
    assert model.profile == HerronLangwayDensity(350.0, 244.0, 0.25)
    assert model.depth_sigma_m(np.array([300.0]))[0] > 0
    # every model survives its JSON description (the session file stores it)
    for m in (model, parse_depth_model(str(toml)), ConstantPermittivity(2.5)):
        back = depth_model_from_dict(m.to_dict())
        np.testing.assert_array_equal(back.depth_m(TWTT), m.depth_m(TWTT))


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ('model = "herron-langway"\nsurface_density_kg_m3 = 350\n', "temperature_K"),
        ('model = "exponential"\nsurface_density_kg_m3 = 30\nscale_depth_m = 5\n', "50-917"),
        ('model = "constant"\npermittivity = 2\ncolour = 1\n', "unknown key"),
        ('model = "magic"\n', "model must be one of"),
        ('model = "profile"\nfile = "missing.csv"\n', "missing.csv"),
        ("model = \n", "cannot read"),
    ],
)
def test_bad_toml_models_are_refused_with_the_file(tmp_path, text, reason):
    path = write(tmp_path, text, "bad.toml")
    with pytest.raises(ALPSFormatError, match=reason) as info:
        parse_depth_model(str(path))
    assert str(path) in str(info.value)


def test_bad_values_are_refused():
    with pytest.raises(ALPSParameterError):
        parse_depth_model("0.5")
    with pytest.raises(ALPSParameterError, match="FILE.csv"):
        parse_depth_model("core.xlsx")


def test_rows_closer_than_a_millimetre_are_one_point_of_the_profile():
    # found by the property test: a fit over rows 1e-300 m apart made LAPACK fail
    profile = MeasuredDensity(np.array([0.0, 1e-300]), np.array([400.0, 400.0]), "herron-langway")
    assert profile.slope_per_m == 0.0
    t = np.array([0.0, 100.0, 500.0])
    expected = t * C / (2 * kovacs_index(400.0))
    np.testing.assert_allclose(DensityDepthModel(profile).depth_m(t), expected)
