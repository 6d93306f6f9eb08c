"""Benchmark: load a 4096-sample x 10,000-trace DZT and run the default processing recipe.

Run with ``python benchmarks/bench_processing.py [--traces N] [--samples N]``. A synthetic
16-bit DZT (with its DZG) is generated in a temporary folder; the script prints the time of
each stage in seconds and its ratio to a baseline measured in the same run: reading the same
file's bytes into a numpy array with ``numpy.fromfile`` (no parsing, no GPS).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from alps_app.io import read_radargram
from alps_app.io.dzt import write_dzt
from alps_app.processing import STEPS, apply_recipe, load_recipe
from alps_app.synthetic import synthetic_firn


def timed(fn: Callable[[], Any], repeat: int = 1) -> tuple[float, Any]:
    """Best wall time (s) of ``repeat`` calls of ``fn`` and the last result."""
    best, result = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        best = min(best, time.perf_counter() - t0)
    return best, result


def make_dzt(folder: Path, n_samples: int, n_traces: int) -> Path:
    """Write a synthetic 16-bit DZT + DZG of the given size; return its path."""
    rg, _ = synthetic_firn(n_samples - 1, n_traces, seed=1)
    scale = 30000.0 / float(np.abs(rg.data).max())
    counts = rg.with_step("scale", np.rint(rg.data * scale), first_sample=1)
    path = folder / "bench.DZT"
    write_dzt(path, counts, bits=16)
    return path


def numpy_baseline(path: Path, n_samples: int) -> np.ndarray:
    """The file's samples as float32 ``[sample, trace]`` with numpy alone (1024-byte header)."""
    raw = np.fromfile(path, dtype="<u2", offset=1024)
    return raw.reshape(-1, n_samples).T.astype(np.float32)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=4096)
    parser.add_argument("--traces", type=int, default=10_000)
    args = parser.parse_args(argv)
    recipe = load_recipe("default")
    with tempfile.TemporaryDirectory() as tmp:
        path = make_dzt(Path(tmp), args.samples, args.traces)
        size_mb = path.stat().st_size / 1e6
        base, _ = timed(lambda: numpy_baseline(path, args.samples), repeat=3)
        t_read, rg = timed(lambda: read_radargram(path))
        t_proc, out = timed(lambda: apply_recipe(rg, recipe))
        stages = []
        current = rg
        for step in recipe.steps:
            t, current = timed(lambda s=step, c=current: STEPS[s.name](c, **s.params))
            stages.append((step.name, t))
    print(
        f"{args.samples} x {args.traces} DZT ({size_mb:.0f} MB) -> {out.n_samples} x {out.n_traces}"
    )
    print(f"{'stage':<28}{'seconds':>10}{'x numpy read':>14}")
    rows = [("numpy.fromfile baseline", base), ("read_radargram", t_read)]
    rows += [(f"  {name}", t) for name, t in stages]
    rows += [("default recipe", t_proc), ("read + default recipe", t_read + t_proc)]
    for name, t in rows:
        print(f"{name:<28}{t:>10.3f}{t / base:>14.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
