"""The settings groups of the picking control panel: tracing parameters and display options."""

from __future__ import annotations

from typing import Any

import numpy as np
from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (
    QComboBox,
    QDoubleSpinBox,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QSpinBox,
    QToolButton,
    QWidget,
)
from superqt import QLabeledDoubleRangeSlider

from alps_app.gui import dialogs
from alps_app.gui.depth_control import DepthModelControl
from alps_app.gui.radargram_view import COLORMAPS
from alps_app.picking.tracer import DEFAULT_MODE, MODES

NHP_INFO = (
    "<b>Search window N</b> (samples): length of the trace segment compared between "
    "neighbouring traces by the ASDF cost (thesis eq. 2.1). Use a smaller N where layer slopes "
    "change quickly with depth.<br><br>"
    "<b>Shift window H</b> (samples): the layer may move by -H/2..H/2 samples from one trace "
    "to the next. Flat layers need a small H, undulating ones a larger H.<br><br>"
    "<b>Peak window P</b> (samples): the pick is the strongest return within P samples around "
    "the predicted position. Keep P small when layers are close together, so the tracer does "
    "not jump to a neighbour.<br><br>All three are even numbers and are kept per layer."
)


def even_spin_box(value: int, lo: int, hi: int, tip: str, parent: QWidget) -> QSpinBox:
    """A spin box of even numbers in ``[lo, hi]`` (the tracer uses N/2, H/2, P/2)."""
    spin = QSpinBox(parent)
    spin.setRange(lo, hi)
    spin.setSingleStep(2)
    spin.setValue(value + value % 2)
    spin.setToolTip(tip)
    return spin


class TracingSettings(QGroupBox):
    """The "Settings" group: search window N, shift window H, peak window P, tracer mode.

    Signals
    -------
    changed()
        N, H or P changed.
    """

    changed = Signal()

    def __init__(self, nhp: tuple[int, int, int], parent: QWidget | None = None) -> None:
        super().__init__("Settings", parent)
        n, h, p = nhp
        self.spin_n = even_spin_box(n, 2, 4000, "Search window N (samples)", self)
        self.spin_h = even_spin_box(h, 2, 400, "Shift window H (samples)", self)
        self.spin_p = even_spin_box(p, 2, 400, "Peak window P (samples)", self)
        self.combo_mode = QComboBox(self)
        self.combo_mode.addItems(list(MODES))
        self.combo_mode.setCurrentText(DEFAULT_MODE)
        self.combo_mode.setToolTip(
            "global (default): jump-free path through the whole file, picks on the raw peak; "
            "alps: the original ALPS algorithm (greedy, trace by trace)"
        )
        self.combo_polarity = QComboBox(self)
        self.combo_polarity.addItem("+", 1)
        self.combo_polarity.addItem("-", -1)
        self.combo_polarity.setToolTip(
            "Polarity the tracer follows and a click snaps to: + maxima, - minima"
        )
        info = QToolButton(self)
        info.setText("?")
        info.setToolTip("What are N, H and P?")
        info.clicked.connect(lambda: dialogs.inform(self, "Tracing parameters", NHP_INFO))
        form = QFormLayout(self)
        form.addRow("Search window N", self.spin_n)
        form.addRow("Shift window H", self.spin_h)
        form.addRow("Peak window P", self.spin_p)
        row = QHBoxLayout()
        row.addWidget(self.combo_mode, 1)
        row.addWidget(self.combo_polarity)
        row.addWidget(info)
        form.addRow("Tracer", row)
        for spin in (self.spin_n, self.spin_h, self.spin_p):
            spin.valueChanged.connect(lambda _v: self.changed.emit())

    def nhp(self) -> tuple[int, int, int]:
        """Search, shift and peak windows (samples)."""
        return self.spin_n.value(), self.spin_h.value(), self.spin_p.value()

    def parameters(self) -> dict[str, Any]:
        """Keyword arguments of a new layer: ``N``, ``H``, ``P``, the tracer ``mode`` and the
        ``polarity`` (+1 maxima, -1 minima)."""
        n, h, p = self.nhp()
        mode, polarity = self.combo_mode.currentText(), int(self.combo_polarity.currentData())
        return {"N": n, "H": h, "P": p, "mode": mode, "polarity": polarity}


