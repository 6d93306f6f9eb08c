"""Every file writer of the rover tools goes through the project's atomic writer.

A writer that opens its destination directly leaves a truncated file behind when it fails
half-way (full disk, a bad value in the last row); the atomic writer renames a complete
temporary file onto the destination instead. Each test below records the renames of
:func:`os.replace` and checks that the destination arrived through one, and that a writer failing
half-way leaves the old file untouched.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from rover_tools.idea import default_bank
from rover_tools.idea.plots import bank_figure, save_figure
from rover_tools.simulation import load_scenario, plot_result, simulate
from rover_tools.simulation.montecarlo import summarize, write_summary_csv
from rover_tools.terramechanics import Wheel, load_terrain, save_terrain
from rover_tools.wheel_design import (
    plot_slip_curves,
    plot_sweep,
    slip_curve,
    slip_curves_to_csv,
    sweep,
)


@pytest.fixture
def renames(monkeypatch):
    """Destinations of the :func:`os.replace` calls made during the test."""
    done = []
    real = os.replace

    def spy(src, dst, *args, **kwargs):
        real(src, dst, *args, **kwargs)
        done.append(os.fspath(dst))

    monkeypatch.setattr(os, "replace", spy)
    return done


@pytest.fixture(scope="module")
def terrain():
    return load_terrain("poorly-bonded-low-stiffness")


@pytest.fixture(scope="module")
def sweep_result(terrain):
    return sweep(terrain, [0.2, 0.4], [0.25, 0.3], [90.0], slip=0.2)


@pytest.fixture(scope="module")
def curves(terrain):
    return [slip_curve(Wheel(0.265, 0.45), terrain, 220.0, np.linspace(0.05, 0.5, 4))]


@pytest.fixture(scope="module")
def short_run():
    return simulate(load_scenario("fig6_10").replace(duration_s=0.5))


def _writers(terrain, sweep_result, curves, short_run):
    return {
        "sweep.csv": sweep_result.to_csv,
        "sweep.png": lambda p: plot_sweep(sweep_result, p),
        "curve.csv": lambda p: slip_curves_to_csv(curves, p),
        "curve.png": lambda p: plot_slip_curves(curves, p),
        "snow.toml": lambda p: save_terrain(terrain, p),
        "bank.png": lambda p: save_figure(bank_figure(default_bank()), p),
        "run.png": lambda p: plot_result(short_run, p),
        "summary.csv": lambda p: write_summary_csv(p, [summarize(short_run)]),
    }


@pytest.mark.parametrize(
    "name",
    [
        "sweep.csv",
        "sweep.png",
        "curve.csv",
        "curve.png",
        "snow.toml",
        "bank.png",
        "run.png",
        "summary.csv",
    ],
)
def test_writer_renames_a_complete_file_onto_its_destination(
    name, tmp_path, renames, terrain, sweep_result, curves, short_run
):
    path = tmp_path / name
    written = _writers(terrain, sweep_result, curves, short_run)[name](path)
    assert os.fspath(path) in renames
    assert written == path
    assert path.stat().st_size > 0
    assert [p.name for p in tmp_path.iterdir()] == [name]


def test_a_sweep_failing_half_way_keeps_the_old_csv(tmp_path, sweep_result):
    path = tmp_path / "sweep.csv"
    path.write_text("old\n", encoding="utf-8")

    class Unprintable:
        def __str__(self):
            raise RuntimeError("disk full")

    status = np.array(sweep_result.status, dtype=object)
    status.flat[-1] = Unprintable()
    broken = type(sweep_result)(**{**sweep_result.__dict__, "status": status})
    with pytest.raises(RuntimeError):
        broken.to_csv(path)
    assert path.read_text(encoding="utf-8") == "old\n"
