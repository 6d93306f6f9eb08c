"""No command writes onto one of its inputs, or replaces a recorded file without ``--force``.

One test per defect found by the adversarial review (an output equal to the input destroyed
it); each checks the exit code, the message and that the input's bytes are unchanged.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from alps_app.cli import main as alps_cli
from alps_app.io.hdf5 import write_radargram_h5
from alps_app.io.matlab import write_mat_radargram
from alps_app.io.radargram import Radargram
from alps_app.resources import resource_path, sample_data_path
from rover_tools.cli import main as rover_cli

LOG = sample_data_path("rover_logs", "immobilization_run.csv")
BANK = resource_path("idea", "frostyboy_bank.json")
SNOW = resource_path("snows", "simulation.toml")


def _radargram() -> Radargram:
    rng = np.random.default_rng(1)
    data = rng.normal(size=(120, 40)).astype(np.float32)
    data[60, :] += 8.0
    return Radargram(data, 0.5)


@pytest.fixture
def inputs(tmp_path) -> dict[str, Path]:
    h5, mat = tmp_path / "rg.h5", tmp_path / "rg.mat"
    write_radargram_h5(h5, _radargram())
    write_mat_radargram(mat, _radargram())
    files = {"h5": h5, "mat": mat}
    for key, source in (("log", LOG), ("bank", BANK), ("snow", SNOW)):
        files[key] = tmp_path / source.name
        shutil.copy(source, files[key])
    return files


def _refused(main, argv: list[str], protected: Path, capsys, *, word: str = "input") -> None:
    before = protected.read_bytes()
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert word in err and "Traceback" not in err
    assert protected.read_bytes() == before


@pytest.mark.parametrize("kind", ["h5", "mat"])
def test_trace_onto_its_own_radargram_is_refused(inputs, capsys, kind):
    path = str(inputs[kind])
    _refused(alps_cli, ["trace", path, "--seed", "5:60", "--out", path], inputs[kind], capsys)


def test_trace_onto_a_link_to_its_radargram_is_refused(inputs, tmp_path, capsys):
    link = tmp_path / "link.h5"
    link.symlink_to(inputs["h5"])
    argv = ["trace", str(inputs["h5"]), "--seed", "5:60", "--out", str(link), "--force"]
    _refused(alps_cli, argv, inputs["h5"], capsys)


def test_trace_does_not_replace_an_existing_session_without_force(inputs, tmp_path, capsys):
    session = tmp_path / "picks.h5"
    argv = ["trace", str(inputs["h5"]), "--seed", "5:60", "--out", str(session)]
    assert alps_cli(argv) == 0
    _refused(alps_cli, argv, session, capsys, word="--force")
    assert alps_cli([*argv, "--force"]) == 0


def test_export_onto_its_session_is_refused(inputs, tmp_path, capsys):
    session = tmp_path / "picks.h5"
    assert alps_cli(["trace", str(inputs["h5"]), "--seed", "5:60", "--out", str(session)]) == 0
    argv = ["export", str(session), "--out", str(session), "--force"]
    _refused(alps_cli, argv, session, capsys)


def test_propagate_does_not_replace_an_existing_session_without_force(inputs, tmp_path, capsys):
    session = tmp_path / "first.h5"
    assert alps_cli(["trace", str(inputs["h5"]), "--seed", "5:60", "--out", str(session)]) == 0
    out_dir = tmp_path / "out"
    argv = ["propagate", str(session), str(inputs["mat"]), "--out-dir", str(out_dir)]
    assert alps_cli(argv) == 0
    _refused(alps_cli, argv, out_dir / "rg_layers.h5", capsys, word="--force")


def test_convert_onto_its_input_is_refused(inputs, capsys):
    path = str(inputs["mat"])
    _refused(alps_cli, ["convert", path, path], inputs["mat"], capsys)


@pytest.mark.parametrize("option", ["--csv", "--json"])
def test_idea_replay_onto_its_log_is_refused(inputs, capsys, option):
    log = str(inputs["log"])
    _refused(rover_cli, ["idea", "replay", log, option, log], inputs["log"], capsys)


def test_idea_replay_onto_its_bank_is_refused(inputs, capsys):
    argv = ["idea", "replay", str(inputs["log"]), "--bank", str(inputs["bank"])]
    _refused(rover_cli, [*argv, "--json", str(inputs["bank"])], inputs["bank"], capsys)


def test_idea_identify_onto_its_log_is_refused(inputs, capsys):
    log = str(inputs["log"])
    argv = ["idea", "identify", log, "--segments", "nominal:40:start", "--out", log, "--force"]
    _refused(rover_cli, argv, inputs["log"], capsys)


def test_idea_identify_does_not_replace_a_bank_without_force(inputs, capsys):
    argv = ["idea", "identify", str(inputs["log"]), "--segments"]
    argv += ["nominal:40:start,immobilization:start:stop", "--out", str(inputs["bank"])]
    _refused(rover_cli, argv, inputs["bank"], capsys, word="--force")


def test_sweep_onto_its_snow_file_is_refused(inputs, capsys):
    snow = str(inputs["snow"])
    argv = ["sweep", "--width", "0.2", "--radius", "0.3", "--mass", "80", "--snow", snow]
    _refused(rover_cli, [*argv, "--out", snow], inputs["snow"], capsys)


def test_simulate_does_not_replace_a_recorded_log_without_force(inputs, capsys):
    argv = ["simulate", "commanded_stop", "--out", str(inputs["log"])]
    _refused(rover_cli, argv, inputs["log"], capsys, word="--force")


def test_simulate_with_an_unknown_plot_format_fails_before_writing_the_log(tmp_path, capsys):
    out = tmp_path / "run.h5"
    argv = ["simulate", "commanded_stop", "--out", str(out), "--plot", str(tmp_path / "x.xyz")]
    assert rover_cli(argv) == 1
    assert "figure format" in capsys.readouterr().err
    assert not out.exists()


def test_montecarlo_into_an_unwritable_place_fails_before_any_run(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    argv = ["montecarlo", "fig6_13", "--runs", "2", "--workers", "1"]
    assert rover_cli([*argv, "--out", str(blocker / "summary.csv")]) == 1
    assert "cannot write" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv",
    [
        ["montecarlo", "fig6_13", "--runs", "1", "--workers", "1000"],
        ["montecarlo", "fig6_13", "--runs", "1", "--scheduler", "garbage"],
        ["montecarlo", "fig6_13", "--runs", "1", "--seed", "-1"],
        ["simulate", "fig6_13", "--seed", "-1"],
    ],
)
def test_rover_arguments_out_of_range_are_refused_before_any_work(tmp_path, capsys, argv):
    with pytest.raises(SystemExit) as stop:
        rover_cli([*argv, "--out", str(tmp_path / "x.csv")])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert "must be in" in err or "scheduler address is" in err
    assert list(tmp_path.iterdir()) == []
