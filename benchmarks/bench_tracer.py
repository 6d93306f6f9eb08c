"""Speed of the layer tracer: traces per second per layer, and ratios measured in the same run.

Usage::

    python benchmarks/bench_tracer.py [--oracle PATH] [--traces 30000] [--samples 2048]

The oracle (the numpy reference implementation of the original tracer) is looked for at
``--oracle``, else at ``$ALPS_REFERENCE_TRACER``, else at
``../shared/tools/alps_reference_tracer.py`` next to the repository; its line is skipped when it
is absent. The plain-Python baseline is a straightforward scalar loop of the same forward pass.
Timings are the best of a few repeats (numba compilation excluded). ``global`` is timed seeded at
the first trace (one segment: its second pass runs in a thread beside the first; with the CPU
time of each pass's thread, its ratio the alps wall time over it), seeded mid-file (two
segments, four threads) and in one thread.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from alps_app.picking.tracer import PreparedRadargram, trace_layer, trace_layers

N, H, P = 200, 20, 4


def layered_radargram(n_samples: int, n_traces: int, n_layers: int = 30) -> np.ndarray:
    """Undulating Gaussian-pulse layers plus noise, float32 ``[sample, trace]``."""
    rng = np.random.default_rng(0)
    rows = np.arange(n_samples, dtype=np.float32)[:, None]
    t = np.arange(n_traces)[None, :]
    data = 0.05 * rng.standard_normal((n_samples, n_traces)).astype(np.float32)
    for centre in np.linspace(0.15, 0.85, n_layers) * n_samples:
        path = centre + 8 * np.sin(2 * np.pi * t / rng.uniform(500, 3000) + rng.uniform(0, 6))
        data += rng.uniform(0.3, 1) * np.exp(-(((rows - path) / 3.0) ** 2)).astype(np.float32)
    return data


def best_time(fn, repeats: int = 3) -> float:
    """Shortest wall time (s) of ``repeats`` calls of ``fn``."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


@contextmanager
def one_thread():
    """The ``global`` tracer without its threads (both passes of every segment one after the
    other in the calling thread; the same picks)."""
    from alps_app.picking import viterbi

    saved = viterbi.PIPELINE_STEPS
    viterbi.PIPELINE_STEPS = sys.maxsize
    try:
        yield
    finally:
        viterbi.PIPELINE_STEPS = saved


@contextmanager
def pass_cpu_times():
    """CPU seconds of the thread of each pass of ``global`` (``{"first": [...], "second":
    [...]}``, one entry per segment and call): less sensitive to the load of a shared machine
    than wall time."""
    from alps_app.picking import viterbi

    saved = viterbi._first_pass, viterbi._second_pass
    times: dict[str, list[float]] = {"first": [], "second": []}

    def timed(name, fn):
        def run(*args, **kwargs):
            t0 = time.thread_time()
            try:
                return fn(*args, **kwargs)
            finally:
                times[name].append(time.thread_time() - t0)

        return run

    viterbi._first_pass, viterbi._second_pass = timed("first", saved[0]), timed("second", saved[1])
    try:
        yield times
    finally:
        viterbi._first_pass, viterbi._second_pass = saved


def python_forward(data: np.ndarray, seed_trace: int, seed_row: int, last: int) -> list[int]:
    """Plain-Python forward pass (inner windows only): the baseline of a scalar loop."""
    traces = [list(map(float, data[:, t])) for t in range(seed_trace, last + 1)]
    picks, strt, hn, hh, hp = [], seed_row + 1 - N // 2, N // 2, H // 2, P // 2
    for i, trace in enumerate(traces):
        ctr = strt + hn
        smooth = [sum(trace[r - 5 : r + 6]) / 11.0 for r in range(ctr - hp - 1, ctr + hp)]
        pk = ctr - hp + max(range(len(smooth)), key=smooth.__getitem__)
        picks.append(pk - 1)
        if i + 1 == len(traces):
            break
        nxt = traces[i + 1]
        costs = []
        for tau in range(-hh, hh + 1):
            acc = 0.0
            for k in range(strt - 1, strt - 1 + N):
                d = trace[k] - nxt[k + tau]
                acc += d * d
            costs.append(acc / N)
        strt = pk - hn + min(range(len(costs)), key=costs.__getitem__) - hh
    return picks


