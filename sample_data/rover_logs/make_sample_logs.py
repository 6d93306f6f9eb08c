"""Generate the rover logs of this folder from truth-model runs (deterministic; run from anywhere).

Each log is a run of :mod:`rover_tools.simulation` (thesis chapter 6: the roll-compliant
FrostyBoy of thesis section 7.4.2 on the table 6.2 snow) from a shipped scenario of
``resources/scenarios`` with a fixed seed, decimated to the 10 Hz of the FrostyBoy logs and
written with :func:`rover_tools.logio.write_log`. Torques are in the units of the FrostyBoy logs
(2.079 Nm of wheel torque per ampere of motor current), speeds in rad/s and m/s, the simulated
channels (sinkage, loads, terrain under each wheel, ...) as listed in
:mod:`rover_tools.simulation.result`.

Runs written:

- ``nominal_run.csv``: 30 s straight in open loop at 37.5 % of 48 V on uniform nominal snow
  (scenario ``commanded_stop`` without its stop); no events.
- ``immobilization_run.csv``: scenario ``fig7_5`` as shipped (a closed-loop turn, 3.5 / 5.8
  rad/s from 4 s, on random walks of ``k`` and ``c``; 25 s, seed 21). Events: ``stop``, the
  first sample after 1 s below 0.02 m/s; ``start``, the last sample before ``stop`` at which the
  speed still rose (from there it falls to rest); ``detect_imm``, the first flag of the
  immobilization detector run in the loop.
- ``commanded_stop.h5``: scenario ``commanded_stop`` (the same straight run, the voltage
  command ramped to 0 over 2 s from 8 s); event ``command_stop``, the start of the ramp.

``python sample_data/rover_logs/make_sample_logs.py`` rewrites them identically.
"""

from __future__ import annotations

from pathlib import Path

from rover_tools.logio import write_log
from rover_tools.logs import RoverLog
from rover_tools.simulation import DriveCommand, SideCommand, load_scenario, simulate

LOG_RATE_HZ = 10.0


def simulated_log(scenario, seed: int) -> RoverLog:
    """The scenario run with ``seed``, at the log rate."""
    return simulate(scenario, seed=seed).at_rate(LOG_RATE_HZ).to_rover_log()


def nominal_run() -> RoverLog:
    base = load_scenario("commanded_stop")
    scenario = base.replace(
        duration_s=30.0, command=DriveCommand("open-loop", (SideCommand(0.0, 0.375, 0.375),))
    )
    log = simulated_log(scenario, base.seed)
    log.source = "truth model: 30 s open loop at 37.5 % on uniform nominal snow"
    return log


def immobilization_run() -> RoverLog:
    scenario = load_scenario("fig7_5")
    log = simulated_log(scenario, scenario.seed)
    log.source = f"truth model: scenario fig7_5, {scenario.duration_s:.0f} s, seed {scenario.seed}"
    return log


def commanded_stop() -> RoverLog:
    scenario = load_scenario("commanded_stop")
    log = simulated_log(scenario, scenario.seed)
    ramp = scenario.command.schedule[-1].time_s
    log.events = {"command_stop": int(round(ramp * LOG_RATE_HZ))}
    log.source = "truth model: scenario commanded_stop (command ramped to 0 from 8 s)"
    return log


def main(folder: Path) -> None:
    """Write the three logs into ``folder``."""
    runs = {
        "nominal_run.csv": nominal_run,
        "immobilization_run.csv": immobilization_run,
        "commanded_stop.h5": commanded_stop,
    }
    for name, make in runs.items():
        write_log(folder / name, make())


if __name__ == "__main__":
    main(Path(__file__).resolve().parent)
