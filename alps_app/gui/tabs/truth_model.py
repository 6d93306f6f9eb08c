"""The "Truth model" tab: simulate a scenario of the four-wheel rover on variable snow.

Choose a shipped scenario (thesis figs 6.10-6.13, 7.3-7.6) or open a TOML file, edit its text,
and run it on a worker thread with progress and cancel. The plots show the velocity, wheel
speeds, torques, slips, sinkages, normal loads, the terrain under each wheel and the x-y track.
The run can be exported (PNG of the time series, rover-log CSV/HDF5) and sent to the IDeA
replay tab. Every number comes from :mod:`rover_tools.simulation`; the tab computes nothing.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PySide6.QtCore import Signal
from PySide6.QtGui import QFontDatabase
from PySide6.QtWidgets import (
    QComboBox,
    QFileDialog,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QPlainTextEdit,
    QPushButton,
    QSpinBox,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from alps_app.gui.common import (
    TaskPanel,
    colour_key,
    make_plot_widget,
    show_error,
)
from alps_app.progress import Task
from rover_tools.errors import RoverToolsError
from rover_tools.logio import write_log
from rover_tools.logs import WHEELS, RoverLog
from rover_tools.simulation import (
    Scenario,
    SimulationResult,
    plot_result,
    scenario_names,
    simulate,
)
from rover_tools.simulation.scenario import parse_scenario_text, scenario_file

TITLE = "Truth model"

DEFAULT_SCENARIO = "fig6_12"
"""Scenario selected when the tab opens: thesis fig. 6.12, an immobilization by excavation."""

WHEEL_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728")
"""Curve colour of each wheel, in ``fl, fr, rl, rr`` order."""

PLOTS = (
    ("velocity", "Velocity", "v_x", "m/s", "v_x", 1.0),
    ("wheel_speed", "Wheel speeds", "omega", "rad/s", "wheel_speed", 1.0),
    ("torque", "Torques", "T", "Nm", "torque", 1.0),
    ("slip", "Slips", "slip", "%", "slip", 100.0),
    ("sinkage", "Sinkages", "z", "m", "sinkage_m", 1.0),
    ("normal_load", "Normal loads", "N", "N", "normal_load_N", 1.0),
    ("terrain", "Terrain stiffness under each wheel", "k", "kPa/m", "k_kPa_per_m", 1.0),
)
"""(key, title, y label, y unit, result attribute, scale) of each time-series plot."""


class TruthModelTab(QWidget):
    """Scenario editor, run controls and the plots of the last run.

    Signals
    -------
    sendToReplay(object)
        The last run as a :class:`~rover_tools.logs.RoverLog` at the scenario's output rate,
        for the IDeA replay tab (the main window connects it).
    resultReady(object)
        The :class:`~rover_tools.simulation.SimulationResult` of a finished run.
    """

    sendToReplay = Signal(object)
    resultReady = Signal(object)

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.result: SimulationResult | None = None
        self.scenario: Scenario | None = None
        self._source = "editor"

        self.presets = QComboBox(self)
        self.presets.addItems(scenario_names())
        if DEFAULT_SCENARIO in scenario_names():
            self.presets.setCurrentText(DEFAULT_SCENARIO)
        self.presets.currentTextChanged.connect(self.load_preset)
        open_button = QPushButton("Open...", self)
        open_button.clicked.connect(self._open_file)
        self.seed = QSpinBox(self)
        self.seed.setRange(-1, 2**31 - 1)
        self.seed.setSpecialValueText("scenario's")
        self.seed.setValue(-1)
        self.editor = QPlainTextEdit(self)
        self.editor.setFont(QFontDatabase.systemFont(QFontDatabase.SystemFont.FixedFont))
        self.run_button = QPushButton("Run", self)
        self.run_button.clicked.connect(self.run)
        self.tasks = TaskPanel(self)
        self.tasks.busyChanged.connect(lambda busy: self.run_button.setEnabled(not busy))
        self.png_button = QPushButton("Export PNG...", self)
        self.png_button.clicked.connect(self._export_png)
        self.log_button = QPushButton("Export log...", self)
        self.log_button.clicked.connect(self._export_log)
        self.replay_button = QPushButton("Send to IDeA replay", self)
        self.replay_button.clicked.connect(self.send_to_replay)
        self.status = QLabel(self)
        for button in (self.png_button, self.log_button, self.replay_button):
            button.setEnabled(False)

        controls = QWidget(self)
        column = QVBoxLayout(controls)
        row = QHBoxLayout()
        row.addWidget(QLabel("Scenario", controls))
        row.addWidget(self.presets, 1)
        row.addWidget(open_button)
        column.addLayout(row)
        row = QHBoxLayout()
        row.addWidget(QLabel("Seed", controls))
        row.addWidget(self.seed, 1)
        row.addWidget(self.run_button)
        column.addLayout(row)
        column.addWidget(self.editor, 1)
        column.addWidget(self.tasks)
        column.addWidget(self.status)
        for button in (self.png_button, self.log_button, self.replay_button):
            column.addWidget(button)

        plots = QWidget(self)
        grid = QGridLayout(plots)
        key = colour_key(zip(WHEELS, WHEEL_COLOURS), "Wheels:", plots)
        grid.addWidget(key, 0, 0, 1, 2)
        self.plots = {}
        for n, (name, title, label, unit, _, _) in enumerate(PLOTS):
            plot = make_plot_widget(title, "t", "s", label, unit, parent=plots)
            grid.addWidget(plot, 1 + n // 2, n % 2)
            self.plots[name] = plot
        track = make_plot_widget("x-y track", "x", "m", "y", "m", parent=plots)
        track.setAspectLocked(True)
        grid.addWidget(track, 1 + len(PLOTS) // 2, len(PLOTS) % 2)
        self.plots["track"] = track

        splitter = QSplitter(self)
        splitter.addWidget(controls)
        splitter.addWidget(plots)
        splitter.setStretchFactor(1, 3)
        layout = QVBoxLayout(self)
        layout.addWidget(splitter)
        if self.presets.count():
            self.load_preset(self.presets.currentText())

    def load_preset(self, name: str) -> None:
        """Show a shipped scenario (or any scenario file) in the editor."""
        path = scenario_file(name)
        try:
            self.editor.setPlainText(path.read_text(encoding="utf-8"))
        except OSError as exc:
            show_error(self, exc)
            return
        self._source = str(path)

    def show_demo(self) -> bool:
        """Run the default thesis scenario (for ``alps --demo``); False if a run is going on."""
        if DEFAULT_SCENARIO in scenario_names():
            self.presets.setCurrentText(DEFAULT_SCENARIO)
        return self.run()

    def _open_file(self) -> None:
        path, _ = QFileDialog.getOpenFileName(self, "Open scenario", "", "Scenarios (*.toml)")
        if path:
            self.load_preset(path)

    def run(self) -> bool:
        """Parse the editor's scenario and simulate it on a worker thread."""
        try:
            scenario = parse_scenario_text(self.editor.toPlainText(), self._source)
        except RoverToolsError as exc:
            show_error(self, exc)
            return False
        seed = None if self.seed.value() < 0 else self.seed.value()

        def work(task: Task) -> SimulationResult:
            return simulate(scenario, seed=seed, task=task)

        self.scenario = scenario
        return self.tasks.run(work, self.show_result, label=f"Simulating {scenario.name}")

    def show_result(self, result: SimulationResult) -> None:
        """Plot a run."""
        self.result = result
        for key, _, _, _, attribute, scale in PLOTS:
            plot = self.plots[key]
            plot.clear()
            values = np.asarray(getattr(result, attribute)) * scale
            if values.ndim == 1:
                plot.plot(result.t, values, pen="k", name=key)
            else:
                for j, wheel in enumerate(WHEELS):
                    plot.plot(result.t, values[:, j], pen=WHEEL_COLOURS[j], name=wheel)
        self.plots["track"].clear()
        self.plots["track"].plot(result.x, result.y, pen="k", name="track")
        self.status.setText(result.outcome())
        for button in (self.png_button, self.log_button, self.replay_button):
            button.setEnabled(True)
        self.resultReady.emit(result)

    def rover_log(self) -> RoverLog | None:
        """The last run at the scenario's output rate, as a rover log."""
        if self.result is None or self.scenario is None:
            return None
        return self.result.at_rate(self.scenario.output_rate_Hz).to_rover_log()

    def send_to_replay(self) -> None:
        """Emit :attr:`sendToReplay` with the last run."""
        log = self.rover_log()
        if log is not None:
            self.sendToReplay.emit(log)

    def _export_png(self) -> None:
        if self.result is None:
            return
        path, _ = QFileDialog.getSaveFileName(self, "Export PNG", "run.png", "PNG (*.png)")
        if path:
            try:
                title = self.scenario.description if self.scenario else ""
                plot_result(self.result, path, title=title)
            except OSError as exc:
                show_error(self, exc)

    def _export_log(self) -> None:
        log = self.rover_log()
        if log is None:
            return
        path, _ = QFileDialog.getSaveFileName(
            self, "Export rover log", "run.csv", "Rover logs (*.csv *.h5)"
        )
        if path:
            try:
                write_log(Path(path), log)
            except (OSError, RoverToolsError) as exc:
                show_error(self, exc)


def create_tab(parent: QWidget | None = None) -> QWidget:
    """The "Truth model" tab."""
    return TruthModelTab(parent)
