"""The "Validation" tab: the wheel-design calculator against rover logs, per bulldozing model.

Open rover logs (the FrostyBoy events, or any log with slips), pick the snow and the rover, and
compare the model with the logged torque, drawbar pull, slip and speed at the logged operating
points (:mod:`rover_tools.wheel_design.validation`, the same as ``rover-tools validate``). The
table gives each bulldozing model's residuals and names the one the logs support; the plots show
torque and drawbar pull against slip. PNG and CSV exports write the command's files.
"""

from __future__ import annotations

from pathlib import Path

import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QComboBox,
    QFileDialog,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from alps_app.gui.common import TaskPanel, add_legend, make_plot_widget, show_error
from alps_app.progress import Task
from rover_tools.errors import RoverToolsError
from rover_tools.terramechanics import list_presets, load_terrain
from rover_tools.wheel_design import list_rovers, load_rover
from rover_tools.wheel_design.validation import INVERSION_SLIPS, Validation, validate

TITLE = "Validation"

COLUMNS = (
    "Bulldozing model",
    "Pull at cruise [N]",
    "Torque at cruise [Nm]",
    "RMS pull [N]",
    "RMS torque [Nm]",
    "RMS slip [%]",
    "RMS speed [m/s]",
)
COLOURS = {"thesis-code": "#1f77b4", "si": "#d62728", "none": "#2ca02c"}


