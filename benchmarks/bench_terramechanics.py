"""Speed of the terramechanics solver (issue targets: one operating point < 2 ms; a 40 x 40
width-radius sweep for 3 masses and 2 snows < 10 s).

Run ``python benchmarks/bench_terramechanics.py``. Times are printed with their ratio to the
target and to baselines measured in the same run: one vectorised force evaluation (the unit of
work of the root finder) and a loop of scalar solves (what the vectorised sweep replaces).
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from rover_tools.terramechanics import Wheel, load_terrain, solve_wheel, wheel_forces
from rover_tools.wheel_design import STANDARD_GRAVITY, sweep

SNOWS = ("poorly-bonded-low-stiffness", "well-bonded-high-stiffness")
LOAD_N = 90.0 * STANDARD_GRAVITY / 4


def best_time(fn: Callable[[], object], repeat: int) -> float:
    """Best wall time of ``repeat`` calls, s."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    wheel = Wheel(0.265, 0.45)
    snows = [load_terrain(name) for name in SNOWS]
    kernel = best_time(lambda: wheel_forces(wheel, snows[0], 0.126, 0.25), 200)
    point = best_time(lambda: solve_wheel(wheel, snows[0], LOAD_N, 0.25), 200)
    print(f"force evaluation (baseline)  {1e3 * kernel:8.3f} ms")
    print(
        f"one operating point          {1e3 * point:8.3f} ms   target 2 ms: "
        f"{point / 2e-3:5.2f} x target, {point / kernel:5.1f} x baseline"
    )

    widths, radii, masses = np.linspace(0.1, 0.5, 40), np.linspace(0.2, 0.5, 40), [60, 75, 90]

    def full_sweep() -> None:
        for terrain in snows:
            sweep(terrain, widths, radii, masses, 0.25)

    elapsed = best_time(full_sweep, 2)
    n_points = 2 * 3 * widths.size * radii.size
    sample = [Wheel(r, b) for b, r in zip(widths[::4], radii[::4], strict=True)]
    loop = best_time(lambda: [solve_wheel(w, snows[0], LOAD_N, 0.25) for w in sample], 3)
    loop_estimate = loop / len(sample) * n_points
    print(
        f"40 x 40 x 3 masses x 2 snows {elapsed:8.3f} s    target 10 s: "
        f"{elapsed / 10.0:5.2f} x target, {loop_estimate / elapsed:5.1f} x faster than "
        f"{n_points} scalar solves ({loop_estimate:.2f} s)"
    )


if __name__ == "__main__":
    main()
