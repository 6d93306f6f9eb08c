"""The "Wheel design" tab: the calculator of thesis section 3.7 on a rover, a wheel and a snow.

Pick a rover and a snow preset (or type custom values; invalid ones turn red and are not used),
read the operating point at a slip, and look at the force-slip curves (thesis fig. 3.4) and the
width/radius design paths (fig. 3.7). Results follow the form after a short pause; the operating
point is solved on the GUI thread (about a millisecond), the curves on a worker thread. Every
number comes from :mod:`rover_tools.wheel_design`; the tab computes nothing itself.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, QTimer, Signal
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QFileDialog,
    QFormLayout,
    QGridLayout,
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
from alps_app.progress import Task
from rover_tools.errors import RoverToolsError
from rover_tools.terramechanics import (
    Bekker,
    PoorlyBonded,
    PrestonThomas,
    Terrain,
    WellBonded,
    Wheel,
    WheelTerrain,
    list_presets,
    load_terrain,
)
from rover_tools.terramechanics.terrain import SLIP_SINKAGE_MODELS
from rover_tools.wheel_design import (
    DesignPoint,
    Drivetrain,
    design_point,
    list_rovers,
    load_rover,
    slip_curve,
    sweep,
    wheel_load_N,
)

TITLE = "Wheel design"

DEBOUNCE_MS = 200
"""Pause after the last edit before the results are recomputed, ms."""

CURVE_SLIPS = np.linspace(0.0, 1.0, 26)
SWEEP_POINTS = 12

# (key, label with unit, minimum, maximum)
ROVER_FIELDS = (
    ("mass_kg", "Mass [kg]", 1.0, 1e4),
    ("n_wheels", "Wheels", 1.0, 16.0),
    ("radius_m", "Wheel radius [m]", 0.02, 3.0),
    ("width_m", "Wheel width [m]", 0.01, 3.0),
    ("n_grousers", "Grousers", 0.0, 500.0),
    ("grouser_height_m", "Grouser height [m]", 0.0, 0.5),
    ("gear_ratio", "Gear ratio", 1e-3, 1e4),
    ("gearbox_efficiency", "Gearbox efficiency", 1e-3, 1.0),
)
SNOW_FIELDS = (
    ("k_kPa_per_m", "k [kPa/m]", 1e-3, 1e5),
    ("zm_m", "z_m [m]", 1e-3, 10.0),
    ("kc", "k_c [kN/m^(n+1)]", 0.0, 1e5),
    ("kphi", "k_phi [kN/m^(n+2)]", 0.0, 1e6),
    ("n", "n", 0.01, 10.0),
    ("c_kPa", "Cohesion c [kPa]", 0.0, 1e3),
    ("phi_deg", "Friction angle phi [deg]", 0.0, 89.0),
    ("Ks_m", "K_s [m]", 1e-5, 10.0),
    ("Kw_m", "K_w [m]", 1e-5, 10.0),
    ("Kr", "K_r", 1e-3, 1.0),
    ("c1", "c_1", -5.0, 5.0),
    ("c2", "c_2", -5.0, 5.0),
    ("theta2_deg", "theta_2 [deg]", -89.0, 0.0),
    ("S", "Slip-sinkage S", 0.0, 10.0),
    ("gamma_kN_per_m3", "gamma [kN/m^3]", 0.0, 100.0),
)
PRESSURE_KEYS = {"preston-thomas": ("k_kPa_per_m", "zm_m"), "bekker": ("kc", "kphi", "n")}
SHEAR_KEYS = {"poorly-bonded": ("Ks_m",), "well-bonded": ("Kw_m", "Kr")}
RESULTS = (
    ("normal_load_N", "Load per wheel", "N", "{:.1f}"),
    ("sinkage_m", "Sinkage", "m", "{:.4f}"),
    ("static_sinkage_m", "Static sinkage", "m", "{:.4f}"),
    ("compaction_resistance_N", "Compaction resistance", "N", "{:.2f}"),
    ("bulldozing_resistance_N", "Bulldozing resistance", "N", "{:.2f}"),
    ("thrust_N", "Gross thrust", "N", "{:.2f}"),
    ("drawbar_pull_N", "Drawbar pull", "N", "{:.2f}"),
    ("resistive_torque_Nm", "Resistive torque", "Nm", "{:.2f}"),
    ("mobility_efficiency", "Mobility efficiency", "N/Nm", "{:.3f}"),
    ("traction_coefficient", "Traction coefficient", "", "{:.3f}"),
    ("motor_torque_Nm", "Motor torque", "Nm", "{:.3f}"),
    ("motor_current_A", "Motor current", "A", "{:.2f}"),
    ("theta1_rad", "theta_1", "rad", "{:.4f}"),
    ("thetam_rad", "theta_m", "rad", "{:.4f}"),
    ("theta2_rad", "theta_2", "rad", "{:.4f}"),
    ("grousers_required", "Grousers required (eq. 3.16)", "", "{:.1f}"),
    ("grousers_sufficient", "Grousers sufficient", "", "{}"),
    ("status", "Status", "", "{}"),
)


def format_result(key: str, value: Any) -> str:
    """The text the tab shows for one result (``-`` when there is none)."""
    fmt = next(f for k, _, _, f in RESULTS if k == key)
    if value is None:
        return "-"
    return fmt.format(value)


class FormError(RoverToolsError):
    """A field of the form holds an invalid value."""


@dataclass(frozen=True)
class Inputs:
    """The form's values as core objects."""

    mass_kg: float
    n_wheels: int
    wheel: Wheel
    drivetrain: Drivetrain
    terrain: Terrain
    slip: float


