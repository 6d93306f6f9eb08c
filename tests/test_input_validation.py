"""Numbers read from files and the command line are checked at the boundary: one regression
test per value the adversarial review found accepted, or ending in a traceback."""

from __future__ import annotations

import warnings

import h5py
import numpy as np
import pytest
import scipy.io

from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io import read_radargram
from alps_app.io.dzt import write_dzt
from alps_app.io.matlab import read_mat_radargram
from alps_app.io.radargram import Radargram
from alps_app.picking.commands import AddLayer
from alps_app.picking.layers import LayerSet
from alps_app.picking.session import load_session, save_session
from alps_app.processing.distance import distance_normalise
from rover_tools.cli import main as rover_cli
from rover_tools.errors import LogFormatError
from rover_tools.logio import read_log


def _matrix() -> np.ndarray:
    return np.random.default_rng(3).normal(size=(64, 12)).astype(np.float32)


@pytest.mark.parametrize(
    ("name", "value"),
    [("sample_interval_ns", 1e300), ("permittivity", 1e300), ("first_sample", 1e12)],
)
def test_absurd_mat_radargram_fields_are_refused_naming_the_key(tmp_path, name, value):
    path = tmp_path / "rg.mat"
    scipy.io.savemat(path, {"data": _matrix(), name: value})
    with pytest.raises(ALPSFormatError, match=name) as info:
        read_mat_radargram(path)
    assert info.value.path == str(path) and "[" in info.value.reason  # the range is named


def test_sound_mat_radargram_fields_are_kept(tmp_path):
    path = tmp_path / "rg.mat"
    fields = {"sample_interval_ns": 0.2, "permittivity": 3.15, "first_sample": 2}
    scipy.io.savemat(path, {"data": _matrix(), **fields})
    rg = read_mat_radargram(path)
    assert (rg.sample_interval_ns, rg.permittivity, rg.first_sample) == (0.2, 3.15, 2)


@pytest.fixture
def session(tmp_path):
    rg = Radargram(_matrix(), 0.5)
    rg.data[30, :] += 10.0
    layerset = LayerSet(radargram=rg)
    AddLayer(layerset, (3, 30), N=10, H=4, P=2).do()
    return save_session(tmp_path / "s.h5", layerset)


@pytest.mark.parametrize(
    ("where", "key", "value"),
    [
        ("layers/1", "picks", 10**15),
        ("radargram", "sample_interval_ns", -0.5),
        ("radargram", "permittivity", 0.0),
    ],
)
def test_absurd_session_values_are_refused(session, where, key, value):
    with h5py.File(session, "a") as f:  # edited by hand: also breaks the seal
        group = f[where]
        if key in group:
            group[key][...] = value
        else:
            group.attrs[key] = value
    from alps_app.checked_hdf5 import trust

    trust(session)  # the values, not the seal, must be what is refused
    with pytest.raises(ALPSFormatError, match=key if key != "picks" else "beyond"):
        load_session(session)


def test_a_huge_scan_number_in_the_dzg_does_not_block_the_radargram(tmp_path):
    rng = np.random.default_rng(0)
    rg = Radargram(
        np.round(rng.normal(size=(64, 20)) * 100).astype(np.float32),
        0.5,
        first_sample=1,
        lat=np.linspace(73.0, 73.01, 20),
        lon=np.linspace(-49.0, -48.99, 20),
    )
    path = tmp_path / "x.DZT"
    write_dzt(path, rg)
    dzg = tmp_path / "x.DZG"
    text = dzg.read_text()
    dzg.write_text(text.replace("$GSSIS,0,", "$GSSIS," + "9" * 400 + ",", 1))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        back = read_radargram(path)
    assert back.n_traces == 20
    assert np.isfinite(back.lat[5]) and abs(back.lat[5] - rg.lat[5]) < 1e-4


def test_a_station_spacing_that_would_exhaust_memory_is_refused_before_allocating():
    rg = Radargram(
        _matrix(), 0.5, lat=np.linspace(73.0, 73.01, 12), lon=np.linspace(-49.0, -48.99, 12)
    )
    with pytest.raises(ALPSParameterError, match="memory"):
        distance_normalise(rg, spacing_m=1e-12)


def _frostyboy(path, **events) -> None:
    n = 40
    fields = {name: np.linspace(0, 1, n) for name in ("t", "v_X", "dist")}
    for w in ("fl", "fr", "rl", "rr"):
        fields[f"w{w}"] = np.full(n, 2.0)
        fields[f"T_{w}"] = np.full(n, 3.0)
    scipy.io.savemat(path, {"e": fields, **events}, do_compression=True)


def test_a_frostyboy_annotation_of_inf_is_a_format_error(tmp_path):
    path = tmp_path / "event.mat"
    _frostyboy(path, start=np.inf, stop=30)
    with pytest.raises(LogFormatError, match="'start'"):
        read_log(path)


