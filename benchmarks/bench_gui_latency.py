"""Interactive latency of the ALPS window: seed a layer, box-retrace 1,000 traces, pan and zoom.

Run with ``QT_QPA_PLATFORM=offscreen python benchmarks/bench_gui_latency.py``.

A synthetic 4096-sample x 5,000-trace radargram is written as a DZT and opened in the real main
window. Each measurement is the wall time from delivering the user's input (a click in *add*
mode; Enter in *modify* mode after a point and a 1,000-trace box were chosen) until control is
back in the event loop with everything redrawn (``processEvents`` returned). Timings are printed
with their ratio to an empty event-loop round trip measured in the same run; the target is
under 100 ms per interaction. Panning and zooming are timed the same way on a
4096 x 20,000-trace radargram view drawn through the default display transform (DC removal,
AGC; each step: change the view range, repaint), and dragging a picked point in *move* mode on
the 4096 x 5,000 file (each step: one mouse move of the drag, the point moved, layer redrawn);
both have the interactive target of 30 ms per step.
"""

from __future__ import annotations

import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

N_SAMPLES = 4096
N_TRACES = 5000
REGION_TRACES = 1000
REPEATS = 7
TARGET_MS = 100.0
STEP_TARGET_MS = 30.0
DRAG_STEPS = 20
BIG_TRACES = 20_000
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


def _elapsed_ms(action, app) -> float:
    t0 = time.perf_counter()
    action()
    app.processEvents()
    return (time.perf_counter() - t0) * 1000.0


def _pan_zoom_ms(app) -> list[float]:
    """Repaint times (ms) of a 4096 x 20,000 view for each range of :data:`VIEW_STEPS`."""
    import numpy as np

    from alps_app.gui.radargram_view import RadargramView, Section
    from alps_app.io.radargram import Radargram

    data = np.random.default_rng(1).standard_normal((N_SAMPLES, BIG_TRACES), dtype=np.float32)
    section = Section(Radargram(data, 800.0 / N_SAMPLES), 0)
    view = RadargramView()
    view.resize(1100, 620)
    view.show()
    view.set_sections([section], section)
    view.show_current()
    app.processEvents()
    times = []
    for x0, x1 in VIEW_STEPS:

        def step(x0: int = x0, x1: int = x1) -> None:
            view.getPlotItem().setXRange(x0, x1, padding=0)
            view.repaint()

        times.append(_elapsed_ms(step, app))
    view.close()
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


def main() -> int:
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QApplication

    from alps_app.gui import dialogs
    from alps_app.gui.main_window import MainWindow
    from alps_app.io import write_radargram
    from alps_app.synthetic import synthetic_firn

    app = QApplication.instance() or QApplication(sys.argv[:1])
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["ALPS_CONFIG_DIR"] = str(Path(tmp) / "config")
        os.environ["ALPS_RECOVERY_DIR"] = str(Path(tmp) / "recovery")
        dialogs.ask_save_changes = lambda *a: "discard"
        rg, truth = synthetic_firn(N_SAMPLES - 1, N_TRACES, seed=7)
        path = Path(tmp) / "bench.DZT"
        write_radargram(path, rg)

        window = MainWindow(tab_names=("picking",))
        window.resize(1400, 900)
        window.show()
        tab = window.tab("picking")
        tab.open_files([path], wait=True)
        for _ in range(10):
            app.processEvents()
        viewport = tab.view.viewport()
        layerset = tab.current_layerset()
        seed_trace = N_TRACES // 2
        seed_row = int(truth.peak_rows[0, seed_trace])

        def point(trace: int, row: float):
            return tab.view.data_to_widget(trace, row)

        def seed() -> None:
            QTest.mouseClick(
                viewport,
                Qt.MouseButton.LeftButton,
                Qt.KeyboardModifier.NoModifier,
                point(seed_trace, seed_row),
            )

        empty = [_elapsed_ms(lambda: None, app) for _ in range(50)]
        tab.set_mode("add")
        first_seed = _elapsed_ms(seed, app)
        seeds = []
        for _ in range(REPEATS):
            tab.state.stack.undo()
            app.processEvents()
            seeds.append(_elapsed_ms(seed, app))
        layer_id = layerset.ids[-1]

        t0, t1 = seed_trace - REGION_TRACES // 2, seed_trace + REGION_TRACES // 2 - 1
        retraces = []
        for _ in range(REPEATS + 1):
            tab.set_mode("modify")
            row = int(layerset[layer_id].picks[seed_trace])
            QTest.mouseClick(
                viewport,
                Qt.MouseButton.LeftButton,
                Qt.KeyboardModifier.NoModifier,
                point(seed_trace, row),
            )
            tab.interaction.select_region(t0, t1)
            app.processEvents()
            retraces.append(_elapsed_ms(lambda: QTest.keyClick(tab.view, Qt.Key.Key_Return), app))
        assert tab.state.stack.undo_text().startswith("Retrace"), "the retrace did not run"
        first_retrace, retraces = retraces[0], retraces[1:]
        drags = _drag_ms(app, tab, layer_id, seed_trace)
        window.close()
    pan_zoom = _pan_zoom_ms(app)

    base = statistics.median(empty)
    print(f"radargram {N_SAMPLES} samples x {N_TRACES} traces, retrace box {REGION_TRACES} traces")
    print(f"empty event-loop round trip: median {base:.3f} ms")
    print(f"first seed after loading (tracer warmed up by the loader): {first_seed:.1f} ms")
    print(f"first retrace: {first_retrace:.1f} ms")
    ok = True
    steps = (
        ("seed layer", seeds, TARGET_MS),
        ("box retrace", retraces, TARGET_MS),
        ("pan/zoom 20k", pan_zoom, STEP_TARGET_MS),
        ("point drag", drags, STEP_TARGET_MS),
    )
    for name, values, target in steps:
        med, worst = statistics.median(values), max(values)
        ok &= worst < target
        print(
            f"{name:12s}: median {med:7.1f} ms, max {worst:7.1f} ms, "
            f"ratio to empty round trip {med / base:8.0f}x, target < {target:.0f} ms: "
            f"{'met' if worst < target else 'NOT met'}"
        )
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
