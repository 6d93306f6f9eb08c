"""The settings groups of the picking control panel: tracing parameters and display options."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (
    QComboBox,
    QDoubleSpinBox,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QScrollArea,
    QSpinBox,
    QToolButton,
    QWidget,
)

from alps_app.gui import dialogs
from alps_app.gui.depth_control import DepthModelControl
from alps_app.gui.radargram_view import COLORMAPS
from alps_app.picking.tracer import DEFAULT_MODE, MODES
from alps_app.processing.display import BACKGROUNDS, GAINS, DisplayTransform, contrast_label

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


SIDE_PANEL_WIDTH = 330
"""Width (pixels) of the picking tab's control panel."""


def side_panel(panel: QWidget, parent: QWidget) -> QScrollArea:
    """``panel`` in a vertical scroll area, so every control stays reachable on a short
    screen (a 1366 x 768 field laptop)."""
    scroll = QScrollArea(parent)
    scroll.setWidget(panel)
    scroll.setWidgetResizable(True)
    scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
    scroll.setFrameShape(QScrollArea.Shape.NoFrame)
    scroll.setFixedWidth(SIDE_PANEL_WIDTH + scroll.verticalScrollBar().sizeHint().width())
    panel.setMaximumWidth(SIDE_PANEL_WIDTH)
    return scroll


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
    """The "Display" group: colour map, axis units, permittivity and the display transform.

    The display transform (background removal, display gain, contrast) changes only the
    picture, never the data the tracer sees (:mod:`alps_app.processing.display`).

    Signals
    -------
    colormapChanged(str)
    axesChanged(str, str)
        Horizontal (``"trace"``/``"distance"``) and vertical (``"sample"``/``"twtt"``/
        ``"depth"``) axis modes.
    permittivityChanged(float)
        Relative permittivity for the depth axis.
    transformChanged(object)
        The new :class:`~alps_app.processing.display.DisplayTransform`.
    """

    colormapChanged = Signal(str)
    axesChanged = Signal(str, str)
    permittivityChanged = Signal(float)
    transformChanged = Signal(object)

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
        self.combo_background = QComboBox(self)
        for key, label in BACKGROUNDS.items():
            self.combo_background.addItem(label, key)
        self.combo_background.setToolTip(
            "Display only: remove each trace's DC offset (median) or its running mean (dewow)"
        )
        self.combo_gain = QComboBox(self)
        for key, label in GAINS.items():
            self.combo_gain.addItem(label, key)
        self.combo_gain.setToolTip(
            "Display only: time-power gain t^p below the surface, or AGC over a window"
        )
        self.spin_gain = QDoubleSpinBox(self)
        self.spin_gain.setDecimals(1)
        self.combo_contrast = QComboBox(self)
        self.combo_contrast.addItem("± k std. dev.", "sigma")
        self.combo_contrast.addItem("percentile", "percentile")
        self.combo_contrast.setToolTip(
            "Black and white at k robust standard deviations, or at a percentile, "
            "of the data below the direct wave"
        )
        self.spin_clip = QDoubleSpinBox(self)
        self.spin_clip.setDecimals(1)
        self.levels_label = QLabel(self)
        self.levels_label.setWordWrap(True)
        form = QFormLayout(self)
        form.addRow("Colour map", self.combo_cmap)
        form.addRow("Horizontal", self.combo_x)
        form.addRow("Vertical", self.combo_y)
        self.depth_model = DepthModelControl(self)
        depth_row = QHBoxLayout()
        depth_row.addWidget(self.spin_eps)
        depth_row.addWidget(self.depth_model, 1)
        form.addRow("Permittivity", depth_row)
        form.addRow("Background", self.combo_background)
        gain_row = QHBoxLayout()
        gain_row.addWidget(self.combo_gain, 1)
        gain_row.addWidget(self.spin_gain)
        form.addRow("Gain", gain_row)
        contrast_row = QHBoxLayout()
        contrast_row.addWidget(self.combo_contrast, 1)
        contrast_row.addWidget(self.spin_clip)
        form.addRow("Contrast", contrast_row)
        form.addRow(self.levels_label)
        self._transform = DisplayTransform()
        self.show_transform(self._transform)
        self.combo_cmap.currentTextChanged.connect(self.colormapChanged)
        self.combo_x.currentIndexChanged.connect(self._emit_axes)
        self.combo_y.currentIndexChanged.connect(self._emit_axes)
        self.spin_eps.valueChanged.connect(self.permittivityChanged)
        for combo in (self.combo_background, self.combo_gain, self.combo_contrast):
            combo.currentIndexChanged.connect(self._on_edit)
        for spin in (self.spin_gain, self.spin_clip):
            spin.valueChanged.connect(self._on_edit)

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

    # --- the display transform ---------------------------------------------------------------
    def transform(self) -> DisplayTransform:
        """The display transform the widgets show."""
        return self._transform

    def show_transform(self, transform: DisplayTransform) -> None:
        """Show ``transform`` in the widgets without emitting ``transformChanged``."""
        widgets = (
            self.combo_background,
            self.combo_gain,
            self.combo_contrast,
            self.spin_gain,
            self.spin_clip,
        )
        for w in widgets:
            w.blockSignals(True)
        self.combo_background.setCurrentIndex(self.combo_background.findData(transform.background))
        self.combo_gain.setCurrentIndex(self.combo_gain.findData(transform.gain))
        self.combo_contrast.setCurrentIndex(self.combo_contrast.findData(transform.contrast))
        self._configure_spins(transform)
        for w in widgets:
            w.blockSignals(False)
        self._transform = transform

    def _configure_spins(self, t: DisplayTransform) -> None:
        if t.gain == "agc":
            self.spin_gain.setRange(1.0, 1000.0)
            self.spin_gain.setSuffix(" ns")
            self.spin_gain.setToolTip("AGC window, ns")
            self.spin_gain.setValue(t.agc_ns)
        else:
            self.spin_gain.setRange(0.0, 4.0)
            self.spin_gain.setSuffix("")
            self.spin_gain.setToolTip("Exponent p of the time-power gain t^p")
            self.spin_gain.setValue(t.tpow_exponent)
        self.spin_gain.setEnabled(t.gain != "none")
        if t.contrast == "sigma":
            self.spin_clip.setRange(0.1, 50.0)
            self.spin_clip.setSingleStep(0.5)
            self.spin_clip.setPrefix("± ")
            self.spin_clip.setSuffix(" σ")
        else:
            self.spin_clip.setRange(50.5, 100.0)
            self.spin_clip.setSingleStep(0.5)
            self.spin_clip.setPrefix("")
            self.spin_clip.setSuffix(" %")
        self.spin_clip.setValue(t.clip)

    def _on_edit(self, *_args: object) -> None:
        old = self._transform
        gain = self.combo_gain.currentData()
        contrast = self.combo_contrast.currentData()
        clip = self.spin_clip.value()
        if contrast != old.contrast:
            clip = DisplayTransform().clip if contrast == "sigma" else 99.0
        value = self.spin_gain.value()
        new = replace(
            old,
            background=self.combo_background.currentData(),
            gain=gain,
            contrast=contrast,
            clip=clip,
            agc_ns=value if gain == "agc" and old.gain == "agc" else old.agc_ns,
            tpow_exponent=value if gain == "tpow" and old.gain == "tpow" else old.tpow_exponent,
        )
        self.show_transform(new)
        if new != old:
            self.transformChanged.emit(new)

    def show_levels(self, levels: tuple[float, float]) -> None:
        """Say which amplitudes (after background removal and gain) end the colour map."""
        lo, hi = levels
        self.levels_label.setText(
            f"{contrast_label(self._transform)} of the data below the direct wave: "
            f"colour-map ends at {lo:.3g} and {hi:.3g}"
        )
