"""Speed of IDeA: batch replay and streaming update, against a filterpy bank of the same filters.

Usage::

    python benchmarks/bench_idea.py [--events DIR] [--repeat N]

``DIR`` holds the FrostyBoy ``event_*.mat`` files (default: ``$ALPS_SHARED_DIR/data/
frostyboy_events`` or ``../shared/data/frostyboy_events`` next to the repository; the shipped
sample logs when neither exists). Targets (issue 7): batch replay of the nine events under
50 ms, one streaming update under 50 us. The filterpy baseline runs one
``filterpy.kalman.KalmanFilter`` per wheel and hypothesis with the same settings and the same
posterior-covariance likelihood, in the same run; the printed ratios are baseline / IDeA.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np
from filterpy.kalman import KalmanFilter

from alps_app.resources import sample_data_path
from rover_tools.idea import Detector, default_bank, load_log, replay

REPO = Path(__file__).resolve().parents[1]


def default_events_dir() -> Path | None:
    shared = Path(os.environ.get("ALPS_SHARED_DIR", REPO.parent / "shared"))
    path = shared / "data" / "frostyboy_events"
    return path if path.is_dir() else None


def best_of(fn, repeat: int) -> float:
    """Fastest wall time of ``repeat`` calls, s."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


class FilterpyBank:
    """The same bank as filterpy filters, one per wheel and hypothesis (the baseline)."""

    def __init__(self, bank) -> None:
        self.bank = bank
        self.filters = []
        for _ in range(4):
            row = []
            for a in range(bank.size):
                kf = KalmanFilter(dim_x=1, dim_z=1, dim_u=2)
                kf.x = np.zeros((1, 1))
                kf.P = np.eye(1)
                kf.F = np.array([[bank.phi[a]]])
                kf.B = bank.gamma[a].reshape(1, 2)
                kf.Q = np.array([[0.2]])
                kf.R = np.eye(1)
                row.append(kf)
            self.filters.append(row)

    def update(self, torques, speeds, v) -> np.ndarray:
        xi = np.empty(4)
        z = np.array([[v]])
        for w, row in enumerate(self.filters):
            ll = np.empty(len(row))
            for a, kf in enumerate(row):
                kf.predict(u=np.array([[torques[w]], [speeds[w]]]))
                kf.update(z)
                s = kf.P[0, 0] + 1.0
                ll[a] = -0.5 * (np.log(2 * np.pi * s) + kf.y[0, 0] ** 2 / s)
            p = np.exp(ll - ll.max())
            p /= p.sum()
            n = self.bank.n_nominal
            xi[w] = p[:n].mean() - p[n:].mean()
        return xi


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--events", type=Path, default=default_events_dir())
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()
    if args.events is not None:
        paths = sorted(args.events.glob("event_*.mat"))
    else:
        folder = sample_data_path("rover_logs")
        paths = sorted(p for p in folder.iterdir() if p.suffix in (".csv", ".h5"))
    logs = [load_log(p) for p in paths]
    n_samples = sum(log.n_samples for log in logs)
    bank = default_bank()
    replay(logs[0], bank)

    batch = best_of(lambda: [replay(log, bank) for log in logs], args.repeat)

    log = max(logs, key=lambda lg: lg.n_samples)

    def stream(detector_factory):
        det = detector_factory()
        for i in range(log.n_samples):
            det.update(log.torque[i], log.wheel_speed[i], log.v_x[i])

    per_update = best_of(lambda: stream(lambda: Detector(bank)), max(3, args.repeat // 4))
    per_update /= log.n_samples
    baseline_update = best_of(lambda: stream(lambda: FilterpyBank(bank)), 1) / log.n_samples
    baseline_batch = baseline_update * n_samples

    print(f"logs: {len(logs)} ({n_samples} samples) from {args.events or 'sample_data'}")
    print(f"batch replay, all logs:  {batch * 1e3:8.2f} ms   (target < 50 ms)")
    print(f"streaming update:        {per_update * 1e6:8.2f} us   (target < 50 us)")
    print(f"filterpy bank, update:   {baseline_update * 1e6:8.2f} us")
    print(f"filterpy bank, all logs: {baseline_batch * 1e3:8.2f} ms")
    print(f"ratio filterpy / batch replay:     {baseline_batch / batch:8.1f}")
    print(f"ratio filterpy / streaming update: {baseline_update / per_update:8.1f}")


if __name__ == "__main__":
    main()