class DisplaySettings(QGroupBox):
    """The "Display" group: colour map, axis units, permittivity and contrast.

    Signals
    -------
    colormapChanged(str)
    axesChanged(str, str)
        Horizontal (``"trace"``/``"distance"``) and vertical (``"sample"``/``"twtt"``/
        ``"depth"``) axis modes.
    permittivityChanged(float)
        Relative permittivity for the depth axis.
    levelsChanged(float, float)
        Amplitudes shown at the two ends of the colour map.
    """

    colormapChanged = Signal(str)
    axesChanged = Signal(str, str)
    permittivityChanged = Signal(float)
    levelsChanged = Signal(float, float)

    def __init__(self, colormap: str, parent: QWidget | None = None) -> None:
        super().__init__("Display", parent)
        self.combo_cmap = QComboBox(self)
        self.combo_cmap.addItems(list(COLORMAPS))
        self.combo_cmap.setCurrentText(colormap if colormap in COLORMAPS else "grey")
        self.combo_x = QComboBox(self)
        self.combo_x.addItem("Trace number", "trace")
        self.combo_x.addItem("Distance (km)", "distance")
        self.combo_y = QComboBox(self)
        self.combo_y.addItem("Sample", "sample")
        self.combo_y.addItem("Two-way time (ns)", "twtt")
        self.combo_y.addItem("Depth (m)", "depth")
        self.spin_eps = QDoubleSpinBox(self)
        self.spin_eps.setRange(1.0, 10.0)
        self.spin_eps.setDecimals(2)
        self.spin_eps.setSingleStep(0.05)
        self.spin_eps.setToolTip("Relative permittivity used to convert two-way time to depth")
        self.contrast = QLabeledDoubleRangeSlider(Qt.Orientation.Horizontal, self)
        self.contrast.setEdgeLabelMode(QLabeledDoubleRangeSlider.EdgeLabelMode.NoLabel)
        self.contrast.setToolTip("Amplitudes shown as black and white")
        form = QFormLayout(self)
        form.addRow("Colour map", self.combo_cmap)
        form.addRow("Horizontal", self.combo_x)
        form.addRow("Vertical", self.combo_y)
        self.depth_model = DepthModelControl(self)
        depth_row = QHBoxLayout()
        depth_row.addWidget(self.spin_eps)
        depth_row.addWidget(self.depth_model, 1)
        form.addRow("Permittivity", depth_row)
        form.addRow(QLabel("Contrast (amplitude range shown)", self))
        form.addRow(self.contrast)
        self.combo_cmap.currentTextChanged.connect(self.colormapChanged)
        self.combo_x.currentIndexChanged.connect(self._emit_axes)
        self.combo_y.currentIndexChanged.connect(self._emit_axes)
        self.spin_eps.valueChanged.connect(self.permittivityChanged)
        self.contrast.valueChanged.connect(lambda v: self.levelsChanged.emit(*v))

    def _emit_axes(self, _index: int) -> None:
        self.axesChanged.emit(*self.axis_modes())

    def axis_modes(self) -> tuple[str, str]:
        """The chosen horizontal and vertical axis modes."""
        return self.combo_x.currentData(), self.combo_y.currentData()

    def show_permittivity(self, value: float) -> None:
        """Display ``value`` without emitting ``permittivityChanged``."""
        self.spin_eps.blockSignals(True)
        self.spin_eps.setValue(value)
        self.spin_eps.blockSignals(False)

    def reset_contrast(self, data_range: tuple[float, float], levels: tuple[float, float]) -> None:
        """Set the slider's range to the data amplitudes and its handles to ``levels``."""
        lo, hi = min(data_range[0], levels[0]), max(data_range[1], levels[1])
        span = max(hi - lo, 1e-12)
        self.contrast.blockSignals(True)
        self.contrast.setDecimals(int(np.clip(3 - np.floor(np.log10(span)), 0, 6)))
        self.contrast.setRange(lo, hi)
        self.contrast.setSingleStep(span / 500)
        self.contrast.setValue(levels)
        self.contrast.blockSignals(False)