def test_byte_flips_in_a_compressed_frostyboy_log_are_format_errors(tmp_path):
    path = tmp_path / "event.mat"
    _frostyboy(path, start=2, stop=30)
    raw = path.read_bytes()
    outcomes = set()
    for offset in range(140, len(raw), max(1, (len(raw) - 140) // 25)):
        flipped = bytearray(raw)
        flipped[offset] ^= 0x5A
        path.write_bytes(bytes(flipped))
        try:
            read_log(path)
            outcomes.add("read")
        except LogFormatError:
            outcomes.add("refused")
    assert "refused" in outcomes  # and nothing else escaped as a traceback


@pytest.mark.parametrize("option", ["--threshold", "--gate-speed", "--arm-speed"])
@pytest.mark.parametrize("value", ["nan", "inf"])
def test_idea_replay_refuses_non_finite_settings(capsys, option, value):
    from alps_app.resources import sample_data_path

    log = sample_data_path("rover_logs", "immobilization_run.csv")
    with pytest.raises(SystemExit) as stop:
        rover_cli(["idea", "replay", str(log), option, value])
    assert stop.value.code == 2
    assert "finite" in capsys.readouterr().err


def _log_with_absurd_speeds(tmp_path, value: str):
    """The sample immobilization log with ``value`` as speed and torque over 9 samples."""
    from alps_app.resources import sample_data_path

    lines = sample_data_path("rover_logs", "immobilization_run.csv").read_text().splitlines()
    header = next(i for i, line in enumerate(lines) if line.startswith("t,"))
    columns = lines[header].split(",")
    out = lines[: header + 1]
    for k, line in enumerate(lines[header + 1 :]):
        row = line.split(",")
        if 50 < k < 60:
            row[columns.index("v_X")] = row[columns.index("T_fl")] = value
        out.append(",".join(row))
    path = tmp_path / "absurd.csv"
    path.write_text("\n".join(out) + "\n")
    return path


@pytest.mark.parametrize("options", [[], ["--no-refine"], ["--unconstrained"]])
def test_identification_on_absurd_speeds_is_a_typed_error_or_a_finite_bank(
    tmp_path, capsys, options
):
    # 1e300 m/s made the refinement fail deep in scipy (and overflowed the fit measure)
    log = _log_with_absurd_speeds(tmp_path, "1e300")
    argv = ["idea", "identify", str(log), "--segments", "nominal:0:100,immobilization:100:200"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow warning either
        code = rover_cli([*argv, "--out", str(tmp_path / "bank.json"), *options])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    if code == 1:
        assert "segment nominal:0:100" in err and "fit" in err
    else:
        assert code == 0
        from rover_tools.idea.bank import load_bank

        bank = load_bank(tmp_path / "bank.json")
        assert np.isfinite(bank.phi).all() and np.isfinite(bank.gamma).all()


def test_an_integration_step_that_would_take_days_is_refused_before_simulating(tmp_path, capsys):
    from alps_app.resources import resource_path

    text = resource_path("scenarios", "commanded_stop.toml").read_text()
    scenario = tmp_path / "s.toml"
    scenario.write_text(text.replace("[run]\n", "[run]\ndt_s = 1e-7\n", 1))
    assert rover_cli(["simulate", str(scenario), "--out", str(tmp_path / "log.csv")]) == 1
    err = capsys.readouterr().err
    assert "dt_s = 1e-07" in err and "1.4e+08 integration steps" in err and "1,000,000" in err
    assert not (tmp_path / "log.csv").exists()


HUGE = "1" + "0" * 400
"""A 400-digit integer: TOML and JSON read it exactly, and it overflows a float."""


@pytest.mark.parametrize(
    ("resource", "key", "loader"),
    [
        (("rovers", "frostyboy.toml"), "mass_kg = 90.0", "rover"),
        (("snows", "simulation.toml"), "k_kPa_per_m = 40.0", "terrain"),
        (("scenarios", "commanded_stop.toml"), "duration_s = 14.0", "scenario"),
        (("idea", "frostyboy_bank.json"), '"phi": 0.5374', "bank"),
    ],
)
def test_a_400_digit_integer_is_a_typed_error_naming_the_file(tmp_path, resource, key, loader):
    from alps_app.resources import resource_path
    from rover_tools.errors import RoverToolsError
    from rover_tools.idea.bank import load_bank
    from rover_tools.simulation.scenario import load_scenario
    from rover_tools.terramechanics import load_terrain
    from rover_tools.wheel_design.rovers import load_rover

    text = resource_path(*resource).read_text()
    assert key in text
    name, _, _ = key.partition(" ")
    path = tmp_path / resource[-1]
    path.write_text(text.replace(key, f"{name} {'=' if '=' in key else ':'} {HUGE}", 1))
    load = {"rover": load_rover, "terrain": load_terrain, "scenario": load_scenario}
    load["bank"] = load_bank
    with pytest.raises(RoverToolsError, match=f"{path.name}|{name.strip(chr(34))}"):
        load[loader](path)


def test_a_400_digit_integer_in_a_density_profile_is_a_typed_error(tmp_path):
    from alps_app.depth.loading import read_depth_model_toml
    from alps_app.errors import ALPSError

    path = tmp_path / "profile.toml"
    for text in (
        f'model = "constant"\npermittivity = {HUGE}\n',
        f'model = "herron-langway"\nsurface_density_kg_m3 = {HUGE}\ntemperature_K = 244.0\n'
        "accumulation_m_we_per_yr = 0.25\n",
    ):
        path.write_text(text)
        with pytest.raises(ALPSError, match=str(path.name)):
            read_depth_model_toml(path)


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("mass_kg = 90.0", "inf"),
        ("mass_kg = 90.0", "nan"),
        ("n_wheels = 4", "0"),
        ("rated_voltage_V = 48.0", "0"),
    ],
)
def test_a_rover_file_without_a_physical_mass_or_wheel_count_is_refused(tmp_path, key, value):
    # mass_kg = inf reached the simulation (an IndexError deep in the wheel model),
    # n_wheels = 0 was simulated without complaint and rated_voltage_V = 0 ended in a
    # ZeroDivisionError
    from alps_app.resources import resource_path
    from rover_tools.errors import ParameterError
    from rover_tools.wheel_design.rovers import load_rover

    text = resource_path("rovers", "frostyboy.toml").read_text()
    assert key in text
    name = key.partition(" ")[0]
    path = tmp_path / "rover.toml"
    path.write_text(text.replace(key, f"{name} = {value}", 1))
    with pytest.raises(ParameterError, match=f"rover.toml.*{name}"):
        load_rover(path)
