"""The "IDeA replay" tab: the immobilization detector over rover logs (thesis section 7.4).

Open one or many rover logs (recorded FrostyBoy events, CSV/HDF5 logs, runs written by the
truth-model simulator) or the shipped sample logs; each is replayed with
:func:`rover_tools.idea.replay` in a worker thread. The selected log is shown as the timeline
of thesis figure 7.2 (ground speed, each wheel's speed, torque and slip, ``xi`` per wheel and
the four pair values, event bounds in black and detections as dashed red lines); the table
lists the table 7.1 metrics of every log (from the detection that belongs to its immobilization,
the other detections as alarms). Plots export as PNG, the table as CSV. The tab only
displays what the core computes.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (
    QAbstractItemView,
    QFileDialog,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSpinBox,
    QSplitter,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from alps_app.gui.common import (
    FloatLineEdit,
    TaskPanel,
    colour_key,
    export_plot_png,
    show_error,
)
from alps_app.progress import Task
from alps_app.resources import sample_data_path
from rover_tools.errors import RoverToolsError
from rover_tools.idea import PAIRS, Replay, default_bank, load_bank, load_log, replay
from rover_tools.idea.bank import HypothesisBank
from rover_tools.idea.metrics import METRIC_KEYS, METRIC_LABELS
from rover_tools.idea.report import metrics_csv, write_text
from rover_tools.logs import WHEELS, RoverLog

log = logging.getLogger(__name__)

TITLE = "IDeA replay"

LOG_FILTER = "Rover logs (*.csv *.h5 *.hdf5 *.mat);;All files (*)"
BANK_FILTER = "Hypothesis bank (*.json)"
SAMPLE_LOGS = ("immobilization_run.csv", "commanded_stop.h5", "nominal_run.csv")
TABLE_COLUMNS = (
    ("log", "Log"),
    ("n", "Detections"),
    *((k, METRIC_LABELS[k]) for k in METRIC_KEYS if k != "detection_index"),
)
_WHEEL_PENS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728")
_PANELS = (
    ("v_x", "m/s"),
    ("wheel speed", "rad/s"),
    ("torque", "Nm"),
    ("slip", "%"),
    ("xi", ""),
    ("Xi (pairs)", ""),
)


def event_window(replayed: Replay, margin_s: float = 2.0) -> tuple[float, float] | None:
    """Time span [s] around a log's event bounds and detections, None when it has neither.

    The span reaches past the first and last mark by the larger of ``margin_s`` and the time
    between them, clipped to the log, so a long run opens on its immobilization (thesis fig 7.2).
    """
    lg = replayed.log
    marks = [float(lg.t[lg.events[e]]) for e in ("start", "stop") if e in lg.events]
    marks += [d.t_s for d in replayed.detections]
    if not marks:
        return None
    first, last = min(marks), max(marks)
    margin = max(margin_s, last - first)
    return max(float(lg.t[0]), first - margin), min(float(lg.t[-1]), last + margin)


def _cell(value: float | bool | None) -> str:
    if value is None:
        return ""
    return str(value) if isinstance(value, bool) else f"{value:.2f}"


def _load_and_replay(
    paths: Sequence[Path],
    bank: HypothesisBank,
    settings: dict,
    task: Task,
) -> tuple[list[tuple[str, Replay]], list[str]]:
    done, errors = [], []
    for i, path in enumerate(paths):
        if task.cancelled:
            break
        task.progress(i / max(len(paths), 1), f"Replaying {Path(path).name}")
        try:
            done.append((str(path), replay(load_log(path), bank, **settings)))
        except RoverToolsError as exc:
            errors.append(str(exc))
    return done, errors


class IdeaReplayTab(QWidget):
    """Replay the detector over logs; timeline plots, metrics table, exports.

    Signals
    -------
    statusMessage(str)
        A short status text for the main window.
    replayed()
        Emitted when a set of logs has been replayed and shown.
    """

    statusMessage = Signal(str)
    replayed = Signal()

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.bank = default_bank()
        self.replays: dict[str, Replay] = {}
        self.current: str | None = None
        self.detection_lines: list[pg.InfiniteLine] = []
        self.bound_lines: list[pg.InfiniteLine] = []
        self.task_panel = TaskPanel(self)
        self._build_ui()

    def _build_ui(self) -> None:
        controls = QVBoxLayout()
        for text, slot in (
            ("Open logs...", self.choose_logs),
            ("Sample logs", self.open_sample_logs),
            ("Hypothesis bank...", self.choose_bank),
        ):
            button = QPushButton(text, self)
            button.clicked.connect(slot)
            controls.addWidget(button)
        self.bank_label = QLabel(self)
        self.bank_label.setWordWrap(True)
        controls.addWidget(self.bank_label)

        box = QGroupBox("Detector", self)
        form = QFormLayout(box)
        self.edit_threshold = FloatLineEdit(0.0, -2.0, 2.0, parent=box)
        self.edit_gate = FloatLineEdit(1.0, 1e-3, 100.0, parent=box)
        self.edit_arm = FloatLineEdit(0.3, 0.0, 100.0, parent=box)
        self.spin_average = QSpinBox(box)
        self.spin_average.setRange(1, 20)
        form.addRow("Pair threshold", self.edit_threshold)
        form.addRow("Gate speed [m/s]", self.edit_gate)
        form.addRow("Arming speed [m/s]", self.edit_arm)
        form.addRow("Trailing average [samples]", self.spin_average)
        rerun = QPushButton("Replay again", box)
        rerun.clicked.connect(self.replay_again)
        form.addRow(rerun)
        controls.addWidget(box)

        for text, slot in (
            ("Export plots PNG...", self.choose_png),
            ("Export CSV...", self.choose_csv),
        ):
            button = QPushButton(text, self)
            button.clicked.connect(slot)
            controls.addWidget(button)
        controls.addStretch(1)
        controls.addWidget(self.task_panel)
        left = QWidget(self)
        left.setLayout(controls)
        left.setMaximumWidth(300)

        self.plots = pg.GraphicsLayoutWidget(self)
        self.plots.setBackground("w")
        self.panels: list[pg.PlotItem] = []
        for row, (name, unit) in enumerate(_PANELS):
            item = self.plots.addPlot(row=row, col=0)
            item.setLabel("left", name, units=unit or None, color="k")
            item.showGrid(x=True, y=True, alpha=0.2)
            item.setAutoVisible(y=True)
            for side in ("left", "bottom"):
                axis = item.getAxis(side)
                axis.setPen("k")
                axis.setTextPen("k")
                axis.enableAutoSIPrefix(False)
            item.getAxis("left").setWidth(70)
            item.showAxis("bottom", row == len(_PANELS) - 1)
            if self.panels:
                item.setXLink(self.panels[0])
            self.panels.append(item)
        self.panels[-1].setLabel("bottom", "t", units="s", color="k")

        self.table = QTableWidget(0, len(TABLE_COLUMNS), self)
        self.table.setHorizontalHeaderLabels([title for _, title in TABLE_COLUMNS])
        self.table.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.table.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.table.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.table.itemSelectionChanged.connect(self._on_selection)

        key = QWidget(self)
        key_row = QHBoxLayout(key)
        key_row.setContentsMargins(0, 0, 0, 0)
        key_row.addWidget(colour_key(zip(WHEELS, _WHEEL_PENS), "Wheels (rows 2-5):", key))
        key_row.addWidget(colour_key(zip(PAIRS, _WHEEL_PENS), "Pairs (Xi):", key))
        key_row.addWidget(colour_key([("bounds", "black"), ("detections", "red")], "", key))
        key_row.addStretch(1)
        timeline = QWidget(self)
        column = QVBoxLayout(timeline)
        column.setContentsMargins(0, 0, 0, 0)
        column.addWidget(key)
        column.addWidget(self.plots, 1)

        right = QSplitter(Qt.Orientation.Vertical, self)
        right.addWidget(timeline)
        right.addWidget(self.table)
        right.setStretchFactor(0, 5)
        right.setStretchFactor(1, 1)
        right.setSizes([800, 160])
        layout = QHBoxLayout(self)
        layout.addWidget(left)
        layout.addWidget(right, 1)
        self._show_bank()

    def settings(self) -> dict:
        """Detector settings from the controls (invalid fields keep their defaults)."""
        values = {
            "threshold": self.edit_threshold.value(),
            "gate_speed": self.edit_gate.value(),
            "arm_speed": self.edit_arm.value(),
            "average": self.spin_average.value(),
        }
        return {k: v for k, v in values.items() if v is not None}

    def choose_logs(self) -> None:
        """Ask for log files and replay them."""
        paths, _ = QFileDialog.getOpenFileNames(self, "Open rover logs", "", LOG_FILTER)
        if paths:
            self.open_paths([Path(p) for p in paths])

    def open_sample_logs(self) -> bool:
        """Replay the shipped sample logs."""
        return self.open_paths([sample_data_path("rover_logs", name) for name in SAMPLE_LOGS])

    def show_demo(self) -> bool:
        """Replay the sample logs, the immobilization run shown (for ``alps --demo``)."""
        return self.open_sample_logs()

    def open_paths(self, paths: Sequence[Path]) -> bool:
        """Load and replay logs in a worker thread; False when another task is running."""
        paths = [Path(p) for p in paths]
        bank, settings = self.bank, self.settings()

        def work(task: Task):
            return _load_and_replay(paths, bank, settings, task)

        return self.task_panel.run(work, self._on_replayed, label="Replaying")

    def add_log(self, rover_log: RoverLog, name: str | None = None) -> Replay:
        """Replay a log held in memory (a simulated run) and show it."""
        key = name or rover_log.source or f"run {len(self.replays) + 1}"
        result = replay(rover_log, self.bank, **self.settings())
        self._on_replayed(([(key, result)], []))
        return result

    def replay_again(self) -> None:
        """Replay every loaded log with the current bank and settings."""
        try:
            self.replays = {
                name: replay(r.log, self.bank, **self.settings())
                for name, r in self.replays.items()
            }
        except RoverToolsError as exc:
            show_error(self.window(), exc)
            return
        self._refresh(self.current)

    def choose_bank(self) -> None:
        """Ask for a hypothesis bank file and replay the logs with it."""
        path, _ = QFileDialog.getOpenFileName(self, "Hypothesis bank", "", BANK_FILTER)
        if path:
            self.set_bank_file(Path(path))

    def set_bank_file(self, path: Path) -> bool:
        """Use the bank of ``path``; False (after an error dialog) when it cannot be read."""
        try:
            self.bank = load_bank(path)
        except RoverToolsError as exc:
            show_error(self.window(), exc)
            return False
        self._show_bank()
        self.replay_again()
        return True

    def choose_png(self) -> None:
        """Ask for a PNG file and export the plots."""
        path, _ = QFileDialog.getSaveFileName(
            self, "Export plots", "idea_replay.png", "PNG (*.png)"
        )
        if path:
            self.export_png(Path(path))

    def choose_csv(self) -> None:
        """Ask for a CSV file and export the metrics table."""
        path, _ = QFileDialog.getSaveFileName(
            self, "Export metrics", "idea_metrics.csv", "CSV (*.csv)"
        )
        if path:
            self.export_csv(Path(path))

    def export_png(self, path: Path) -> Path:
        """Write the timeline plots as PNG."""
        return export_plot_png(self.plots, path)

    def export_csv(self, path: Path) -> Path:
        """Write the metrics of every log (layout of ``rover-tools idea replay --csv``)."""
        return write_text(path, metrics_csv(list(self.replays.values()), list(self.replays)))

    def _show_bank(self) -> None:
        b = self.bank
        self.bank_label.setText(
            f"Bank: {b.name or 'unnamed'} ({b.n_nominal} nominal, "
            f"{b.n_immobilization} immobilization)"
        )

    def _on_replayed(self, result: tuple[list[tuple[str, Replay]], list[str]]) -> None:
        done, errors = result
        for name, r in done:
            self.replays[name] = r
        if errors:
            show_error(self.window(), "\n".join(errors))
        if done:
            self._refresh(done[0][0])
            n = sum(len(r.detections) for _, r in done)
            self.statusMessage.emit(f"IDeA: {len(done)} log(s) replayed, {n} detection(s)")
        self.replayed.emit()

    def _refresh(self, select: str | None) -> None:
        names = list(self.replays)
        self.table.blockSignals(True)
        self.table.setRowCount(len(names))
        for row, name in enumerate(names):
            r = self.replays[name]
            metrics = r.metrics.as_dict()
            for col, (key, _) in enumerate(TABLE_COLUMNS):
                if key == "log":
                    text = Path(name).name
                elif key == "n":
                    text = str(len(r.detections))
                elif key == "alarms":
                    text = ", ".join(f"{a.index} @ {a.v_mps:.2f}" for a in r.metrics.alarms)
                else:
                    text = _cell(metrics[key])
                item = QTableWidgetItem(text)
                item.setToolTip(name)
                self.table.setItem(row, col, item)
        self.table.blockSignals(False)
        self.table.resizeColumnsToContents()
        if select in self.replays:
            self.table.selectRow(names.index(select))
            self.show_replay(select)

    def _on_selection(self) -> None:
        rows = self.table.selectionModel().selectedRows()
        if rows:
            self.show_replay(list(self.replays)[rows[0].row()])

    def show_replay(self, name: str) -> None:
        """Draw the timeline of one replayed log."""
        r = self.replays[name]
        self.current = name
        lg = r.log
        for item in self.panels:
            item.clear()
        self.panels[0].plot(lg.t, lg.v_x, pen=pg.mkPen("k", width=1.5), name="v_x")
        for panel, data in zip(self.panels[1:5], (lg.wheel_speed, lg.torque, 100 * lg.slip, r.xi)):
            for w, wheel in enumerate(WHEELS):
                panel.plot(lg.t, np.nan_to_num(data[:, w]), pen=_WHEEL_PENS[w], name=wheel)
        for p, pair in enumerate(PAIRS):
            self.panels[5].plot(lg.t, r.pairs[:, p], pen=_WHEEL_PENS[p], name=pair)
        self.panels[5].addLine(y=r.settings.threshold, pen=pg.mkPen("#888888"))
        self.bound_lines, self.detection_lines = [], []
        for panel in self.panels:
            for event in ("start", "stop"):
                if event in lg.events:
                    line = pg.InfiniteLine(lg.t[lg.events[event]], pen=pg.mkPen("k", width=3))
                    panel.addItem(line)
                    self.bound_lines.append(line)
            for det in r.detections:
                pen = pg.mkPen("r", width=1.5, style=Qt.PenStyle.DashLine)
                line = pg.InfiniteLine(det.t_s, pen=pen)
                panel.addItem(line)
                self.detection_lines.append(line)
        self.panels[0].setTitle(Path(name).name, color="k")
        window = event_window(r)
        if window is None:
            self.panels[0].enableAutoRange(x=True)
        else:
            self.panels[0].setXRange(*window, padding=0.02)

    def detection_times(self) -> list[float]:
        """Times [s] of the detection markers drawn in the top panel."""
        per_panel = len(self.detection_lines) // len(self.panels)
        return [line.value() for line in self.detection_lines[:per_panel]]


def create_tab(parent: QWidget | None = None) -> QWidget:
    """Build the "IDeA replay" tab."""
    return IdeaReplayTab(parent)
