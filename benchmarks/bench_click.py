"""Time of one click (:class:`~alps_app.picking.commands.AddLayer`, ``global``) on a file that
already holds layers: traced with them as its stack against traced alone (the click before).

Usage::

    python benchmarks/bench_click.py [--traces 20000] [--repeat 3]

On :func:`alps_app.synthetic.synthetic_close_firn` (1024 samples, seed 0), every layer but the
middle one is traced first (each alone, :func:`~alps_app.picking.tracer.trace_layers`); then
the middle one is added by one click at its visible seed. Prints the best time of
``--repeat`` clicks.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from alps_app.picking.tracer import (
    PreparedRadargram,
    trace_layer,
    trace_layer_in_stack,
    trace_layers,
)
from alps_app.synthetic import synthetic_close_firn


def best_ms(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--traces", type=int, default=20000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    rg, truth = synthetic_close_firn(1024, args.traces, seed=0)
    prep = PreparedRadargram(rg.data)
    seeds = [truth.visible_seed(k, rg.n_traces // 2) for k in range(truth.n_layers)]
    new = truth.n_layers // 2
    others = [s for k, s in enumerate(seeds) if k != new]
    stack = trace_layers(prep, others, joint=False)
    picks = np.array([r.picks for r in stack])
    confidence = np.array([r.confidence for r in stack])
    seed_traces = [t for t, _ in others]
    trace_layer(prep, *seeds[new])  # compile
    alone = best_ms(lambda: trace_layer(prep, *seeds[new]), args.repeat)
    joint = best_ms(
        lambda: trace_layer_in_stack(prep, *seeds[new], picks, confidence, seed_traces),
        args.repeat,
    )
    print(f"{rg.n_traces} traces, {len(others)} layers picked: one click alone {alone:.0f} ms, "
          f"with the stack {joint:.0f} ms ({joint / alone:.1f} x)")  # fmt: skip


if __name__ == "__main__":
    main()
