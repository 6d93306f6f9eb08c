"""The desktop app in a process of its own, edited steadily until it is killed.

Run as ``python -m tests.gui.editing_session FILE INTERVAL_MS`` (offscreen): opens FILE in the
picking tab of the main window with autosave on, as ``alps FILE`` does, seeds layer L01 and
then moves one more point every INTERVAL_MS, printing ``edit TRACE ROW POSIX_TIME`` after each
edit, until the process is killed. The test that runs it kills it with SIGKILL (nothing is
saved or cleaned up) and restores the autosaved state in a new window.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

FIRST_TRACE = 100
"""Trace of the first moved point; edit k moves trace FIRST_TRACE + k."""

SHIFT_ROWS = 3
"""Rows each point is moved down from the layer's true row."""


def main(path: Path, interval_ms: int) -> None:
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication

    from alps_app.gui.main_window import MainWindow
    from alps_app.picking.commands import AddLayer, MovePoint
    from alps_app.sample_truth import read_truth

    app = QApplication([sys.argv[0]])
    window = MainWindow(tab_names=("picking",))
    tab = window.tab("picking")
    tab.set_autosave(True)
    window.show()
    if not tab.open_files([path], wait=True):
        raise SystemExit(f"cannot open {path}")
    truth = read_truth(path).rows[1]
    tab.push(AddLayer(tab.current_layerset(), (500, int(truth[500])), N=100, H=10, P=4))
    layer_id = tab.current_layerset().ids[-1]
    print(f"ready {layer_id}", flush=True)
    edits = iter(range(FIRST_TRACE, FIRST_TRACE + 10_000))

    def edit() -> None:
        trace = next(edits)
        row = int(truth[trace]) + SHIFT_ROWS
        tab.push(MovePoint(tab.current_layerset(), layer_id, [trace], [row]))
        print(f"edit {trace} {row} {time.time()!r}", flush=True)

    timer = QTimer()
    timer.timeout.connect(edit)
    timer.start(interval_ms)
    app.exec()


if __name__ == "__main__":
    main(Path(sys.argv[1]), int(sys.argv[2]))
