"""Generate the synthetic rover logs of this folder (deterministic; run from anywhere).

Synthetic first-order wheel-rover model, sampled at 10 Hz (dt = 0.1 s):

- every wheel's speed follows its command with a first-order lag,
  ``omega[s] = omega[s-1] + 0.3 (omega_cmd[s] - omega[s-1])`` [rad/s];
- the wheel torque [Nm] is a rolling-resistance torque per wheel (22-30 Nm) that, on
  immobilizing terrain, rises linearly to 80 Nm over 3 s as the wheels dig in;
- the ground speed [m/s] is a first-order response to the wheels' torque and speed,
  ``v[s] = phi v[s-1] + mean_w(gamma_T T_w[s] + gamma_w omega_w[s])`` with
  ``phi = 0.55, gamma = (0.0024 m/s/Nm, 0.10 m/s/(rad/s))`` on firm snow (a steady 1.5 m/s at
  6 rad/s) and ``phi = 0.99, gamma = (-0.002, 0.012)`` on immobilizing snow, never negative;
- slip ``1 - v / (r omega)`` with wheel radius ``r = 0.26 m`` (0 when the wheel does not turn),
  distance the integral of ``v``;
- Gaussian measurement noise: 0.01 m/s on ``v``, 0.05 rad/s on wheel speeds, 1 Nm on torques.

Runs written (wheel speed command 6 rad/s after a 3 s ramp from rest):

- ``nominal_run.csv``: 30 s on firm snow;
- ``immobilization_run.csv``: immobilizing snow from 12 s; events ``start`` (the last sample
  before the speed declines) and ``stop`` (first sample at zero speed);
- ``commanded_stop.h5``: firm snow, the command ramps to 0 over 2 s from 15 s; event
  ``command_stop``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rover_tools.logio import write_log
from rover_tools.logs import RoverLog

DT = 0.1
WHEEL_RADIUS = 0.26
FIRM = (0.55, np.array([0.0024, 0.10]))
IMMOBILIZING = (0.99, np.array([-0.002, 0.012]))
ROLLING_TORQUE = np.array([26.0, 22.0, 30.0, 24.0])


def simulate(duration_s: float, immobilize_at_s: float | None, stop_at_s: float | None, seed: int):
    """One run of the synthetic model, as a log with measurement noise and its events."""
    rng = np.random.default_rng(seed)
    n = int(round(duration_s / DT))
    t = np.arange(n) * DT
    command = 6.0 * np.clip(t / 3.0, 0.0, 1.0)
    if stop_at_s is not None:
        command *= np.clip(1.0 - (t - stop_at_s) / 2.0, 0.0, 1.0)
    dig = np.zeros(n)
    if immobilize_at_s is not None:
        dig = np.clip((t - immobilize_at_s) / 3.0, 0.0, 1.0)
    omega = np.zeros((n, 4))
    torque = np.zeros((n, 4))
    v = np.zeros(n)
    for s in range(1, n):
        omega[s] = omega[s - 1] + 0.3 * (command[s] - omega[s - 1])
        moving = np.clip(command[s] / 6.0, 0.0, 1.0)
        torque[s] = moving * (ROLLING_TORQUE + dig[s] * (80.0 - ROLLING_TORQUE))
        phi, gamma = IMMOBILIZING if dig[s] > 0 else FIRM
        drive = (torque[s] * gamma[0] + omega[s] * gamma[1]).mean()
        v[s] = max(phi * v[s - 1] + drive, 0.0)
    rim = WHEEL_RADIUS * omega
    with np.errstate(divide="ignore", invalid="ignore"):
        slip = np.where(rim > 0.05, np.clip(1.0 - v[:, None] / rim, -1.0, 1.0), 0.0)
    events = {}
    if immobilize_at_s is not None:
        declining = np.flatnonzero((t[:-1] >= immobilize_at_s) & (np.diff(v) < 0))
        start = int(declining[0])
        events = {"start": start, "stop": int(np.flatnonzero((v <= 0) & (t > t[start]))[0])}
    if stop_at_s is not None:
        events["command_stop"] = int(round(stop_at_s / DT))
    return RoverLog(
        t=t,
        v_x=v + rng.normal(0.0, 0.01, n),
        wheel_speed=omega + rng.normal(0.0, 0.05, (n, 4)),
        torque=torque + rng.normal(0.0, 1.0, (n, 4)),
        slip=slip,
        distance=np.cumsum(v) * DT,
        events=events,
    )


def main(folder: Path) -> None:
    runs = {
        "nominal_run.csv": ("nominal run", 30.0, None, None, 1),
        "immobilization_run.csv": ("immobilization from 12 s", 25.0, 12.0, None, 2),
        "commanded_stop.h5": ("commanded stop at 15 s", 22.0, None, 15.0, 3),
    }
    for name, (source, duration, immobilize, stop, seed) in runs.items():
        log = simulate(duration, immobilize, stop, seed)
        log.source = f"synthetic first-order wheel-rover model: {source}"
        write_log(folder / name, log)


if __name__ == "__main__":
    main(Path(__file__).resolve().parent)
