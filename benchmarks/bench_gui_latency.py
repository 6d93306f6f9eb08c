"""Interactive latency of the ALPS window: seed, box retrace, pan/zoom and point drag.

Run with ``QT_QPA_PLATFORM=offscreen python benchmarks/bench_gui_latency.py`` (``--steps-only``
skips the tracing part, ``--profile`` prints a cProfile of the pan/zoom and drag steps).

Each measurement is the wall time from delivering the user's input until control is back in the
event loop with everything redrawn (``processEvents`` returned).

* Seed and box retrace (target < 100 ms): a synthetic 4096 x 5,000 radargram written as a DZT and
  opened in the real main window; a click in *add* mode, and Enter in *modify* mode after a point
  and a 1,000-trace box were chosen.
* Pan/zoom and point drag (target < 30 ms per step): a 4096 x 20,000 DZT opened in the main
  window with six layers, drawn through the default display transform. Pan/zoom: each step sets
  a new trace range (zoom in, pan, zoom out, ...) and repaints; mouse pan: 30 steps of 1 % of
  the view. Drag: each step is one mouse move
  of a drag in *move* mode (the point moved by a merged undoable command, its layer redrawn).

Baselines measured in the same run: the same view steps on a bare pyqtgraph ``ImageItem`` holding
the full image (no layers, plain axes), taking turns with the application at every step, and
redrawing one full-length curve in a bare plot; the ratios say how much the application adds to
what pyqtgraph itself costs on this machine (the pan/zoom ratio is also given as the median of
the step-by-step ratios, the least sensitive to a load that changes during the run).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from alps_app.synthetic import synthetic_firn  # noqa: E402

N_SAMPLES = 4096
N_TRACES = 5000
REGION_TRACES = 1000
REPEATS = 7
TARGET_MS = 100.0
STEP_TARGET_MS = 30.0
DRAG_STEPS = 20
BIG_TRACES = 20_000
BIG_LAYERS = 6
VIEW_REPEATS = 3
"""Times the application and its bare baseline go through :data:`VIEW_STEPS`, taking turns."""
VIEW_STEPS = (
    (0, 20_000),
    (5_000, 7_000),
    (6_000, 6_500),
    (6_200, 6_700),
    (0, 20_000),
    (10_000, 14_000),
    (11_000, 15_000),
)
"""Trace ranges shown in turn: zoom in, pan, zoom out, zoom in, pan."""
MOUSE_PAN_STEPS = tuple((5_000 + 20 * i, 7_000 + 20 * i) for i in range(1, 31))
"""A pan in mouse steps: 30 moves of 20 traces (1 % of the 2,000 traces in view)."""


def _elapsed_ms(action, app) -> float:
    t0 = time.perf_counter()
    action()
    app.processEvents()
    return (time.perf_counter() - t0) * 1000.0


def _view_steps_ms(app, views, steps=VIEW_STEPS) -> list[list[float]]:
    """Repaint times (ms) of each ``(view, set_range)`` of ``views`` for the trace ranges of
    ``steps``, :data:`VIEW_REPEATS` times, the views taking turns at every step (so each step
    of the application and of its baseline meets the same load of the machine)."""
    times: list[list[float]] = [[] for _ in views]
    for _ in range(VIEW_REPEATS):
        for x0, x1 in steps:
            for out, (view, set_range) in zip(times, views):

                def step(x0: int = x0, x1: int = x1, view=view, set_range=set_range) -> None:
                    set_range(x0, x1)
                    view.repaint()

                out.append(_elapsed_ms(step, app))
    return times


def _bare_image(app, data):
    """Baseline: a bare pyqtgraph ``ImageItem`` holding the full image, with plain axes (what
    the view did before it drew only the visible part at screen resolution)."""
    import pyqtgraph as pg

    widget = pg.PlotWidget()
    widget.resize(1100, 620)
    item = pg.ImageItem(data, axisOrder="row-major", levels=(-1.0, 1.0))
    widget.addItem(item)
    widget.getPlotItem().invertY(True)
    widget.show()
    app.processEvents()
    return widget


def _bare_curve_ms(app, picks) -> list[float]:
    """Baseline: redraw one full-length layer curve per step in a bare ``PlotWidget`` (the least
    a drag step must do to show the moved point)."""
    import numpy as np
    import pyqtgraph as pg

    widget = pg.PlotWidget()
    widget.resize(1100, 620)
    curve = widget.plot(np.arange(picks.size, dtype=float), picks.astype(float))
    widget.show()
    app.processEvents()
    times = []
    y = picks.astype(float)
    for i in range(1, DRAG_STEPS + 1):

        def step(i: int = i) -> None:
            y[picks.size // 2] = picks[picks.size // 2] + i
            curve.setData(np.arange(picks.size, dtype=float), y)
            widget.repaint()

        times.append(_elapsed_ms(step, app))
    widget.close()
    return times


def _drag_ms(app, tab, layer_id: int, trace: int) -> list[float]:
    """Times (ms) of each mouse step of dragging the point of ``layer_id`` at ``trace``."""
    from alps_app.gui.interaction import Mode

    tab.set_mode(Mode.MOVE)
    row = float(tab.current_layerset()[layer_id].picks[trace])
    x = trace + tab.current_offset()
    viewbox = tab.view.viewbox
    assert viewbox.drag_handler(x, row), "the drag did not pick up the point"
    times = []
    for i in range(1, DRAG_STEPS + 1):

        def step(i: int = i) -> None:
            viewbox.dragMoved.emit(x, row, x, row + i)
            tab.view.repaint()

        times.append(_elapsed_ms(step, app))
    viewbox.dragFinished.emit(x, row, x, row + DRAG_STEPS)
    app.processEvents()
    moved = int(tab.current_layerset()[layer_id].picks[trace])
    assert moved == int(row) + DRAG_STEPS, "the drag did not move the point"
    return times


def _open_window(app, path: Path):
    from alps_app.gui.main_window import MainWindow

    window = MainWindow(tab_names=("picking",))
    window.resize(1400, 900)
    window.show()
    tab = window.tab("picking")
    tab.open_files([path], wait=True)
    for _ in range(10):
        app.processEvents()
    return window, tab


def _big_view_ms(app, tmp: Path, profile: bool) -> dict[str, list[float]]:
    """Pan/zoom and point-drag steps in the main window on a 4096 x 20,000 file with
    :data:`BIG_LAYERS` layers, and their two baselines."""
    import numpy as np

    from alps_app.io import write_radargram
    from alps_app.picking.commands import ImportLayers
    from alps_app.picking.layers import Layer

    rg, truth = synthetic_firn(N_SAMPLES - 1, BIG_TRACES, seed=11)
    path = tmp / "big.DZT"
    write_radargram(path, rg)
    data = np.asarray(rg.data, dtype=np.float32)
    bare = _bare_image(app, data / float(np.std(data)))
    del data
    picks = np.rint(truth.peak_rows[:BIG_LAYERS]).astype(np.int64)
    out = {"bare curve redraw": _bare_curve_ms(app, picks[0])}
    window, tab = _open_window(app, path)
    layerset = tab.current_layerset()
    tab.push(ImportLayers(layerset, [Layer(id=i + 1, picks=p) for i, p in enumerate(picks)]))
    app.processEvents()
    tab.view.show_current()
    app.processEvents()
    layer_id = layerset.ids[BIG_LAYERS // 2]
    plot = tab.view.getPlotItem()

    views = [
        (bare, lambda a, b: bare.setXRange(a, b, padding=0)),
        (tab.view, lambda a, b: plot.setXRange(a, b, padding=0)),
    ]

    def pan_zoom() -> list[float]:
        bare_times, times = _view_steps_ms(app, views)
        out["bare ImageItem pan/zoom"] = bare_times
        return times

    def mouse_pan() -> list[float]:
        bare_times, times = _view_steps_ms(app, views, MOUSE_PAN_STEPS)
        out["bare ImageItem mouse pan"] = bare_times
        return times

    def drag() -> list[float]:
        tab.view.show_current()
        app.processEvents()
        return _drag_ms(app, tab, layer_id, BIG_TRACES // 2)

    for name, run in (
        ("pan/zoom 20k", pan_zoom),
        ("mouse pan 20k", mouse_pan),
        ("point drag 20k", drag),
    ):
        if profile:
            import cProfile
            import pstats

            profiler = cProfile.Profile()
            out[name] = profiler.runcall(run)
            print(f"--- profile of {name} ---")
            pstats.Stats(profiler).sort_stats("tottime").print_stats(15)
        else:
            out[name] = run()
    window.close()
    bare.close()
    return out


def _tracing_ms(app, tmp: Path) -> dict[str, list[float]]:
    """Seed a layer and box-retrace it in the main window on the 4096 x 5,000 file."""
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest

    from alps_app.io import write_radargram

    rg, truth = synthetic_firn(N_SAMPLES - 1, N_TRACES, seed=7)
    path = tmp / "bench.DZT"
    write_radargram(path, rg)
    window, tab = _open_window(app, path)
    viewport = tab.view.viewport()
    layerset = tab.current_layerset()
    seed_trace = N_TRACES // 2
    seed_row = int(truth.peak_rows[0, seed_trace])

    def click(trace: int, row: float) -> None:
        QTest.mouseClick(
            viewport,
            Qt.MouseButton.LeftButton,
            Qt.KeyboardModifier.NoModifier,
            tab.view.data_to_widget(trace, row),
        )

    tab.set_mode("add")
    first_seed = _elapsed_ms(lambda: click(seed_trace, seed_row), app)
    seeds = []
    for _ in range(REPEATS):
        tab.state.stack.undo()
        app.processEvents()
        seeds.append(_elapsed_ms(lambda: click(seed_trace, seed_row), app))
    layer_id = layerset.ids[-1]
    t0, t1 = seed_trace - REGION_TRACES // 2, seed_trace + REGION_TRACES // 2 - 1
    retraces = []
    for _ in range(REPEATS + 1):
        tab.set_mode("modify")
        click(seed_trace, int(layerset[layer_id].picks[seed_trace]))
        tab.interaction.select_region(t0, t1)
        app.processEvents()
        retraces.append(_elapsed_ms(lambda: QTest.keyClick(tab.view, Qt.Key.Key_Return), app))
    assert tab.state.stack.undo_text().startswith("Retrace"), "the retrace did not run"
    window.close()
    print(f"first seed after loading (tracer warmed up by the loader): {first_seed:.1f} ms")
    print(f"first retrace: {retraces[0]:.1f} ms")
    return {"seed layer": seeds, "box retrace": retraces[1:]}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument(
        "--steps-only", action="store_true", help="only pan/zoom and drag (skip the tracing)"
    )
    parser.add_argument(
        "--profile", action="store_true", help="print a cProfile of the pan/zoom and drag steps"
    )
    args = parser.parse_args()
    from PySide6.QtWidgets import QApplication

    from alps_app.gui import dialogs

    app = QApplication.instance() or QApplication(sys.argv[:1])
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        os.environ["ALPS_CONFIG_DIR"] = str(tmp / "config")
        os.environ["ALPS_RECOVERY_DIR"] = str(tmp / "recovery")
        dialogs.ask_save_changes = lambda *a: "discard"
        empty = [_elapsed_ms(lambda: None, app) for _ in range(50)]
        results = {} if args.steps_only else _tracing_ms(app, tmp)
        results.update(_big_view_ms(app, tmp, args.profile))

    base = statistics.median(empty)
    print(f"empty event-loop round trip: median {base:.3f} ms")
    targets = {
        "seed layer": TARGET_MS,
        "box retrace": TARGET_MS,
        "pan/zoom 20k": STEP_TARGET_MS,
        "mouse pan 20k": STEP_TARGET_MS,
        "point drag 20k": STEP_TARGET_MS,
    }
    baselines = {
        "pan/zoom 20k": "bare ImageItem pan/zoom",
        "mouse pan 20k": "bare ImageItem mouse pan",
        "point drag 20k": "bare curve redraw",
    }
    ok = True
    for name, values in results.items():
        med, worst = statistics.median(values), max(values)
        line = f"{name:24s}: median {med:7.1f} ms, max {worst:7.1f} ms"
        if name in baselines:
            ratio = med / statistics.median(results[baselines[name]])
            line += f", ratio to {baselines[name]} {ratio:.2f}x"
            if name in ("pan/zoom 20k", "mouse pan 20k"):
                paired = [a / b for a, b in zip(values, results[baselines[name]])]
                line += f" (step by step {statistics.median(paired):.2f}x)"
        if name in targets:
            met = worst < targets[name]
            ok &= met
            line += f", target < {targets[name]:.0f} ms: {'met' if met else 'NOT met'}"
        print(line)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
