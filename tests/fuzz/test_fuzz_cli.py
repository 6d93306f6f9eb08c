"""The command-line verbs with absurd arguments: exit 0, 1 or 2 with a message, never a
traceback, a hang, a crash or a changed input."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.fuzz.harness import FUZZ, files
from tests.fuzz.samples import NASTY_NUMBERS, replace_numbers, seeds

VALUE = st.one_of(
    st.sampled_from(NASTY_NUMBERS),
    st.integers(-(10**6), 10**6).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
)


def _cli(worker, prog: str, argv: list[str], *names: str) -> None:
    data = seeds()
    worker.run(
        {"kind": "cli", "prog": prog, "argv": argv, "files": files(**{n: data[n] for n in names})}
    )


@FUZZ
@given(
    n=VALUE,
    h=VALUE,
    p=VALUE,
    trace=VALUE,
    row=VALUE,
    out=st.sampled_from(["o.csv", "o.h5", "rg.DZT", "o.kml", "o.txt"]),
)
def test_alps_cli_trace(worker, n, h, p, trace, row, out):
    argv = [
        "trace",
        "rg.DZT",
        "--seed",
        f"{trace}:{row}",
        "--N",
        n,
        "--H",
        h,
        "--P",
        p,
        "--out",
        out,
    ]
    _cli(worker, "alps-cli", argv, "rg.DZT", "rg.DZG")


@FUZZ
@given(
    verb=st.sampled_from(["info", "convert", "process", "export"]),
    target=st.sampled_from(["rg.DZT", "rg.mat", "rg.h5", "session.h5", "missing.h5", "rg.DZG"]),
    out=st.sampled_from(["rg.DZT", "rg.mat", "x.h5", "x.DZT", "x.mat", "x.csv", "-"]),
    channel=VALUE,
)
def test_alps_cli_file_verbs(worker, verb, target, out, channel):
    argv = {
        "info": ["info", target, "--json"],
        "convert": ["convert", target, out, "--channel", channel],
        "process": ["process", target, "--recipe", "recipe.toml", "--out", out],
        "export": ["export", target, "--out", out],
    }[verb]
    _cli(
        worker, "alps-cli", argv, "rg.DZT", "rg.DZG", "rg.mat", "rg.h5", "session.h5", "recipe.toml"
    )


@FUZZ
@given(mass=VALUE, radius=VALUE, width=VALUE, slip=VALUE, wheels=VALUE)
def test_rover_tools_wheel(worker, mass, radius, width, slip, wheels):
    argv = ["wheel", "--mass", mass, "--wheels", wheels, "--radius", radius, "--width", width]
    _cli(
        worker,
        "rover-tools",
        [*argv, "--snow", "terrain.toml", "--slip", slip, "--json"],
        "terrain.toml",
    )


@FUZZ
@given(width=VALUE, radius=VALUE, count=VALUE, slip=VALUE)
def test_rover_tools_sweep_and_slip_curve(worker, width, radius, count, slip):
    argv = ["sweep", "--width", f"0.1:{width}:3", "--radius", f"{radius},0.3", "--mass", "80"]
    _cli(
        worker,
        "rover-tools",
        [*argv, "--snow", "terrain.toml", "--slip", slip, "--out", "s.csv"],
        "terrain.toml",
    )
    argv = ["slip-curve", "--snow", "terrain.toml", "--slips", f"0:{slip}:{count}"]
    _cli(worker, "rover-tools", argv, "terrain.toml")


@FUZZ
@given(
    threshold=VALUE,
    gate=VALUE,
    arm=VALUE,
    average=VALUE,
    out=st.sampled_from(["r.json", "log.csv", "bank.json", "-"]),
)
def test_rover_tools_idea_replay(worker, threshold, gate, arm, average, out):
    argv = ["idea", "replay", "log.csv", "--bank", "bank.json", "--threshold", threshold]
    argv += ["--gate-speed", gate, "--arm-speed", arm, "--average", average, "--json", out]
    _cli(worker, "rover-tools", argv, "log.csv", "bank.json")


@FUZZ
@given(seed=VALUE, runs=VALUE, workers=VALUE)
def test_rover_tools_simulation_arguments(worker, seed, runs, workers):
    # the outputs are refused (the scenario file, an existing log): only the argument
    # checks run, never a whole simulation
    _cli(
        worker,
        "rover-tools",
        ["simulate", "scenario.toml", "--seed", seed, "--out", "log.csv"],
        "scenario.toml",
        "log.csv",
    )
    argv = ["montecarlo", "scenario.toml", "--runs", runs, "--workers", workers, "--seed", seed]
    _cli(worker, "rover-tools", [*argv, "--out", "scenario.toml"], "scenario.toml")


@settings(FUZZ, max_examples=10)
@given(
    numbers=st.lists(st.tuples(st.integers(0, 4000), st.integers(0, 50)), max_size=6),
    bounds=st.lists(st.one_of(st.integers(-5, 90).map(str), VALUE), min_size=4, max_size=4),
    refine=st.sampled_from([[], ["--no-refine"], ["--unconstrained"]]),
)
def test_rover_tools_idea_identify(worker, numbers, bounds, refine):
    a, b, c, d = bounds
    log = replace_numbers(seeds()["log.csv"], numbers)
    argv = ["idea", "identify", "log.csv", "--segments", f"nominal:{a}:{b},immobilization:{c}:{d}"]
    worker.run(
        {
            "kind": "cli",
            "prog": "rover-tools",
            "argv": [*argv, "--out", "identified.json", *refine],
            "files": files(**{"log.csv": log}),
        }
    )
