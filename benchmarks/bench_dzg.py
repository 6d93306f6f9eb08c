"""Reading a long GSSI ``.DZG`` GPS record: time and memory against reading its lines.

Run with ``python benchmarks/bench_dzg.py [N_LINES]`` (3,000,000 by default: a million
``$GSSIS`` + ``$GPGGA`` + ``$GPRMC`` blocks, 167 MB, a day of 10 Hz GPS). Printed, with the
ratio to a baseline measured in the same run on the same file:

* the wall time of :func:`alps_app.io.dzg.read_dzg` against iterating over the file's lines
  in Python (``for line in file``, the least any line-by-line parser does);
* the peak of memory allocated by the read (``tracemalloc``, numpy arrays included) against
  the size of the fixes it returns (5 float64 columns);
* the wall time of :func:`alps_app.io.dzg.dzg_text` writing the fixes read back (one run),
  per million fixes and against the same baseline.
"""

from __future__ import annotations

import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

from alps_app.io.dzg import dzg_text, read_dzg

PATTERN_FIXES = 1000
"""Distinct fixes written by the project's DZG writer, repeated with new scan numbers."""


def write_record(path: Path, n_lines: int) -> int:
    """A DZG of ``n_lines`` lines (blocks of 3) built from :data:`PATTERN_FIXES` real fixes."""
    n = PATTERN_FIXES
    t = 1.497e9 + np.arange(n) * 0.1
    text = dzg_text(np.arange(n), 75.6 - 1e-5 * np.arange(n), -36.0 - 2e-5 * np.arange(n), None, t)
    blocks = text.split("$GSSIS,")[1:]
    sentences = [b.split("\r\n", 1)[1] for b in blocks]  # the GGA and RMC lines of each fix
    n_blocks = n_lines // 3
    with open(path, "w", encoding="ascii", newline="") as fh:
        for scan in range(n_blocks):
            fh.write(f"$GSSIS,{scan},-1\r\n{sentences[scan % n]}")
    return n_blocks


def best_of(fn, repeat: int = 3) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def iterate_lines(path: Path) -> int:
    with open(path, "rb") as fh:
        return sum(1 for _ in fh)


def main() -> None:
    n_lines = int(sys.argv[1]) if len(sys.argv) > 1 else 3_000_000
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "long.DZG"
        n_blocks = write_record(path, n_lines)
        size_mb = path.stat().st_size / 1e6
        base = best_of(lambda: iterate_lines(path))
        read = best_of(lambda: read_dzg(path))
        tracemalloc.start()
        track = read_dzg(path)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        t0 = time.perf_counter()
        text = dzg_text(track.index, track.lat, track.lon, track.elevation, track.time)
        write = time.perf_counter() - t0
    assert len(track.lat) == n_blocks and text.count("$GSSIS") == n_blocks
    fixes_mb = 5 * 8 * n_blocks / 1e6
    print(f"DZG of {n_lines:,} lines ({size_mb:.0f} MB, {n_blocks:,} fixes)")
    print(f"  iterate over its lines (baseline)   {base:8.2f} s")
    print(f"  read_dzg                            {read:8.2f} s   x{read / base:5.1f} baseline")
    print(
        f"  peak memory of read_dzg             {peak / 1e6:8.0f} MB  "
        f"x{peak / 1e6 / fixes_mb:5.1f} of the fixes ({fixes_mb:.0f} MB)"
    )
    print(
        f"  dzg_text of the fixes               {write:8.2f} s   x{write / base:5.1f} baseline"
        f"  ({write / n_blocks * 1e6:.1f} s per million fixes)"
    )


if __name__ == "__main__":
    main()
