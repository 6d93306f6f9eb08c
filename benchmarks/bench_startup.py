"""Start-up time of the command-line tools, as a ratio to ``python -c "import numpy"``.

Run with ``python benchmarks/bench_startup.py``. Each command runs in a fresh interpreter, and
so does the baseline, in the same run: the runs are interleaved (baseline, every command, again)
and the best of each is kept, so that load from other processes falls on all of them alike. The
goal is at most 3x the baseline. ``info`` runs on the sample DZT and on an ALPS HDF5 copy of it
(written to a temporary folder first). The slowest imports of each command are
listed from ``python -X importtime`` so a regression can be traced to the module that brought
it in.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from alps_app.io import read_radargram, write_radargram

REPO = Path(__file__).resolve().parents[1]
REPEAT = 5
GOAL_RATIO = 3.0
SAMPLE = REPO / "sample_data" / "transect_001.DZT"

BASELINE = "import numpy"


def commands(h5: Path) -> dict[str, str]:
    """The measured commands (``h5``: an ALPS HDF5 radargram for ``info``)."""
    alps, rover = "from alps_app.cli import main; main", "from rover_tools.cli import main; main"
    return {
        "alps-cli --help": f"{alps}(['--help'])",
        "alps-cli info FILE.DZT": f"{alps}(['info', {str(SAMPLE)!r}])",
        "alps-cli info FILE.h5": f"{alps}(['info', {str(h5)!r}])",
        "rover-tools --help": f"{rover}(['--help'])",
        "rover-tools presets": f"{rover}(['presets'])",
    }


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPO), env.get("PYTHONPATH")) if p)
    return env


def _script(code: str) -> str:
    """``code`` as a script that ends quietly when the command calls ``sys.exit``."""
    return f"try:\n    {code}\nexcept SystemExit:\n    pass"


def run_once(code: str) -> float:
    """Wall time (s) of ``python -c code`` in a fresh interpreter."""
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, "-c", _script(code)],
        env=_env(),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        check=False,
    )
    return time.perf_counter() - t0


def best_times(codes: dict[str, str]) -> dict[str, float]:
    """Best wall time (s) of each of ``codes`` over :data:`REPEAT` interleaved rounds."""
    best = dict.fromkeys(codes, float("inf"))
    for _ in range(REPEAT):
        for label, code in codes.items():
            best[label] = min(best[label], run_once(code))
    return best


def slowest_imports(code: str, n: int = 4) -> list[tuple[float, str]]:
    """The ``n`` top-level imports with the largest cumulative time (s) under ``-X importtime``."""
    done = subprocess.run(
        [
            sys.executable,
            "-X",
            "importtime",
            "-c",
            _script(code),
        ],
        env=_env(),
        capture_output=True,
        text=True,
        check=False,
    )
    rows = []
    for line in done.stderr.splitlines():
        parts = line.split("|")
        if len(parts) == 3 and parts[1].strip().isdigit():
            rows.append((int(parts[1]) / 1e6, parts[2].strip()))
    return sorted(rows, reverse=True)[:n]


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        h5 = Path(tmp) / "transect_001.h5"
        write_radargram(h5, read_radargram(SAMPLE))
        measured = commands(h5)
        times = best_times({BASELINE: BASELINE, **measured})
        base = times[BASELINE]
        print(f"baseline {BASELINE!r}: {base * 1000:.0f} ms (best of {REPEAT})")
        worst = 0.0
        for label, code in measured.items():
            ratio = times[label] / base
            worst = max(worst, ratio)
            heavy = ", ".join(f"{name} {s * 1000:.0f} ms" for s, name in slowest_imports(code))
            print(
                f"{label:<24} {times[label] * 1000:6.0f} ms  {ratio:4.2f}x baseline"
                f"   slowest: {heavy}"
            )
    verdict = "met" if worst <= GOAL_RATIO else "NOT met"
    print(f"goal <= {GOAL_RATIO:.0f}x the baseline: {verdict} (worst {worst:.2f}x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
