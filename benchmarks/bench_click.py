"""Time of one click (:class:`~alps_app.picking.commands.AddLayer`, ``global``) on a file that
already holds layers: traced with them as its stack against traced alone (the click before).

Usage::

    python benchmarks/bench_click.py [--traces 20000] [--repeat 3]

On :func:`alps_app.synthetic.synthetic_close_firn` (1024 samples, seed 0), every layer but the
middle one is traced first (each alone, :func:`~alps_app.picking.tracer.trace_layers`); then
the middle one is added by one click at its visible seed: its trace in the stack
(:func:`~alps_app.picking.tracer.trace_layer_in_stack`) and the whole click
(:class:`~alps_app.picking.commands.AddLayer`, which also retraces the layers beside it,
:mod:`alps_app.picking.neighbour_retrace`). Prints the best time of ``--repeat`` clicks.

With ``--gui``, the same click in the picking tab (offscreen Qt: ``QT_QPA_PLATFORM=offscreen``),
as the GUI thread sees it: the time until the click handler returns (a real mouse click on the
view) and until the layer appears, traced in the worker
(:mod:`alps_app.gui.new_layers`) and, for comparison, on the GUI thread as before.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from alps_app.picking.commands import AddLayer
from alps_app.picking.layers import Layer, LayerSet
from alps_app.picking.tracer import (
    PreparedRadargram,
    trace_layer,
    trace_layer_in_stack,
    trace_layers,
)
from alps_app.synthetic import synthetic_close_firn


def best_ms(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--traces", type=int, default=20000)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--gui", action="store_true", help="also time the click in the window")
    args = parser.parse_args()
    rg, truth = synthetic_close_firn(1024, args.traces, seed=0)
    prep = PreparedRadargram(rg.data)
    seeds = [truth.visible_seed(k, rg.n_traces // 2) for k in range(truth.n_layers)]
    new = truth.n_layers // 2
    others = [s for k, s in enumerate(seeds) if k != new]
    stack = trace_layers(prep, others, joint=False)
    picks = np.array([r.picks for r in stack])
    confidence = np.array([r.confidence for r in stack])
    seed_traces = [t for t, _ in others]
    trace_layer(prep, *seeds[new])  # compile
    alone = best_ms(lambda: trace_layer(prep, *seeds[new]), args.repeat)
    joint = best_ms(
        lambda: trace_layer_in_stack(prep, *seeds[new], picks, confidence, seed_traces),
        args.repeat,
    )
    layers = [
        Layer(k + 1, r.picks, r.confidence, r.low_confidence, seeds=[s])
        for k, (r, s) in enumerate(zip(stack, others))
    ]
    layerset = LayerSet(radargram=rg, layers=[layer.copy() for layer in layers])
    layerset.prepared()
    walked = best_ms(lambda: AddLayer(layerset, seeds[new]).trace(), args.repeat)
    print(f"{rg.n_traces} traces, {len(others)} layers picked: one click alone {alone:.0f} ms, "
          f"with the stack {joint:.0f} ms ({joint / alone:.1f} x), with the stack and its "
          f"neighbours retraced (AddLayer) {walked:.0f} ms ({walked / alone:.1f} x)")  # fmt: skip
    if args.gui:
        for worker in (True, False):
            ms = gui_click(rg, layers, seeds[new], worker, args.repeat)
            where = "in the worker" if worker else "on the GUI thread"
            print(f"GUI, traced {where}: the click handler returns in {ms['handler']:.1f} ms "
                  f"(the whole mouse event {ms['mouse']:.1f} ms), the layer appears after "
                  f"{ms['landed']:.0f} ms")  # fmt: skip


def wait_for_layer(layerset) -> None:
    """Run the Qt event loop (idle, no polling) until a layer is added to ``layerset``."""
    from PySide6.QtCore import QEventLoop

    loop = QEventLoop()
    quit_loop = layerset.layer_added.connect(lambda *_: loop.quit())
    loop.exec()
    layerset.layer_added.disconnect(quit_loop)


def gui_click(rg, layers, seed, worker: bool, repeat: int) -> dict[str, float]:
    """Best times (ms) of ``repeat`` clicks at ``seed`` in the picking tab holding ``layers``:
    until a real mouse click returns (``mouse``), until ALPS' click handler returns
    (``handler``), and until the new layer is in the file (``landed``)."""
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest
    from PySide6.QtWidgets import QApplication

    from alps_app.gui import new_layers
    from alps_app.gui.main_window import MainWindow
    from alps_app.io import write_radargram
    from alps_app.picking.commands import ImportLayers

    _app = QApplication.instance() or QApplication([])
    new_layers.SYNC_CELLS = 0 if worker else rg.n_traces * rg.n_samples
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "click.h5"
        write_radargram(path, rg)
        window = MainWindow(tab_names=("picking",))
        window.resize(1400, 900)
        window.show()
        tab = window.tab("picking")
        tab.set_autosave(False)
        tab.open_files([path], wait=True)
        layerset = tab.current_layerset()
        tab.push(ImportLayers(layerset, layers))
        tab.set_mode("add")
        pos = tab.view.data_to_widget(seed[0], seed[1])
        times: dict[str, list[float]] = {"mouse": [], "handler": [], "landed": []}
        left, none = Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier
        for _ in range(repeat):
            for how in ("mouse", "handler"):
                count = len(layerset)
                t0 = time.perf_counter()
                if how == "mouse":  # the whole mouse event, pyqtgraph's dispatch included
                    QTest.mouseClick(tab.view.viewport(), left, pos=pos)
                else:  # ALPS' click handler alone
                    tab.interaction.on_click(float(seed[0]), float(seed[1]), left, none)
                times[how].append(time.perf_counter() - t0)
                if len(layerset) == count:  # the event loop idles (no polling) until it lands
                    wait_for_layer(layerset)
                times["landed"].append(time.perf_counter() - t0)
                tab.state.stack.undo()
        tab.state.stack.set_clean()
        window.close()
    return {how: 1e3 * min(values) for how, values in times.items()}


if __name__ == "__main__":
    main()
