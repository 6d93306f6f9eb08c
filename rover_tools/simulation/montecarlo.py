"""Monte Carlo runs of a scenario over random terrains, in parallel, and their summary table.

Each run draws its own random walks and torque noise from a seed derived from the base seed
(:func:`run_seeds`), so a Monte Carlo is reproducible and its runs are independent. Runs go to
a :mod:`dask.distributed` cluster (a local one by default, or an existing scheduler) or, when
``distributed`` is not installed, to a :class:`concurrent.futures.ProcessPoolExecutor`.
"""

from __future__ import annotations

import contextlib
import csv
import dataclasses
import os
import signal
from collections.abc import Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from os import PathLike
from pathlib import Path

import numpy as np

from alps_app.atomic import atomic_write
from alps_app.interrupts import signal_handled
from alps_app.progress import Task, ensure_task
from rover_tools.errors import ParameterError, RoverToolsError
from rover_tools.simulation.engine import simulate
from rover_tools.simulation.result import SimulationResult
from rover_tools.simulation.scenario import Scenario

BACKENDS = ("auto", "dask", "processes")

WORKER_MALLOC_TRIM_BYTES = 128 * 1024 * 1024
"""glibc's ``MALLOC_TRIM_THRESHOLD_`` of the local Dask workers, bytes (dask's default: 64 kB)."""


@dataclass(frozen=True)
class RunSummary:
    """The outcome of one run.

    Attributes
    ----------
    run
        Index of the run in the Monte Carlo.
    seed
        Seed of the run's random generator.
    immobilized
        Whether the rover's speed fell below the scenario's stop speed while its wheels were
        driven (the ``stop`` event).
    stopped_on_command
        Whether it fell below the stop speed because the command asked for a stop (the
        ``commanded_stop`` event), without an immobilization before.
    stop_time_s, stop_distance_m
        Time and distance travelled at the immobilization (NaN otherwise), s and m.
    min_k_kPa_per_m, min_c_kPa
        Smallest stiffness and cohesion met under any wheel.
    detection_time_s, detection_distance_m
        First detection of the immobilization detector (NaN without detection).
    lead_time_s, lead_distance_m
        Time and distance from the detection to the stop (NaN unless both happened).
    """

    run: int
    seed: int
    immobilized: bool
    stopped_on_command: bool
    stop_time_s: float
    stop_distance_m: float
    min_k_kPa_per_m: float
    min_c_kPa: float
    detection_time_s: float
    detection_distance_m: float
    lead_time_s: float
    lead_distance_m: float


class MonteCarloInterrupted(RoverToolsError):
    """A Monte Carlo stopped by Ctrl-C (KeyboardInterrupt); it holds the runs that finished.

    Attributes
    ----------
    summaries
        The finished runs, in run order (not necessarily the first ones).
    runs
        Number of runs asked for.
    """

    def __init__(self, summaries: list[RunSummary], runs: int) -> None:
        self.summaries = summaries
        self.runs = runs
        super().__init__(f"interrupted after {len(summaries)} of {runs} runs")


def summarize(result: SimulationResult, run: int = 0, seed: int = 0) -> RunSummary:
    """Summary of one simulated run (uses the ``stop`` and ``detect_imm`` events)."""
    nan = float("nan")
    stop = result.events.get("stop")
    detect = result.events.get("detect_imm")
    stop_t = float(result.t[stop]) if stop is not None else nan
    stop_d = float(result.distance[stop]) if stop is not None else nan
    det_t = float(result.t[detect]) if detect is not None else nan
    det_d = float(result.distance[detect]) if detect is not None else nan
    return RunSummary(
        run=run,
        seed=seed,
        immobilized=stop is not None,
        stopped_on_command=stop is None and "commanded_stop" in result.events,
        stop_time_s=stop_t,
        stop_distance_m=stop_d,
        min_k_kPa_per_m=float(np.min(result.k_kPa_per_m)),
        min_c_kPa=float(np.min(result.c_kPa)),
        detection_time_s=det_t,
        detection_distance_m=det_d,
        lead_time_s=stop_t - det_t,
        lead_distance_m=stop_d - det_d,
    )


