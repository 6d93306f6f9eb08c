"""The "Wheel design" tab: the calculator of thesis section 3.7 on a rover, a wheel and a snow.

Pick a rover and a snow preset (or type custom values; invalid ones turn red and are not used),
read the operating point at a slip, and look at the force-slip curves (thesis fig. 3.4) and the
width/radius design paths (fig. 3.7). Results follow the form after a short pause; the operating
point is solved on the GUI thread (about a millisecond), the curves on a worker thread. Every
number comes from :mod:`rover_tools.wheel_design`; the tab computes nothing itself.
"""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, QTimer, Signal
from PySide6.QtWidgets import (
    QComboBox,
    QFileDialog,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QScrollArea,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from alps_app.gui.common import (
    FloatLineEdit,
    TaskPanel,
    add_legend,
    export_curves_csv,
    export_plot_png,
    make_plot_widget,
    show_error,
)
from alps_app.gui.tabs.wheel_inputs import (
    BULLDOZING_LABELS,
    INTEGER_FIELDS,
    PRESSURE_KEYS,
    ROVER_FIELDS,
    SHEAR_KEYS,
    SNOW_FIELDS,
    WHEEL_TERRAIN_KEYS,
    FormError,
    Inputs,
    compute_curves,
)
from alps_app.gui.tabs.wheel_results import ResultsBox
from rover_tools.errors import RoverToolsError
from rover_tools.terramechanics import (
    Terrain,
    Wheel,
    list_presets,
    load_terrain,
    terrain_from_mapping,
)
from rover_tools.terramechanics.terrain import BULLDOZING_MODELS, SLIP_SINKAGE_MODELS
from rover_tools.wheel_design import (
    DesignPoint,
    Drivetrain,
    design_point,
    list_rovers,
    load_rover,
)

TITLE = "Wheel design"

DEBOUNCE_MS = 200
"""Pause after the last edit before the results are recomputed, ms."""


class WheelDesignTab(QWidget):
    """Form, results and plots of the wheel-design calculator.

    Signals
    -------
    resultsUpdated()
        Emitted after the operating point was recomputed (also when it could not be).
    """

    resultsUpdated = Signal()

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.fields: dict[str, FloatLineEdit] = {}
        self.result_labels: dict[str, QLabel] = {}
        self.point: DesignPoint | None = None
        self._drivetrain = Drivetrain()
        self._curves: dict[str, Any] = {}
        self._pending_curves = False
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(DEBOUNCE_MS)
        self._timer.timeout.connect(self.recompute)

        self.rover_combo = QComboBox()
        self.rover_combo.addItems(list_rovers())
        self.snow_combo = QComboBox()
        self.snow_combo.addItems(list_presets())
        self.pressure_combo = QComboBox()
        self.pressure_combo.addItems(list(PRESSURE_KEYS))
        self.shear_combo = QComboBox()
        self.shear_combo.addItems(list(SHEAR_KEYS))
        self.slip_sinkage_combo = QComboBox()
        self.slip_sinkage_combo.addItems(list(SLIP_SINKAGE_MODELS))
        self.bulldozing_combo = QComboBox()
        for model in BULLDOZING_MODELS:
            self.bulldozing_combo.addItem(BULLDOZING_LABELS[model], model)
        self.slip_edit = FloatLineEdit(0.25, -1.0, 1.0)
        self.message = QLabel()
        self.message.setWordWrap(True)
        self.tasks = TaskPanel()
        self.results = ResultsBox()
        self.result_labels = self.results.labels

        form = QVBoxLayout()
        form.addWidget(self._rover_box())
        form.addWidget(self._snow_box())
        form.addStretch(1)
        form_widget = QWidget()
        form_widget.setLayout(form)
        scroll = QScrollArea()
        scroll.setWidget(form_widget)
        scroll.setWidgetResizable(True)
        scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        bar = scroll.verticalScrollBar().sizeHint().width()
        scroll.setMinimumWidth(form_widget.sizeHint().width() + bar + 2 * scroll.frameWidth())

        self.slip_plot = make_plot_widget("Force-slip (fig. 3.4)", "slip", "", "force", "N")
        add_legend(self.slip_plot, offset=(-10, 90))
        self.torque_plot = make_plot_widget(
            "Design paths (fig. 3.7)", "sinkage", "m", "resistive torque", "Nm"
        )
        add_legend(self.torque_plot)
        self.torque_plot.getPlotItem().invertX(True)
        plots = QVBoxLayout()
        plots.addWidget(self.slip_plot)
        plots.addWidget(self.torque_plot)
        buttons = QHBoxLayout()
        for text, slot in (("Export PNG...", self.export_png), ("Export CSV...", self.export_csv)):
            button = QPushButton(text)
            button.clicked.connect(slot)
            buttons.addWidget(button)
        buttons.addStretch(1)
        buttons.addWidget(self.tasks)
        plots.addLayout(buttons)
        right = QWidget()
        right.setLayout(plots)

        middle = QVBoxLayout()
        middle.addWidget(self.results)
        middle.addWidget(self.message)
        middle.addStretch(1)
        middle_widget = QWidget()
        middle_widget.setLayout(middle)

        splitter = QSplitter()
        for widget in (scroll, middle_widget, right):
            splitter.addWidget(widget)
        splitter.setStretchFactor(2, 1)
        layout = QVBoxLayout(self)
        layout.addWidget(splitter)

        self.rover_combo.currentTextChanged.connect(self.load_rover_preset)
        self.snow_combo.currentTextChanged.connect(self.load_snow_preset)
        for combo in (self.pressure_combo, self.shear_combo, self.slip_sinkage_combo):
            combo.currentTextChanged.connect(self._models_changed)
        self.bulldozing_combo.currentIndexChanged.connect(self.schedule)
        self.slip_edit.textChanged.connect(self.schedule)
        self.tasks.busyChanged.connect(self._on_busy)

        self.rover_combo.setCurrentText("frostyboy")
        self.load_rover_preset(self.rover_combo.currentText())
        self.snow_combo.setCurrentText("poorly-bonded-low-stiffness")
        self.load_snow_preset(self.snow_combo.currentText())

    def _edit(self, key: str, minimum: float, maximum: float) -> FloatLineEdit:
        decimals = 0 if key in INTEGER_FIELDS else 6
        edit = FloatLineEdit(minimum, minimum, maximum, decimals=decimals)
        edit.textChanged.connect(self.schedule)
        self.fields[key] = edit
        return edit

    def _rover_box(self) -> QGroupBox:
        box = QGroupBox("Rover and wheel")
        layout = QFormLayout(box)
        layout.addRow("Preset", self.rover_combo)
        for key, label, low, high in ROVER_FIELDS:
            layout.addRow(label, self._edit(key, low, high))
        layout.addRow("Slip (eq. 5.3)", self.slip_edit)
        return box

    def _snow_box(self) -> QGroupBox:
        box = QGroupBox("Snow")
        layout = QFormLayout(box)
        open_button = QPushButton("Open terrain file...")
        open_button.clicked.connect(self.open_terrain_file)
        layout.addRow("Preset", self.snow_combo)
        layout.addRow("", open_button)
        layout.addRow("Pressure model", self.pressure_combo)
        layout.addRow("Shear model", self.shear_combo)
        self._snow_rows: dict[str, tuple[QLabel, FloatLineEdit]] = {}
        for key, label, low, high in SNOW_FIELDS:
            text = QLabel(label)
            layout.addRow(text, self._edit(key, low, high))
            self._snow_rows[key] = (text, self.fields[key])
        layout.addRow("Slip-sinkage", self.slip_sinkage_combo)
        layout.addRow("Bulldozing (eq. 3.14)", self.bulldozing_combo)
        return box

    def load_rover_preset(self, name: str) -> None:
        """Fill the rover fields from a rover preset."""
        if not name:
            return
        rover = load_rover(name)
        values = {
            "mass_kg": rover.mass_kg,
            "n_wheels": rover.n_wheels,
            "radius_m": rover.wheel.radius_m,
            "width_m": rover.wheel.width_m,
            "n_grousers": rover.wheel.n_grousers,
            "grouser_height_m": rover.wheel.grouser_height_m,
            "gear_ratio": rover.drivetrain.gear_ratio,
            "gearbox_efficiency": rover.drivetrain.gearbox_efficiency,
        }
        self._drivetrain = rover.drivetrain
        for key, value in values.items():
            self.fields[key].setValue(value)

    def load_snow_preset(self, name: str) -> None:
        """Fill the snow fields from a snow preset."""
        if name:
            self.set_terrain(load_terrain(name))

    def open_terrain_file(self) -> None:
        """Ask for a terrain TOML file and show its values."""
        path, _ = QFileDialog.getOpenFileName(self, "Open terrain", "", "Terrain (*.toml)")
        if path:
            self.open_terrain(Path(path))

    def open_terrain(self, path: Path) -> bool:
        """Show the terrain of a TOML file; False (after an error dialog) when it is unreadable."""
        try:
            terrain = load_terrain(path)
        except RoverToolsError as exc:
            show_error(self.window(), exc)
            return False
        self.set_terrain(terrain)
        return True

    def set_terrain(self, terrain: Terrain) -> None:
        """Show a terrain's values in the form."""
        self.pressure_combo.setCurrentText(terrain.pressure.model)
        self.shear_combo.setCurrentText(terrain.shear.model)
        wt = terrain.wheel_terrain
        self.slip_sinkage_combo.setCurrentText(wt.slip_sinkage)
        self.bulldozing_combo.setCurrentIndex(BULLDOZING_MODELS.index(wt.bulldozing_model))
        values = {
            **asdict(terrain.pressure),
            **asdict(terrain.shear),
            **{k: v for k, v in asdict(wt).items() if v is not None},
        }
        if wt.theta2_deg is None:
            self.message.setText("Terrain uses a sinkage ratio; theta_2 fixed at -15 deg here.")
            values["theta2_deg"] = -15.0
        for key, value in values.items():
            if key in self.fields:
                self.fields[key].setValue(value)
        self._models_changed()

    def _models_changed(self, *_: object) -> None:
        shown = set(PRESSURE_KEYS[self.pressure_combo.currentText()])
        shown |= set(SHEAR_KEYS[self.shear_combo.currentText()])
        hidden = {k for keys in (*PRESSURE_KEYS.values(), *SHEAR_KEYS.values()) for k in keys}
        for key, (label, edit) in self._snow_rows.items():
            visible = key in shown or key not in hidden
            label.setVisible(visible)
            edit.setVisible(visible)
        self.schedule()

    def schedule(self, *_: object) -> None:
        """Restart the debounce timer; the results follow once editing pauses."""
        self._timer.start()

    def inputs(self) -> Inputs:
        """The form as core objects; :class:`~rover_tools.errors.ParameterError` if invalid."""
        invalid = [k for k, e in self.fields.items() if self._needed(k) and e.value() is None]
        if self.slip_edit.value() is None:
            invalid.append("slip")
        if invalid:
            raise FormError(f"invalid value: {', '.join(invalid)}")
        v = {key: edit.value() for key, edit in self.fields.items() if self._needed(key)}
        pressure_model = self.pressure_combo.currentText()
        shear_model = self.shear_combo.currentText()
        document = {
            "name": self.snow_combo.currentText(),
            "pressure": {
                "model": pressure_model,
                **{k: v[k] for k in PRESSURE_KEYS[pressure_model]},
            },
            "shear": {"model": shear_model, **{k: v[k] for k in SHEAR_KEYS[shear_model]}},
            "wheel_terrain": {
                **{k: v[k] for k in WHEEL_TERRAIN_KEYS},
                "slip_sinkage": self.slip_sinkage_combo.currentText(),
                "bulldozing_model": self.bulldozing_combo.currentData(),
            },
        }
        try:
            terrain = terrain_from_mapping(document)
        except (KeyError, TypeError) as exc:
            raise FormError(f"invalid snow: {exc}") from None
        wheel = Wheel(
            v["radius_m"], v["width_m"], int(round(v["n_grousers"])), v["grouser_height_m"]
        )
        drivetrain = Drivetrain(
            v["gear_ratio"],
            v["gearbox_efficiency"],
            self._drivetrain.torque_constant_Nm_per_A,
            self._drivetrain.current_limit_A,
        )
        return Inputs(
            v["mass_kg"],
            int(round(v["n_wheels"])),
            wheel,
            drivetrain,
            terrain,
            self.slip_edit.value(),
        )

    def _needed(self, key: str) -> bool:
        for keys in (PRESSURE_KEYS, SHEAR_KEYS):
            owners = [model for model, names in keys.items() if key in names]
            combo = self.pressure_combo if keys is PRESSURE_KEYS else self.shear_combo
            if owners and combo.currentText() not in owners:
                return False
        return True

    def recompute(self) -> None:
        """Solve the operating point now and start the curves on a worker thread."""
        try:
            inputs = self.inputs()
            self.point = design_point(
                inputs.mass_kg,
                inputs.n_wheels,
                inputs.wheel,
                inputs.terrain,
                inputs.slip,
                inputs.drivetrain,
            )
        except RoverToolsError as exc:
            self.point = None
            self.message.setText(str(exc))
            self.message.setStyleSheet("color: #b00000;")
            self.results.show_point(None)
            self.resultsUpdated.emit()
            return
        self.message.setText("")
        self.message.setStyleSheet("")
        self.results.show_point(self.point)
        self.resultsUpdated.emit()
        self._start_curves(inputs)

    def _start_curves(self, inputs: Inputs) -> None:
        if self.tasks.busy:
            self._pending_curves = True
            return
        self.tasks.run(
            lambda task: compute_curves(inputs, task),
            self._show_curves,
            label="Curves",
            on_error=lambda exc: self.message.setText(f"curves: {exc}"),
        )

    def _on_busy(self, busy: bool) -> None:
        if not busy and self._pending_curves:
            self._pending_curves = False
            self.schedule()

    def _show_curves(self, result: dict[str, Any]) -> None:
        if not result:
            return
        self._curves = {}
        curve = result["curve"]
        self.slip_plot.clear()
        if curve.immobilized:
            self._mark_immobilized(self.slip_plot, curve.slip, "immobilized at every slip")
        else:
            for name, values, color in (
                ("drawbar pull [N]", curve.drawbar_pull_N, "b"),
                ("thrust [N]", curve.thrust_N, "g"),
            ):
                pen = pg.mkPen(color, width=2)
                self.slip_plot.plot(curve.slip, values, pen=pen, name=name, connect="finite")
                self._curves[f"{name} vs slip"] = (curve.slip, values)
            stuck = curve.status != "ok"
            if stuck.any():
                self._mark_immobilized(self.slip_plot, curve.slip[stuck], "immobilized")
        paths = result["paths"]
        self.torque_plot.clear()
        for name, index, color in (
            ("wider wheel", (0, slice(None), 0), "b"),
            ("larger radius", (0, 0, slice(None)), "r"),
        ):
            ok = paths.status[index] == "ok"
            if not ok.any():
                continue
            x, y = paths.sinkage_m[index][ok], paths.resistive_torque_Nm[index][ok]
            self.torque_plot.plot(
                x,
                y,
                pen=pg.mkPen(color, width=2),
                symbol="o",
                symbolSize=7,
                symbolPen=color,
                symbolBrush=color,
                name=name,
            )
            self._curves[f"{name}: torque [Nm] vs sinkage [m]"] = (x, y)

    @staticmethod
    def _mark_immobilized(plot: pg.PlotWidget, slips: np.ndarray, name: str) -> None:
        """Crosses on the slip axis where the wheel is immobilized (no forces to draw)."""
        plot.plot(
            slips,
            np.zeros(slips.size),
            pen=None,
            symbol="x",
            symbolSize=10,
            symbolPen=pg.mkPen("#b00000", width=2),
            symbolBrush="#b00000",
            name=name,
        )

    def export_png(self) -> None:
        path, _ = QFileDialog.getSaveFileName(self, "Export plots", "wheel_design.png", "*.png")
        if not path:
            return
        base = Path(path)
        try:
            export_plot_png(self.slip_plot, base.with_name(f"{base.stem}_slip.png"))
            export_plot_png(self.torque_plot, base.with_name(f"{base.stem}_paths.png"))
        except OSError as exc:
            show_error(self.window(), exc)

    def export_csv(self) -> None:
        path, _ = QFileDialog.getSaveFileName(self, "Export curves", "wheel_design.csv", "*.csv")
        if not path:
            return
        try:
            export_curves_csv(self._curves, path)
        except OSError as exc:
            show_error(self.window(), exc)


def create_tab(parent: QWidget | None = None) -> QWidget:
    """Build the "Wheel design" tab."""
    return WheelDesignTab(parent)
