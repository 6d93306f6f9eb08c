"""Parallel speed-up of a truth-model Monte Carlo on this machine's cores.

Runs ``--runs`` random-walk terrains of a scenario (``fig6_13`` by default) with
:func:`rover_tools.simulation.run_montecarlo` on ``--workers`` processes, and as the baseline the
first ``--baseline-runs`` of the same runs one after another in this process. Prints the time
per run of both, their ratio (the parallel speed-up, ideally the number of workers), and the
mean busy fraction of every CPU sampled while the parallel runs went (psutil, a dependency of
``dask.distributed``).

Run: ``python benchmarks/bench_montecarlo.py --runs 200 --workers 2``.
"""

from __future__ import annotations

import argparse
import os
import threading
import time

import psutil

from rover_tools.simulation import load_scenario, run_montecarlo
from rover_tools.simulation.montecarlo import run_one, run_seeds


class CpuSampler:
    """Samples the busy percentage of every CPU in a background thread."""

    def __init__(self, interval_s: float = 0.5) -> None:
        self.interval_s = interval_s
        self.samples: list[list[float]] = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        psutil.cpu_percent(percpu=True)
        while not self._stop.wait(self.interval_s):
            self.samples.append(psutil.cpu_percent(percpu=True))

    def __enter__(self) -> CpuSampler:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()

    def mean_per_cpu(self) -> list[float]:
        """Mean busy percentage of each CPU over the samples."""
        if not self.samples:
            return []
        return [sum(column) / len(self.samples) for column in zip(*self.samples)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="fig6_13")
    parser.add_argument("--runs", type=int, default=40)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--baseline-runs", type=int, default=10)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--backend", default="auto", choices=("auto", "dask", "processes"))
    args = parser.parse_args()

    scenario = load_scenario(args.scenario)
    seeds = run_seeds(args.seed, args.runs)
    run_one(scenario.replace(duration_s=0.5), 0, seeds[0])
    start = time.perf_counter()
    for i, s in enumerate(seeds[: args.baseline_runs]):
        run_one(scenario, i, s)
    serial_per_run = (time.perf_counter() - start) / args.baseline_runs

    start = time.perf_counter()
    with CpuSampler() as sampler:
        summaries = run_montecarlo(
            scenario, args.runs, seed=args.seed, workers=args.workers, backend=args.backend
        )
    parallel_s = time.perf_counter() - start
    parallel_per_run = parallel_s / args.runs
    busy = ", ".join(f"{p:.0f} %" for p in sampler.mean_per_cpu())
    stopped = sum(s.immobilized for s in summaries)

    print(f"{args.scenario}: {args.runs} runs on {args.workers} workers ({args.backend})")
    print(f"  baseline, one after another in this process: {serial_per_run:.2f} s per run")
    print(f"  parallel: {parallel_s:.1f} s in all, {parallel_per_run:.2f} s per run")
    print(f"  speed-up over the baseline: {serial_per_run / parallel_per_run:.2f}x")
    print(f"  mean busy fraction per CPU while parallel: {busy}")
    print(f"  immobilized in {stopped} of {args.runs} runs")


if __name__ == "__main__":
    main()
