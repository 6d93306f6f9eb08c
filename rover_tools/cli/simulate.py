"""``rover-tools simulate`` and ``rover-tools montecarlo``: the truth-model simulator."""

from __future__ import annotations

import argparse
import sys

from alps_app.interrupts import INTERRUPTED_EXIT
from alps_app.output_paths import same_file
from alps_app.progress import Task
from rover_tools.cli.arguments import (
    MAX_RUNS,
    add_force_argument,
    bounded_int,
    check_outputs,
    check_plot,
    scheduler_address,
    worker_count,
)
from rover_tools.errors import ParameterError

SEED = bounded_int(0, 2**63 - 1)
"""argparse type of a random seed."""


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``simulate`` and ``montecarlo`` sub-commands."""
    sim = subparsers.add_parser(
        "simulate",
        help="simulate one run of a scenario",
        description="Simulate one run of a truth-model scenario (a TOML file or preset name) "
        "and save it as a rover log at the scenario's output rate.",
    )
    sim.add_argument("scenario", help="scenario TOML file or preset name (e.g. fig6_12)")
    sim.add_argument(
        "--seed", type=SEED, default=None, help="random seed >= 0 (default: the scenario's)"
    )
    sim.add_argument("--out", required=True, help="rover log to write (.h5 or .csv)")
    sim.add_argument("--csv", default=None, help="also write the log as CSV")
    sim.add_argument("--plot", default=None, help="also write a PNG of the main time series")
    add_force_argument(sim, "rover log")
    sim.set_defaults(func=run_simulate)

    mc = subparsers.add_parser(
        "montecarlo",
        help="simulate many random terrains in parallel",
        description="Run N simulations of a scenario with independent random terrains on Dask "
        "(a local cluster by default) or a process pool, and write one summary row per run.",
    )
    mc.add_argument("scenario", help="scenario TOML file or preset name (e.g. fig6_13)")
    mc.add_argument("--runs", type=bounded_int(1, MAX_RUNS), required=True, help="number of runs")
    mc.add_argument("--seed", type=SEED, default=0, help="base seed >= 0 (default 0)")
    where = mc.add_mutually_exclusive_group()
    where.add_argument(
        "--workers", type=worker_count, default=None, help="local worker processes (1 to CPUs)"
    )
    where.add_argument(
        "--scheduler",
        type=scheduler_address,
        default=None,
        help="address of a dask.distributed scheduler (HOST:PORT)",
    )
    mc.add_argument("--out", required=True, help="summary CSV to write")
    mc.set_defaults(func=run_monte_carlo)


def run_simulate(args: argparse.Namespace) -> int:
    from rover_tools.logio import check_log_suffix, write_log
    from rover_tools.simulation.engine import simulate
    from rover_tools.simulation.plotting import plot_result
    from rover_tools.simulation.scenario import load_scenario

    check_plot("--plot", args.plot)
    for option, path in (("--out", args.out), ("--csv", args.csv)):
        if path is not None:
            check_log_suffix(option, path)
    outputs = [("--out", args.out), ("--csv", args.csv), ("--plot", args.plot)]
    recorded = {"--out": "rover log", "--csv": "rover log"}
    check_outputs(outputs, [args.scenario], recorded=recorded, force=args.force)
    if args.csv is not None and same_file(args.csv, args.out):
        raise ParameterError("--csv and --out name the same file")
    scenario = load_scenario(args.scenario)
    result = simulate(scenario, seed=args.seed, task=_progress_line()).at_rate(
        scenario.output_rate_Hz
    )
    print(file=sys.stderr)
    log = result.to_rover_log()
    written = [write_log(args.out, log)]
    if args.csv:
        written.append(write_log(args.csv, log))
    if args.plot:
        written.append(plot_result(result, args.plot, title=scenario.description))
    print(f"{scenario.name}: {result.outcome()}; wrote {', '.join(str(p) for p in written)}")
    return 0


def _progress_line() -> Task:
    """A task that shows its progress on one line of standard error."""
    return Task(
        lambda fraction, message: print(
            f"\r{message} {fraction:4.0%}", end="", file=sys.stderr, flush=True
        )
    )


def run_monte_carlo(args: argparse.Namespace) -> int:
    """Run the Monte Carlo; on Ctrl-C write the runs that finished and exit with code 130."""
    from rover_tools.simulation.montecarlo import (
        MonteCarloInterrupted,
        run_montecarlo,
        write_summary_csv,
    )
    from rover_tools.simulation.scenario import load_scenario

    check_outputs([("--out", args.out)], [args.scenario])
    scenario = load_scenario(args.scenario)

    task = _progress_line()

    try:
        summaries = run_montecarlo(
            scenario,
            args.runs,
            seed=args.seed,
            workers=args.workers,
            scheduler=args.scheduler,
            task=task,
        )
    except MonteCarloInterrupted as stop:
        print(file=sys.stderr)
        if stop.summaries:
            write_summary_csv(args.out, stop.summaries)
        kept = f"wrote the {len(stop.summaries)} finished run(s) to {args.out}"
        print(f"{scenario.name}: {stop}; {kept if stop.summaries else 'nothing written'}")
        return INTERRUPTED_EXIT
    print(file=sys.stderr)
    write_summary_csv(args.out, summaries)
    stuck = sum(s.immobilized for s in summaries)
    halted = sum(s.stopped_on_command for s in summaries)
    print(
        f"{scenario.name}: {stuck} of {len(summaries)} runs immobilized, {halted} stopped on "
        f"command; wrote {args.out}"
    )
    return 0
