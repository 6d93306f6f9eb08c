"""Start-up time of the command-line tools, as a ratio to ``python -c "import numpy"``.

Run with ``python benchmarks/bench_startup.py``. Each command runs in a fresh interpreter (the
best of a few runs, to leave out disk-cache and scheduling noise), and so does the baseline, in
the same run; the goal is at most 3x the baseline. The slowest imports of each command are
listed from ``python -X importtime`` so a regression can be traced to the module that brought
it in.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
REPEAT = 5
GOAL_RATIO = 3.0
SAMPLE = REPO / "sample_data" / "transect_001.DZT"

COMMANDS = {
    "alps-cli --help": "from alps_app.cli import main; main(['--help'])",
    "alps-cli info FILE": f"from alps_app.cli import main; main(['info', {str(SAMPLE)!r}])",
    "rover-tools --help": "from rover_tools.cli import main; main(['--help'])",
    "rover-tools presets": "from rover_tools.cli import main; main(['presets'])",
}
BASELINE = "import numpy"


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPO), env.get("PYTHONPATH")) if p)
    return env


def _script(code: str) -> str:
    """``code`` as a script that ends quietly when the command calls ``sys.exit``."""
    return f"try:\n    {code}\nexcept SystemExit:\n    pass"


def run_s(code: str) -> float:
    """Best wall time (s) of ``python -c code`` over :data:`REPEAT` runs."""
    best = float("inf")
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        subprocess.run(
            [sys.executable, "-c", _script(code)],
            env=_env(),
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            check=False,
        )
        best = min(best, time.perf_counter() - t0)
    return best


def slowest_imports(code: str, n: int = 4) -> list[tuple[float, str]]:
    """The ``n`` top-level imports with the largest cumulative time (s) under ``-X importtime``."""
    done = subprocess.run(
        [
            sys.executable,
            "-X",
            "importtime",
            "-c",
            f"try:\n    {code}\nexcept SystemExit:\n    pass",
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
    base = run_s(BASELINE)
    print(f"baseline {BASELINE!r}: {base * 1000:.0f} ms (best of {REPEAT})")
    worst = 0.0
    for label, code in COMMANDS.items():
        t = run_s(code)
        ratio = t / base
        worst = max(worst, ratio)
        heavy = ", ".join(f"{name} {s * 1000:.0f} ms" for s, name in slowest_imports(code))
        print(f"{label:<22} {t * 1000:6.0f} ms  {ratio:4.2f}x baseline   slowest: {heavy}")
    verdict = "met" if worst <= GOAL_RATIO else "NOT met"
    print(f"goal <= {GOAL_RATIO:.0f}x the baseline: {verdict} (worst {worst:.2f}x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