class ValidationTab(QWidget):
    """Logs, settings, the residual table and the two plots of a validation."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.paths: list[Path] = []
        self.result: Validation | None = None
        self.snow_combo = QComboBox()
        self.snow_combo.addItems(list_presets())
        self.snow_combo.setCurrentText("simulation")
        self.rover_combo = QComboBox()
        self.rover_combo.addItems(list_rovers())
        self.rover_combo.setCurrentText("frostyboy")
        self.summary = QLabel("Open rover logs to compare the calculator with them.")
        self.summary.setWordWrap(True)
        self.table = QTableWidget(0, len(COLUMNS))
        self.table.setHorizontalHeaderLabels(COLUMNS)
        self.table.verticalHeader().setVisible(False)
        self.tasks = TaskPanel()
        self.torque_plot = make_plot_widget("Torque (eq. 3.13)", "slip", "%", "wheel torque", "Nm")
        add_legend(self.torque_plot)
        self.pull_plot = make_plot_widget("Drawbar pull", "slip", "%", "drawbar pull", "N")
        add_legend(self.pull_plot)

        bar = QHBoxLayout()
        for text, slot in (
            ("Open logs...", self.open_logs),
            ("Export PNG...", self.export_png),
            ("Export CSV...", self.export_csv),
        ):
            button = QPushButton(text)
            button.clicked.connect(slot)
            bar.addWidget(button)
        bar.addWidget(QLabel("Snow"))
        bar.addWidget(self.snow_combo)
        bar.addWidget(QLabel("Rover"))
        bar.addWidget(self.rover_combo)
        bar.addStretch(1)
        bar.addWidget(self.tasks)
        plots = QHBoxLayout()
        plots.addWidget(self.torque_plot)
        plots.addWidget(self.pull_plot)
        layout = QVBoxLayout(self)
        layout.addLayout(bar)
        layout.addWidget(self.summary)
        layout.addWidget(self.table)
        layout.addLayout(plots, 1)
        self.snow_combo.currentTextChanged.connect(self.run)
        self.rover_combo.currentTextChanged.connect(self.run)

    def open_logs(self) -> None:
        """Ask for rover log files and validate against them."""
        names, _ = QFileDialog.getOpenFileNames(
            self, "Open rover logs", "", "Rover logs (*.mat *.csv *.h5 *.hdf5)"
        )
        if names:
            self.set_logs([Path(n) for n in names])

    def set_logs(self, paths: list[Path]) -> None:
        """Validate against these log files."""
        self.paths = list(paths)
        self.run()

    def run(self, *_: object) -> None:
        """Start the validation of the current logs and settings on a worker thread."""
        if not self.paths:
            return
        paths, snow, rover = (
            list(self.paths),
            self.snow_combo.currentText(),
            self.rover_combo.currentText(),
        )

        def work(task: Task) -> Validation:
            from rover_tools.logio import read_log

            logs = []
            for n, path in enumerate(paths):
                task.progress(n / (len(paths) + 1), f"Reading {path.name}")
                logs.append(read_log(path))
            task.progress(len(paths) / (len(paths) + 1), "Solving the wheel")
            return validate(logs, load_terrain(snow), load_rover(rover))

        self.tasks.run(work, self.show_result, label="Validation", on_error=self._failed)

    def _failed(self, exc: BaseException) -> None:
        self.result = None
        self.summary.setText(f"Validation failed: {exc}")
        self.summary.setStyleSheet("color: #b00000; font-weight: bold;")
        if not isinstance(exc, RoverToolsError | OSError):
            show_error(self.window(), exc)

    def show_result(self, result: Validation) -> None:
        """Fill the table and the plots from a validation."""
        self.result = result
        log = result.logged
        low, high = log.cruise_torque_iqr_Nm
        self.summary.setStyleSheet("")
        self.summary.setText(
            f"{log.all_slip.size} wheel samples of {log.n_logs} logs cruising above 1 m/s: "
            f"median slip {100 * log.cruise_slip:.1f} %, torque {log.cruise_torque_Nm:.1f} Nm "
            f"(IQR {low:.1f}-{high:.1f}), speed {log.cruise_speed_m_s:.2f} m/s. Supported by "
            f"the logs: <b>{result.supported_model}</b> (smallest drawbar-pull residual of a "
            "rover cruising without a tow; torque, slip and speed do not depend on bulldozing)."
        )
        self.table.setRowCount(len(result.models))
        for row, model in enumerate(result.models):
            rms = result.rms(model.bulldozing_model)
            cells = (
                model.bulldozing_model,
                f"{model.cruise_drawbar_pull_N:.1f}",
                f"{model.cruise_torque_Nm:.1f}",
                f"{rms['drawbar_pull_N']:.1f}",
                f"{rms['torque_Nm']:.1f}",
                f"{100 * rms['slip']:.1f}",
                f"{rms['speed_m_s']:.2f}",
            )
            for column, text in enumerate(cells):
                item = QTableWidgetItem(text)
                item.setFlags(item.flags() & ~Qt.ItemFlag.ItemIsEditable)
                if model.bulldozing_model == result.supported_model:
                    font = item.font()
                    font.setBold(True)
                    item.setFont(font)
                self.table.setItem(row, column, item)
        self.table.resizeColumnsToContents()
        self._plot(result)

    def _plot(self, result: Validation) -> None:
        log = result.logged
        self.torque_plot.clear()
        self.torque_plot.addItem(
            pg.ErrorBarItem(
                x=100 * log.slip,
                y=log.torque_Nm,
                top=log.torque_q75_Nm - log.torque_Nm,
                bottom=log.torque_Nm - log.torque_q25_Nm,
                beam=0.8,
                pen="k",
            )
        )
        self.torque_plot.plot(
            100 * log.slip,
            log.torque_Nm,
            pen=None,
            symbol="o",
            symbolBrush="k",
            name="logged median and IQR",
        )
        slips = 100 * INVERSION_SLIPS
        shown = (slips >= -10) & (slips <= 60)
        model = result.models[0]
        self.torque_plot.plot(
            slips[shown],
            model.curve_torque_Nm[shown],
            pen=pg.mkPen("#9467bd", width=2),
            name="model",
        )
        self.pull_plot.clear()
        self.pull_plot.plot([-10, 60], [0, 0], pen=pg.mkPen("k", width=2), name="logged: no tow")
        for model in result.models:
            colour = COLOURS.get(model.bulldozing_model, "#7f7f7f")
            self.pull_plot.plot(
                slips[shown],
                model.curve_drawbar_pull_N[shown],
                pen=pg.mkPen(colour, width=2),
                name=f"bulldozing {model.bulldozing_model}",
            )
            self.pull_plot.plot(
                100 * log.slip, model.drawbar_pull_N, pen=None, symbol="o", symbolBrush=colour
            )

    def export_png(self) -> None:
        """Write the validation figure (as ``rover-tools validate --plot``)."""
        if self.result is None:
            return
        path, _ = QFileDialog.getSaveFileName(self, "Export figure", "validation.png", "*.png")
        if path:
            from rover_tools.wheel_design.validation_plot import plot_validation

            try:
                plot_validation(self.result, path)
            except OSError as exc:
                show_error(self.window(), exc)

    def export_csv(self) -> None:
        """Write the operating points and residuals (as ``rover-tools validate --csv``)."""
        if self.result is None:
            return
        path, _ = QFileDialog.getSaveFileName(self, "Export table", "validation.csv", "*.csv")
        if path:
            try:
                self.result.to_csv(path)
            except OSError as exc:
                show_error(self.window(), exc)


def create_tab(parent: QWidget | None = None) -> QWidget:
    """Build the "Validation" tab."""
    return ValidationTab(parent)
