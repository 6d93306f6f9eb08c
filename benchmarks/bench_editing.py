"""Cost of interactive layer edits on a 20-layer x 20,000-trace layer set.

Run with ``python benchmarks/bench_editing.py``. Every figure is printed with the ratio to a
baseline measured in the same run:

* a point drag (``MovePoint`` pushes merged into one undo step) against taking a full deep
  snapshot of the layer set after each move (the naive way to make edits undoable);
* ``smooth_picks`` (Gaussian, 10 traces) against a plain Python loop over the traces;
* saving the session file against ``numpy.save`` of the same pick arrays.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np

from alps_app.picking.commands import CommandStack, MovePoint, SmoothLayer
from alps_app.picking.editing import gaussian_window, smooth_picks
from alps_app.picking.layers import Layer, LayerSet, RadargramRef
from alps_app.picking.session import save_session

N_LAYERS = 20
N_TRACES = 20_000
N_MOVES = 200


def best_of(fn, repeat: int = 3) -> float:
    """Smallest wall time (s) of ``repeat`` calls of ``fn``."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def make_layerset() -> LayerSet:
    rng = np.random.default_rng(0)
    ls = LayerSet(RadargramRef("bench.DZT", N_TRACES, n_samples=4096))
    for i in range(N_LAYERS):
        rows = 100 + 180 * i + np.cumsum(rng.integers(-1, 2, N_TRACES))
        ls.insert(Layer(id=i + 1, picks=np.clip(rows, 0, 4095), confidence=rng.random(N_TRACES)))
    return ls


def drag(ls: LayerSet) -> None:
    stack = CommandStack()
    traces = np.arange(5_000, 5_050)
    for k in range(N_MOVES):
        stack.push(MovePoint(ls, 3, traces, 1_000 + k))
    stack.undo()


def snapshot_drag(ls: LayerSet) -> None:
    history = []
    traces = np.arange(5_000, 5_050)
    for k in range(N_MOVES):
        ls[3].picks[traces] = 1_000 + k
        history.append(ls.snapshot())


def loop_smooth(picks: np.ndarray, window: int = 10) -> np.ndarray:
    weights, before = gaussian_window(window)
    out = np.full(picks.size, -1, np.int64)
    for i in range(picks.size):
        if picks[i] < 0:
            continue
        total = acc = 0.0
        for j, w in enumerate(weights):
            k = i - before + j
            if 0 <= k < picks.size and picks[k] >= 0:
                total += w
                acc += w * picks[k]
        out[i] = int(np.floor(acc / total + 0.5))
    return out


def main() -> None:
    ls = make_layerset()
    picks = ls[5].picks.copy()
    t_drag = best_of(lambda: drag(ls)) / N_MOVES
    t_snap = best_of(lambda: snapshot_drag(make_layerset()), repeat=1) / N_MOVES
    print(f"drag step (MovePoint, merged): {t_drag * 1e6:9.1f} us   "
          f"snapshot baseline {t_snap * 1e6:9.1f} us   ratio {t_snap / t_drag:6.1f}x")  # fmt: skip
    t_smooth = best_of(lambda: smooth_picks(picks))
    t_loop = best_of(lambda: loop_smooth(picks), repeat=1)
    assert np.array_equal(smooth_picks(picks), loop_smooth(picks))
    print(f"smooth 20,000 traces:          {t_smooth * 1e3:9.2f} ms   "
          f"plain loop {t_loop * 1e3:9.1f} ms   ratio {t_loop / t_smooth:6.1f}x")  # fmt: skip
    stack = CommandStack()
    t_cmd = best_of(lambda: (stack.push(SmoothLayer(ls, 5)), stack.undo()))
    print(f"SmoothLayer push + undo:       {t_cmd * 1e3:9.2f} ms")
    with tempfile.TemporaryDirectory() as tmp:
        arrays = {str(layer.id): layer.picks for layer in ls}
        t_save = best_of(lambda: save_session(Path(tmp) / "s.h5", ls))
        t_npy = best_of(lambda: np.savez(Path(tmp) / "s.npz", **arrays))
        print(f"save session (20 x 20,000):    {t_save * 1e3:9.1f} ms   "
              f"np.savez {t_npy * 1e3:9.1f} ms   ratio {t_save / t_npy:6.1f}x")  # fmt: skip


if __name__ == "__main__":
    main()
