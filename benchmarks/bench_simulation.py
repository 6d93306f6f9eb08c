"""Speed of the truth model: one 30 s run at 100 Hz through the force tables.

Prints the wall time of a run on the tables, its ratio to real time, and the ratio to the
direct-solver path measured in the same process (the direct path is timed over a shorter run
and scaled per step, since it is two to three orders of magnitude slower).

Run: ``python benchmarks/bench_simulation.py``.
"""

from __future__ import annotations

import time

from rover_tools.simulation import direct_model, load_scenario, simulate

SIMULATED_S = 30.0
DIRECT_S = 0.3


def wall_time(function) -> float:
    start = time.perf_counter()
    function()
    return time.perf_counter() - start


def main() -> None:
    scenario = load_scenario("fig6_12").replace(duration_s=SIMULATED_S)
    simulate(scenario.replace(duration_s=0.5))
    table_s = min(wall_time(lambda: simulate(scenario)) for _ in range(3))
    short = scenario.replace(duration_s=DIRECT_S)
    model = direct_model(short)
    direct_s = wall_time(lambda: simulate(short, model=model))
    steps = SIMULATED_S / scenario.dt_s
    direct_per_step = direct_s / (DIRECT_S / scenario.dt_s)
    print(f"table path: {SIMULATED_S:.0f} s run at {1 / scenario.dt_s:.0f} Hz in {table_s:.2f} s")
    print(f"  ratio to real time: {SIMULATED_S / table_s:.1f}x (target >= 15x)")
    print(f"direct solver: {1e3 * direct_per_step:.1f} ms per step")
    print(f"  table path speed-up over the direct solver: {direct_per_step * steps / table_s:.0f}x")


if __name__ == "__main__":
    main()
