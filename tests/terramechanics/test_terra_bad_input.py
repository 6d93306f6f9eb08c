"""Bad parameters and files give typed errors naming what is wrong, never NaN."""

from __future__ import annotations

from pathlib import Path

import pytest

from rover_tools.errors import LogFormatError, ParameterError
from rover_tools.terramechanics import (
    PoorlyBonded,
    PrestonThomas,
    Terrain,
    Wheel,
    WheelTerrain,
    load_terrain,
    solve_wheel,
    wheel_forces,
)
from rover_tools.wheel_design import load_rover


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: Wheel(0.265, -0.45), "width"),
        (lambda: Wheel(0.0, 0.45), "radius"),
        (lambda: Wheel(0.265, 0.45, n_grousers=-1), "grousers"),
        (lambda: PrestonThomas(19.2, 0.0), "zm"),
        (lambda: PrestonThomas(-1.0, 0.5), "k must"),
        (lambda: PoorlyBonded(0.6, 95.0, 0.05), "phi"),
        (lambda: PoorlyBonded(0.6, 9.0, float("nan")), "Ks"),
        (lambda: WheelTerrain(theta2_deg=10.0), "theta2"),
        (lambda: WheelTerrain(theta2_deg=None, sinkage_ratio=None), "exactly one"),
        (lambda: WheelTerrain(slip_sinkage="deep"), "slip_sinkage"),
    ],
)
def test_bad_parameters_raise_parameter_error(build, message: str) -> None:
    with pytest.raises(ParameterError, match=message):
        build()


@pytest.mark.parametrize("slip", [-1.5, 1.01, float("nan")])
def test_slip_outside_the_unit_interval_is_rejected(poorly_bonded: Terrain, slip: float) -> None:
    with pytest.raises(ParameterError, match="slip"):
        solve_wheel(Wheel(0.265, 0.45), poorly_bonded, 200.0, slip)
    with pytest.raises(ParameterError, match="slip"):
        wheel_forces(Wheel(0.265, 0.45), poorly_bonded, 0.1, slip)


def test_non_positive_load_and_impossible_sinkage_are_rejected(poorly_bonded: Terrain) -> None:
    with pytest.raises(ParameterError, match="load"):
        solve_wheel(Wheel(0.265, 0.45), poorly_bonded, -5.0, 0.2)
    with pytest.raises(ParameterError, match="sinkage"):
        wheel_forces(Wheel(0.265, 0.45), poorly_bonded, 0.3, 0.2)


def test_unknown_terrain_parameter_is_rejected(poorly_bonded: Terrain) -> None:
    with pytest.raises(ParameterError, match="kphi"):
        poorly_bonded.with_values(kphi=200.0)
    with pytest.raises(ParameterError, match="zm"):
        poorly_bonded.with_values(zm_m=-0.1)


def test_unknown_preset_lists_the_presets() -> None:
    with pytest.raises(ParameterError, match="poorly-bonded-low-stiffness"):
        load_terrain("no-such-snow")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[pressure\nmodel = 1", "cannot read"),
        ('[shear]\nmodel = "poorly-bonded"\nc_kPa = 1\nphi_deg = 9\nKs_m = 0.03\n', "pressure"),
        ('[pressure]\nmodel = "linear"\n[shear]\nmodel = "poorly-bonded"\n', "model"),
        (
            '[pressure]\nmodel = "preston-thomas"\nk_kPa_per_m = 20\n'
            '[shear]\nmodel = "poorly-bonded"\nc_kPa = 1\nphi_deg = 9\nKs_m = 0.03\n',
            "zm_m",
        ),
    ],
)
def test_malformed_terrain_file_names_the_file(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "snow.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(LogFormatError, match=message) as error:
        load_terrain(path)
    assert str(path) in str(error.value)


def test_out_of_range_value_in_a_file_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "soft.toml"
    path.write_text(
        '[pressure]\nmodel = "preston-thomas"\nk_kPa_per_m = 20\nzm_m = -1\n'
        '[shear]\nmodel = "poorly-bonded"\nc_kPa = 1\nphi_deg = 9\nKs_m = 0.03\n',
        encoding="utf-8",
    )
    with pytest.raises(ParameterError, match="soft.toml.*zm"):
        load_terrain(path)


def test_a_terrain_or_rover_file_that_is_not_utf8_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "latin1.toml"
    path.write_bytes(b"name = '\xe9t\xe9'\n")
    with pytest.raises(LogFormatError, match="cannot read") as error:
        load_terrain(path)
    assert error.value.path == str(path)
    with pytest.raises(LogFormatError, match="cannot read") as error:
        load_rover(path)
    assert error.value.path == str(path)


def test_a_text_where_a_number_belongs_is_named(tmp_path: Path) -> None:
    path = tmp_path / "typo.toml"
    path.write_text(
        '[pressure]\nmodel = "preston-thomas"\nk_kPa_per_m = "20"\nzm_m = 0.54\n'
        '[shear]\nmodel = "poorly-bonded"\nc_kPa = 1\nphi_deg = 9\nKs_m = 0.03\n',
        encoding="utf-8",
    )
    with pytest.raises(ParameterError, match=r"typo.toml.*k_kPa_per_m must be a number"):
        load_terrain(path)