def run_seeds(seed: int, runs: int) -> list[int]:
    """Independent per-run seeds derived from one base seed (:class:`numpy.random.SeedSequence`)."""
    return [int(s.generate_state(1)[0]) for s in np.random.SeedSequence(seed).spawn(runs)]


def run_one(scenario: Scenario, run: int, seed: int) -> RunSummary:
    """Simulate and summarize one run (the unit of work sent to the workers)."""
    return summarize(simulate(scenario, seed=seed), run=run, seed=seed)


def _dask_available() -> bool:
    try:
        import distributed  # noqa: F401
    except ImportError:
        return False
    return True


def run_montecarlo(
    scenario: Scenario,
    runs: int,
    seed: int = 0,
    workers: int | None = None,
    scheduler: str | None = None,
    backend: str = "auto",
    task: Task | None = None,
) -> list[RunSummary]:
    """Run ``runs`` simulations of ``scenario`` with independent random terrains.

    Parameters
    ----------
    scenario
        The scenario (normally with random walks).
    runs
        Number of runs (>= 1).
    seed
        Base seed; run ``i`` uses ``run_seeds(seed, runs)[i]``.
    workers
        Number of worker processes (default: the number of CPUs).
    scheduler
        Address of a running ``dask.distributed`` scheduler; ``None`` starts a local cluster.
    backend
        ``"dask"``, ``"processes"`` (a process pool) or ``"auto"`` (dask when importable).
    task
        Progress (``"done of runs"`` as results come in) and cancellation
        (:class:`alps_app.progress.Task`): a cancelled Monte Carlo stops its workers and raises
        :class:`alps_app.progress.Cancelled`.

    Returns
    -------
    list of RunSummary
        In run order.

    Raises
    ------
    ParameterError
        For ``runs`` or ``workers`` below 1, an unknown backend, or a dask backend or
        scheduler address without ``dask.distributed`` installed.
    MonteCarloInterrupted
        On Ctrl-C; it carries the runs that had finished (the workers are stopped).
    """
    if runs < 1:
        raise ParameterError(f"runs must be >= 1, got {runs}")
    if backend not in BACKENDS:
        raise ParameterError(f"backend must be one of {BACKENDS}, got {backend!r}")
    if workers is not None and workers < 1:
        raise ParameterError(f"workers must be >= 1, got {workers}")
    if backend == "dask" and not _dask_available():
        raise ParameterError("the dask backend needs dask.distributed, which is not installed")
    use_dask = backend == "dask" or (backend == "auto" and _dask_available())
    if scheduler is not None and not use_dask:
        raise ParameterError("a scheduler address needs dask.distributed")
    seeds = run_seeds(seed, runs)
    task = ensure_task(task)
    n_workers = min(workers or os.cpu_count() or 1, runs)
    finished: dict[int, RunSummary] = {}
    try:
        with _interrupt_latch() as latch:
            if use_dask:
                _run_dask(scenario, seeds, n_workers, scheduler, task, finished, latch)
            else:
                _run_pool(scenario, seeds, n_workers, task, finished, latch)
    except KeyboardInterrupt:
        raise MonteCarloInterrupted([finished[i] for i in sorted(finished)], runs) from None
    return [finished[i] for i in range(runs)]