def load_oracle(path: str | None):
    candidates = [path, os.environ.get("ALPS_REFERENCE_TRACER")]
    candidates.append(
        str(Path(__file__).resolve().parents[2] / "shared" / "tools" / "alps_reference_tracer.py")
    )
    for candidate in candidates:
        if candidate and Path(candidate).is_file():
            spec = importlib.util.spec_from_file_location("alps_reference_tracer", candidate)
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            return module
    return None


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--oracle", help="path of alps_reference_tracer.py")
    ap.add_argument("--traces", type=int, default=30_000)
    ap.add_argument("--samples", type=int, default=2048)
    ap.add_argument("--layers", type=int, default=20)
    args = ap.parse_args(argv)

    data = layered_radargram(args.samples, args.traces)
    m = args.traces
    prep_s = best_time(lambda: PreparedRadargram(data), 1)
    prep = PreparedRadargram(data)
    seeds = [(0, int(r)) for r in np.linspace(0.2, 0.8, args.layers) * args.samples]
    trace_layer(prep, 0, seeds[0][1], N, H, P, mode="alps", stop=300)
    trace_layer(prep, 0, seeds[0][1], N, H, P, mode="global", stop=300)

    alps_s = best_time(lambda: trace_layer(prep, *seeds[0], N, H, P, mode="alps"))
    with pass_cpu_times() as cpu:
        global_s = best_time(lambda: trace_layer(prep, *seeds[0], N, H, P, mode="global"))
    # per call, the forward segment's pass (the backward one from trace 0 has no steps)
    first_cpu, second_cpu = (min(map(max, zip(v[::2], v[1::2]))) for v in cpu.values())
    mid = (m // 2, seeds[0][1])
    mid_s = best_time(lambda: trace_layer(prep, *mid, N, H, P, mode="global"))
    with one_thread():
        serial_s = best_time(lambda: trace_layer(prep, *seeds[0], N, H, P, mode="global"))
    many_1 = best_time(lambda: trace_layers(prep, seeds, N, H, P, mode="alps", workers=1))
    many_s = best_time(lambda: trace_layers(PreparedRadargram(data), seeds, N, H, P, mode="alps"))

    rows = [
        ("prepare radargram (s)", prep_s, ""),
        ("alps: traces/s per layer", m / alps_s, "1.0 (reference)"),
        ("global: traces/s per layer", m / global_s, f"{alps_s / global_s:.3f} of alps"),
        ("global: CPU of its first pass (s)", first_cpu, f"{alps_s / first_cpu:.3f} of alps"),
        ("global: CPU of its second pass (s)", second_cpu, f"{alps_s / second_cpu:.3f} of alps"),
        ("global, seed mid-file: traces/s", m / mid_s, f"{alps_s / mid_s:.3f} of alps"),
        ("global, one thread: traces/s", m / serial_s, f"{alps_s / serial_s:.3f} of alps"),
        (f"{args.layers} layers alps, 1 thread (s)", many_1, ""),
        (f"{args.layers} layers alps, all CPUs + prepare (s)", many_s, ""),
    ]
    n_py = 300
    py_s = best_time(lambda: python_forward(data, 0, seeds[0][1], n_py - 1), 1)
    ok = python_forward(data, 0, seeds[0][1], 99) == list(
        trace_layer(prep, *seeds[0], N, H, P, mode="alps", stop=99).picks[:100]
    )
    rows.append(
        ("plain Python loop: traces/s", n_py / py_s, f"alps is {m / alps_s / (n_py / py_s):.0f}x")
    )
    oracle = load_oracle(args.oracle)
    if oracle is not None:
        sub = data[:, :2000]
        oracle_s = best_time(lambda: oracle.trace_layer(sub, *seeds[0], N, H, P), 1)
        speed = sub.shape[1] / oracle_s
        rows.append(("numpy oracle: traces/s", speed, f"alps is {m / alps_s / speed:.0f}x"))

    print(
        f"radargram {args.samples} samples x {m} traces, N={N} H={H} P={P}, {os.cpu_count()} CPUs"
    )
    print(f"plain-Python picks equal to alps mode on 100 traces: {ok}")
    width = max(len(r[0]) for r in rows)
    for name, value, note in rows:
        print(f"{name:<{width}}  {value:>12,.3f}  {note}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