def compute_curves(inputs: Inputs, task: Task) -> dict[str, Any]:
    """Force-slip curve and width/radius design paths for the current inputs (worker thread)."""
    load = wheel_load_N(inputs.mass_kg, inputs.n_wheels)
    task.progress(0.1, "Force-slip curve")
    curve = slip_curve(inputs.wheel, inputs.terrain, load, CURVE_SLIPS)
    if task.cancelled:
        return {}
    task.progress(0.5, "Design paths")
    b, r = inputs.wheel.width_m, inputs.wheel.radius_m
    widths = np.linspace(b, b + 0.4, SWEEP_POINTS)
    radii = np.linspace(r, r + 0.3, SWEEP_POINTS)
    paths = sweep(inputs.terrain, widths, radii, [inputs.mass_kg], inputs.slip, inputs.n_wheels)
    return {"curve": curve, "paths": paths}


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
        self._torque_constant: float | None = None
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
        self.bulldozing_check = QCheckBox("Bulldozing (eq. 3.14)")
        self.slip_edit = FloatLineEdit(0.25, -1.0, 1.0)
        self.message = QLabel()
        self.message.setWordWrap(True)
        self.tasks = TaskPanel()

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
        middle.addWidget(self._results_box())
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
        self.bulldozing_check.toggled.connect(self.schedule)
        self.slip_edit.textChanged.connect(self.schedule)
        self.tasks.busyChanged.connect(self._on_busy)

        self.rover_combo.setCurrentText("frostyboy")
        self.load_rover_preset(self.rover_combo.currentText())
        self.snow_combo.setCurrentText("poorly-bonded-low-stiffness")
        self.load_snow_preset(self.snow_combo.currentText())

    def _edit(self, key: str, minimum: float, maximum: float) -> FloatLineEdit:
        edit = FloatLineEdit(minimum, minimum, maximum)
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
        layout.addRow("", self.bulldozing_check)
        return box

    def _results_box(self) -> QGroupBox:
        box = QGroupBox("Operating point (per wheel)")
        grid = QGridLayout(box)
        for row, (key, label, unit, _) in enumerate(RESULTS):
            value = QLabel("-")
            value.setObjectName(f"{key}_value")
            self.result_labels[key] = value
            grid.addWidget(QLabel(label), row, 0)
            grid.addWidget(value, row, 1)
            grid.addWidget(QLabel(unit), row, 2)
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
        self._torque_constant = rover.drivetrain.torque_constant_Nm_per_A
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
        self.bulldozing_check.setChecked(wt.bulldozing)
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
        pressure = (
            PrestonThomas(v["k_kPa_per_m"], v["zm_m"])
            if pressure_model == "preston-thomas"
            else Bekker(v["kc"], v["kphi"], v["n"])
        )
        shear = (
            PoorlyBonded(v["c_kPa"], v["phi_deg"], v["Ks_m"])
            if shear_model == "poorly-bonded"
            else WellBonded(v["c_kPa"], v["phi_deg"], v["Kw_m"], v["Kr"])
        )
        wheel_terrain = WheelTerrain(
            c1=v["c1"],
            c2=v["c2"],
            theta2_deg=v["theta2_deg"],
            slip_sinkage=self.slip_sinkage_combo.currentText(),
            S=v["S"],
            gamma_kN_per_m3=v["gamma_kN_per_m3"],
            bulldozing=self.bulldozing_check.isChecked(),
        )
        wheel = Wheel(
            v["radius_m"], v["width_m"], int(round(v["n_grousers"])), v["grouser_height_m"]
        )
        drivetrain = Drivetrain(v["gear_ratio"], v["gearbox_efficiency"], self._torque_constant)
        terrain = Terrain(pressure, shear, wheel_terrain, name=self.snow_combo.currentText())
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
            for label in self.result_labels.values():
                label.setText("-")
            self.resultsUpdated.emit()
            return
        self.message.setText("")
        self.message.setStyleSheet("")
        values = self.point.as_dict()
        for key, label in self.result_labels.items():
            label.setText(format_result(key, values[key]))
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
        ok = curve.status == "ok"
        self.slip_plot.clear()
        for name, values, color in (
            ("drawbar pull [N]", curve.drawbar_pull_N, "b"),
            ("thrust [N]", curve.thrust_N, "g"),
        ):
            self.slip_plot.plot(curve.slip[ok], values[ok], pen=pg.mkPen(color, width=2), name=name)
            self._curves[f"{name} vs slip"] = (curve.slip[ok], values[ok])
        paths = result["paths"]
        self.torque_plot.clear()
        for name, index, color in (
            ("wider wheel", (0, slice(None), 0), "b"),
            ("larger radius", (0, 0, slice(None)), "r"),
        ):
            ok = paths.status[index] == "ok"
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
