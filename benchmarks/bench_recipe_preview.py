"""GUI-thread time of the recipe editor's live preview per edit, on a 4096 x 20,000 radargram.

Run with ``QT_QPA_PLATFORM=offscreen python benchmarks/bench_recipe_preview.py``.

A synthetic 4096 x 20,000 DZT is opened in the main window and the recipe editor is opened on it
(the preview covers the middle :data:`~alps_app.gui.recipe_editor.PREVIEW_TRACES` traces of the
view). Each edit types a new dewow window into the parameter table; the preview runs after the
debounce in a worker. Measured per edit, from the edit until the new preview is shown:

* the time spent in the editor's handlers on the GUI thread (the edit, starting the worker,
  showing the result), and the longest gap between ticks of a 2 ms heartbeat timer (the longest
  the window could not react; target < 30 ms);
* baseline in the same run: the same preview computed on the GUI thread, as the editor did
  before (processing, surface, display image and drawing).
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
N_TRACES = 20_000
EDITS = 6
TARGET_MS = 30.0
HEARTBEAT_MS = 2


def _timed(method, spent: list[float]):
    """``method`` wrapped to add its wall time (ms) to ``spent``."""

    def wrapper(*args, **kwargs):
        t0 = time.perf_counter()
        try:
            return method(*args, **kwargs)
        finally:
            spent.append((time.perf_counter() - t0) * 1000.0)

    return wrapper


def main() -> int:
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication

    from alps_app.gui import dialogs, recipe_editor
    from alps_app.gui.main_window import MainWindow
    from alps_app.gui.radargram_view import Section
    from alps_app.io import write_radargram
    from alps_app.processing.recipe import Recipe, validate_step
    from alps_app.synthetic import synthetic_firn

    app = QApplication.instance() or QApplication(sys.argv[:1])
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        os.environ["ALPS_CONFIG_DIR"] = str(tmp / "config")
        os.environ["ALPS_RECOVERY_DIR"] = str(tmp / "recovery")
        dialogs.ask_save_changes = lambda *a: "discard"
        rg, _ = synthetic_firn(N_SAMPLES - 1, N_TRACES, seed=11)
        path = tmp / "big.DZT"
        write_radargram(path, rg)
        del rg
        window = MainWindow(tab_names=("picking",))
        window.resize(1400, 900)
        window.show()
        tab = window.tab("picking")
        tab.open_files([path], wait=True)
        app.processEvents()
        editor = recipe_editor.open_recipe_editor(tab)
        editor.set_recipe(
            Recipe(tuple(validate_step(n, {}) for n in ("dewow", "bandpass", "agc")), "bench")
        )

        def wait_preview() -> None:
            while editor.preview_tasks.busy or editor._preview_timer.isActive():
                app.processEvents()
                time.sleep(0.001)
            app.processEvents()

        wait_preview()
        spent: list[float] = []
        for name in ("_on_param_edited", "update_preview", "_show_preview"):
            setattr(editor, name, _timed(getattr(editor, name), spent))
        editor.params.itemChanged.disconnect()
        editor.params.itemChanged.connect(editor._on_param_edited)
        editor._preview_timer.timeout.disconnect()
        editor._preview_timer.timeout.connect(editor.update_preview)

        ticks: list[float] = []
        heartbeat = QTimer(interval=HEARTBEAT_MS)
        heartbeat.timeout.connect(lambda: ticks.append(time.perf_counter()))
        heartbeat.start()
        gui_ms, gaps_ms, total_ms = [], [], []
        for i in range(EDITS):
            spent.clear()
            ticks.clear()
            shown = editor.previewed
            t0 = time.perf_counter()
            editor.steps_list.setCurrentRow(0)
            editor.params.item(0, 1).setText(f"{6.0 + i:g}")
            wait_preview()
            assert editor.previewed is not shown, "no new preview"
            total_ms.append((time.perf_counter() - t0) * 1000.0)
            gui_ms.append(sum(spent))
            stamps = [t0, *ticks, time.perf_counter()]
            gaps_ms.append(max(b - a for a, b in zip(stamps, stamps[1:])) * 1000.0)
        heartbeat.stop()

        # the baseline: the same preview on the GUI thread, as the editor computed it before
        raw, (a, b) = editor._raw, editor._view_traces
        before = []
        for _ in range(3):
            t0 = time.perf_counter()
            part, done, surface, entry = recipe_editor._preview(
                raw, a, b, editor.recipe(), editor._display, recipe_editor.Task()
            )
            editor.preview.offer(done, surface, entry)
            section = Section(done, 0)
            editor.preview.set_sections([section], section)
            editor.preview.repaint()
            before.append((time.perf_counter() - t0) * 1000.0)
        window.close()

    print(f"preview of {b - a} traces x {N_SAMPLES} samples of a {N_TRACES}-trace file")
    med_gui, med_gap = statistics.median(gui_ms), statistics.median(gaps_ms)
    med_before = statistics.median(before)
    print(f"edit to preview shown (debounce included): median {statistics.median(total_ms):.0f} ms")
    print(f"GUI-thread handlers per edit: median {med_gui:.1f} ms, max {max(gui_ms):.1f} ms")
    print(
        f"longest GUI-thread stall per edit: median {med_gap:.1f} ms, max {max(gaps_ms):.1f} ms, "
        f"target < {TARGET_MS:.0f} ms: {'met' if max(gaps_ms) < TARGET_MS else 'NOT met'}"
    )
    print(
        f"same preview on the GUI thread (before): median {med_before:.1f} ms; "
        f"ratio stall/before {med_gap / med_before:.3f}"
    )
    return 0 if max(gaps_ms) < TARGET_MS else 1


if __name__ == "__main__":
    sys.exit(main())
