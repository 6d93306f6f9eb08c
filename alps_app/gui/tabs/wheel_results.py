"""The operating-point panel of the "Wheel design" tab: the calculator's numbers and warnings.

Shows a :class:`~rover_tools.wheel_design.DesignPoint` as it is: counts as integers, "-" where
there is no value (an immobilized wheel has no forces), the status and the grouser check
highlighted when they are bad, and the point's warnings in bold red under the table.
"""

from __future__ import annotations

import math
from typing import Any

from PySide6.QtWidgets import QGridLayout, QGroupBox, QLabel, QVBoxLayout, QWidget

from rover_tools.wheel_design import DesignPoint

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
    ("bulldozing_model", "Bulldozing (eq. 3.14)", "", "{}"),
    ("status", "Status", "", "{}"),
)

BAD_STYLE = "color: #b00000; font-weight: bold;"


def format_result(key: str, value: Any) -> str:
    """The text the tab shows for one result (``-`` when there is none)."""
    fmt = next(f for k, _, _, f in RESULTS if k == key)
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    return fmt.format(value)


def is_bad(key: str, point: DesignPoint) -> bool:
    """Whether a result deserves emphasis (immobilized, negative pull, too few grousers)."""
    if key == "status":
        return point.status != "ok"
    if key == "drawbar_pull_N":
        return point.drawbar_pull_N < 0
    if key == "grousers_sufficient":
        return not point.grousers_sufficient
    return False


class ResultsBox(QGroupBox):
    """The table of an operating point and its warnings."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__("Operating point (per wheel)", parent)
        self.labels: dict[str, QLabel] = {}
        grid = QGridLayout()
        for row, (key, label, unit, _) in enumerate(RESULTS):
            value = QLabel("-")
            value.setObjectName(f"{key}_value")
            self.labels[key] = value
            grid.addWidget(QLabel(label), row, 0)
            grid.addWidget(value, row, 1)
            grid.addWidget(QLabel(unit), row, 2)
        self.warnings = QLabel()
        self.warnings.setObjectName("warnings")
        self.warnings.setWordWrap(True)
        self.warnings.setStyleSheet(BAD_STYLE)
        layout = QVBoxLayout(self)
        layout.addLayout(grid)
        layout.addWidget(self.warnings)

    def show_point(self, point: DesignPoint | None) -> None:
        """Show a point, or dashes and no warnings for None."""
        values = point.as_dict() if point is not None else {}
        for key, label in self.labels.items():
            label.setText(format_result(key, values.get(key)))
            label.setStyleSheet(BAD_STYLE if point is not None and is_bad(key, point) else "")
        lines = point.warnings if point is not None else ()
        self.warnings.setText("\n".join(f"Warning: {w}" for w in lines))
        self.warnings.setVisible(bool(lines))
