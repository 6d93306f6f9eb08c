"""``alps-cli process``: recipe applied, HDF5 written with its history, errors typed."""

from __future__ import annotations

import argparse

import numpy as np
import pytest

from alps_app.cli import process
from alps_app.errors import ALPSError
from alps_app.io import read_radargram
from alps_app.io.dzt import write_dzt
from alps_app.processing import apply_recipe, load_recipe
from alps_app.synthetic import synthetic_radargram


def run_process(*argv: str) -> int:
    parser = argparse.ArgumentParser()
    process.register(parser.add_subparsers(dest="command").add_parser("process"))
    args = parser.parse_args(["process", *argv])
    return args.func(args)


@pytest.fixture(scope="module")
def dzt(tmp_path_factory):
    rg, _ = synthetic_radargram(512, 800, seed=21, layers=4, pairs=1)
    scaled = rg.with_step("scale", np.rint(rg.data * 3000.0))
    path = tmp_path_factory.mktemp("cli") / "line.DZT"
    write_dzt(path, scaled)
    return path


def test_process_writes_the_recipe_output_with_history(dzt, tmp_path, capsys):
    out = tmp_path / "out.h5"
    assert run_process(str(dzt), "--recipe", "default", "--out", str(out)) == 0
    got = read_radargram(out)
    expected = apply_recipe(read_radargram(dzt), load_recipe("default"))
    np.testing.assert_allclose(got.data, expected.data, rtol=1e-6)
    assert [s.name for s in got.history] == [s.name for s in load_recipe("default").steps]
    err = capsys.readouterr().err
    assert "[1/7] distance_normalise" in err and "[7/7] stack" in err


def test_process_with_a_recipe_file(dzt, tmp_path):
    recipe = tmp_path / "mine.json"
    recipe.write_text('{"step": [{"name": "dewow", "window_ns": 4.0}]}')
    out = tmp_path / "out.h5"
    assert run_process(str(dzt), "--recipe", str(recipe), "--out", str(out)) == 0
    assert read_radargram(out).history[-1].params == {"window_ns": 4.0}


@pytest.mark.parametrize(
    "argv",
    [
        ("{dzt}", "--recipe", "no-such-recipe", "--out", "{out}"),
        ("{missing}", "--recipe", "default", "--out", "{out}"),
    ],
)
def test_bad_input_raises_a_typed_error(dzt, tmp_path, argv):
    names = {"dzt": dzt, "out": tmp_path / "o.h5", "missing": tmp_path / "missing.DZT"}
    with pytest.raises(ALPSError):
        run_process(*(a.format(**names) for a in argv))
    assert not (tmp_path / "o.h5").exists()


@pytest.mark.parametrize("name", ["o.mat", "o.DZT", "o"])
def test_an_output_that_is_not_hdf5_is_refused_before_processing(dzt, tmp_path, name):
    out = tmp_path / name
    with pytest.raises(ALPSError, match="--out"):
        run_process(str(dzt), "--recipe", "none", "--out", str(out))
    assert not out.exists()