def _ignore_interrupts() -> None:
    """Initializer of pool workers: Ctrl-C reaches the whole process group, and only the
    parent stops the Monte Carlo (the workers are shut down by it, without a traceback each)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _workers_ignore_interrupts() -> contextlib.AbstractContextManager[None]:
    """Ignore SIGINT while worker processes are started, so that they inherit it ignored."""
    return signal_handled(signal.SIGINT, signal.SIG_IGN)


class _InterruptLatch:
    """Remembers a Ctrl-C once it arrived.

    The ``KeyboardInterrupt`` of SIGINT is raised wherever the main thread happens to be; where
    that is a finaliser or a library's clean-up, it is swallowed ("Exception ignored in ...")
    and the Monte Carlo would carry on to the last run. The latch raises it again when the
    next run comes in.
    """

    def __init__(self) -> None:
        self.interrupted = False

    def handle(self, signum: int, frame: object) -> None:
        self.interrupted = True
        raise KeyboardInterrupt

    def check(self) -> None:
        if self.interrupted:
            raise KeyboardInterrupt


@contextlib.contextmanager
def _interrupt_latch() -> Iterator[_InterruptLatch]:
    """Catch SIGINT with an :class:`_InterruptLatch` while the runs are collected (main thread
    only: elsewhere no signal arrives, and cancellation goes through the task)."""
    latch = _InterruptLatch()
    with signal_handled(signal.SIGINT, latch.handle):
        yield latch


def _collected(
    summary: RunSummary,
    finished: dict[int, RunSummary],
    total: int,
    task: Task,
    latch: _InterruptLatch,
) -> None:
    """Keep one finished run and report it; raise if the Monte Carlo was cancelled or
    interrupted."""
    finished[summary.run] = summary
    latch.check()
    task.progress(len(finished) / total, f"{len(finished)} of {total} runs")
    task.check("Monte Carlo")


def _run_pool(
    scenario: Scenario,
    seeds: Sequence[int],
    n_workers: int,
    task: Task,
    finished: dict[int, RunSummary],
    latch: _InterruptLatch,
) -> None:
    pool = ProcessPoolExecutor(max_workers=n_workers, initializer=_ignore_interrupts)
    try:
        futures = [pool.submit(run_one, scenario, i, s) for i, s in enumerate(seeds)]
        for future in as_completed(futures):
            _collected(future.result(), finished, len(seeds), task, latch)
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _quiet_cancelled_tasks() -> None:
    """Run on each local Dask worker: a run cancelled when the Monte Carlo is interrupted is not
    worth a warning line (the command already says what it kept)."""
    import logging

    logging.getLogger("distributed.worker.state_machine").setLevel(logging.ERROR)


def _run_dask(
    scenario: Scenario,
    seeds: Sequence[int],
    n_workers: int,
    scheduler: str | None,
    task: Task,
    finished: dict[int, RunSummary],
    latch: _InterruptLatch,
) -> None:
    import dask
    from distributed import Client, LocalCluster
    from distributed import as_completed as dask_completed

    cluster = None
    if scheduler is None:
        # dask asks glibc to return freed memory above 64 kB to the system at once; the
        # integrator's many short-lived arrays then cost page faults (about 8 % of a run).
        trim = {
            "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": WORKER_MALLOC_TRIM_BYTES
        }
        with _workers_ignore_interrupts(), dask.config.set(trim):
            cluster = LocalCluster(
                n_workers=n_workers, threads_per_worker=1, processes=True, dashboard_address=None
            )
    client = Client(cluster if cluster is not None else scheduler)
    try:
        if cluster is not None:
            client.run(_quiet_cancelled_tasks)
        scattered = client.scatter(scenario, broadcast=True)
        futures = [client.submit(run_one, scattered, i, s, pure=False) for i, s in enumerate(seeds)]
        for future in dask_completed(futures):
            _collected(future.result(), finished, len(seeds), task, latch)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


SUMMARY_COLUMNS = tuple(f.name for f in dataclasses.fields(RunSummary))
"""Columns of the summary CSV, in order."""


def write_summary_csv(path: str | PathLike[str], summaries: Sequence[RunSummary]) -> Path:
    """Write one row per run (:data:`SUMMARY_COLUMNS`; the booleans as 0/1)."""

    def write(tmp: Path) -> None:
        with tmp.open("w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            writer.writerow(SUMMARY_COLUMNS)
            for s in summaries:
                row = dataclasses.astuple(s)
                writer.writerow(int(v) if isinstance(v, bool) else v for v in row)

    return atomic_write(path, write)
