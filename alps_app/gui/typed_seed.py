"""Seed a layer at a typed depth or two-way time (an ice-core tie), under the layer table.

The row of the typed depth (m, through the session's depth model) or two-way time (ns), both
below the surface of the chosen trace as the axes and the read-out count them, is snapped to the
strongest reflector of the Settings' polarity within a few samples and traced like a click
(:func:`alps_app.picking.seeding.typed_seed`, then
:class:`~alps_app.picking.commands.AddLayer`, one undoable step, traced in a worker on a large
file: :mod:`alps_app.gui.new_layers`).
"""

from __future__ import annotations

from typing import Any, Protocol

from PySide6.QtWidgets import (
    QComboBox,
    QDoubleSpinBox,
    QGridLayout,
    QLabel,
    QPushButton,
    QSpinBox,
    QWidget,
)

from alps_app.errors import ALPSError
from alps_app.gui.common import show_error
from alps_app.gui.new_layers import NewLayerQueue
from alps_app.picking.commands import AddLayer
from alps_app.picking.layers import LayerSet
from alps_app.picking.seeding import typed_seed

UNITS = {"depth": ("Depth", " m", 3), "twtt": ("Two-way time", " ns", 2)}
"""Label, suffix and decimals of each kind of typed position."""

SNAP_SAMPLES = 4
"""Default search radius (samples) around the typed position for the reflector's peak."""


class SeedHost(Protocol):
    """What the control needs of the tab."""

    def current_layerset(self) -> LayerSet | None: ...

    def tracing_parameters(self) -> dict[str, Any]: ...

    def current_offset(self) -> int: ...

    new_layers: NewLayerQueue


class TypedSeedControl(QWidget):
    """Trace, depth or two-way time, snap radius and a "Seed layer" button, on two rows."""

    def __init__(self, host: SeedHost, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.host = host
        self.spin_trace = QSpinBox(self)
        self.spin_trace.setRange(0, 0)
        self.spin_trace.setToolTip("Trace of the tie (0-based, of the current file)")
        self.combo_unit = QComboBox(self)
        for key, (label, _suffix, _decimals) in UNITS.items():
            self.combo_unit.addItem(label, key)
        self.combo_unit.setToolTip(
            "Depth below the surface through the session's depth model, or two-way time "
            "below the surface"
        )
        self.spin_value = QDoubleSpinBox(self)
        self.spin_value.setRange(0.0, 1e6)
        self.spin_radius = QSpinBox(self)
        self.spin_radius.setRange(0, 200)
        self.spin_radius.setValue(SNAP_SAMPLES)
        self.spin_radius.setPrefix("± ")
        self.spin_radius.setSuffix(" samples")
        self.spin_radius.setToolTip("The seed snaps to the strongest reflector within this radius")
        self.button = QPushButton("Seed layer", self)
        self.button.setToolTip("Trace a layer from the reflector at this depth or time")
        self.button.clicked.connect(lambda _checked=False: self.seed())
        grid = QGridLayout(self)
        grid.setContentsMargins(0, 0, 0, 0)
        grid.addWidget(QLabel("Seed at trace", self), 0, 0)
        grid.addWidget(self.spin_trace, 0, 1)
        grid.addWidget(self.combo_unit, 0, 2)
        grid.addWidget(self.spin_value, 0, 3)
        grid.addWidget(QLabel("snap within", self), 1, 0)
        grid.addWidget(self.spin_radius, 1, 1)
        grid.addWidget(self.button, 1, 2, 1, 2)
        grid.setColumnStretch(4, 1)
        self.combo_unit.currentIndexChanged.connect(lambda _i: self._show_unit())
        self._show_unit()

    def _show_unit(self) -> None:
        _label, suffix, decimals = UNITS[self.combo_unit.currentData()]
        self.spin_value.setDecimals(decimals)
        self.spin_value.setSuffix(suffix)

    def follow(self, layerset: LayerSet | None) -> None:
        """Offer the traces of ``layerset`` (the current file; None: nothing to seed)."""
        self.setEnabled(layerset is not None)
        if layerset is not None:
            self.spin_trace.setMaximum(layerset.n_traces - 1)

    def seed(self) -> bool:
        """Seed and trace a layer at the typed position (in a worker on a large file); False
        (with a message) when refused."""
        layerset = self.host.current_layerset()
        if layerset is None:
            return False
        params = self.host.tracing_parameters()
        unit, value = self.combo_unit.currentData(), self.spin_value.value()
        trace = self.spin_trace.value()
        try:
            seed = typed_seed(
                layerset, trace, value, unit, self.spin_radius.value(), params["polarity"]
            )
        except ALPSError as exc:
            show_error(self.window(), exc)
            return False
        _label, suffix, _decimals = UNITS[unit]

        def make() -> AddLayer:
            name = f"Layer {layerset.new_id()} ({value:g}{suffix} at trace {trace})"
            return AddLayer(layerset, seed, **params, name=name)

        return self.host.new_layers.submit(
            layerset,
            (seed[0] + self.host.current_offset(), seed[1]),
            make,
            lambda command: f"{command.layer.name}: traced from sample {seed[1]}.",
        )
