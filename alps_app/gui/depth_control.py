"""The depth model control of the Display panel (beside the permittivity): constant
permittivity, or a density profile loaded from a CSV (``depth_m,density_kg_m3``) or a TOML
model (:mod:`alps_app.depth`).

The control holds no model of its own beyond what it shows: it emits the model the user chose
(``None``: back to the constant permittivity of the Permittivity box) and the picking tab gives
it to the session (:attr:`alps_app.picking.layers.LayerSet.chosen_depth_model`).
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import Signal
from PySide6.QtWidgets import QHBoxLayout, QLabel, QToolButton, QWidget

from alps_app.depth import DepthModel, parse_depth_model
from alps_app.errors import ALPSError
from alps_app.gui import dialogs

DEPTH_MODEL_FILTER = "Density profile or depth model (*.csv *.toml);;All files (*)"
CONSTANT_TEXT = "constant"


def model_name(model: DepthModel) -> str:
    """A short name of ``model``: the profile's file, or the kind of parametric profile."""
    d = model.to_dict()
    if d["model"] == "constant":
        return f"permittivity {d['permittivity']:g}"
    if d.get("source"):
        return Path(d["source"]).name
    return {"measured": "density profile", "exponential": "exponential"}.get(
        d["profile"], "Herron-Langway"
    )


class DepthModelControl(QWidget):
    """``[model name] [Load...] [x]``.

    Signals
    -------
    modelChosen(object)
        A :class:`~alps_app.depth.DepthModel` loaded by the user, or None for the constant
        permittivity.
    failed(str)
        A file could not be used (the message names the file, line and reason).
    """

    modelChosen = Signal(object)
    failed = Signal(str)

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.label = QLabel(CONSTANT_TEXT, self)
        self.label.setMinimumWidth(40)
        self.button_load = QToolButton(self)
        self.button_load.setText("Load...")
        self.button_load.setToolTip(
            "Depth from a firn density profile: a CSV with depth_m,density_kg_m3 (a core or a "
            "snow pit) or a TOML model (Herron-Langway, exponential)"
        )
        self.button_clear = QToolButton(self)
        self.button_clear.setText("×")
        self.button_clear.setToolTip("Back to the constant permittivity")
        row = QHBoxLayout(self)
        row.setContentsMargins(0, 0, 0, 0)
        row.addWidget(self.label, 1)
        row.addWidget(self.button_load)
        row.addWidget(self.button_clear)
        self.button_load.clicked.connect(self._ask)
        self.button_clear.clicked.connect(lambda: self.modelChosen.emit(None))
        self.show_model(None)

    def _ask(self) -> None:
        path = dialogs.open_file_name(self, "Depth model", "", DEPTH_MODEL_FILTER)
        if path:
            self.load(path)

    def load(self, path: str | Path) -> None:
        """Read the model of ``path`` and emit it (or ``failed`` with the reason)."""
        try:
            model = parse_depth_model(str(path))
        except (ALPSError, OSError) as exc:
            self.failed.emit(str(exc))
            return
        self.modelChosen.emit(model)

    def show_model(self, model: DepthModel | None) -> None:
        """Show ``model`` (None: the constant permittivity) without emitting anything."""
        if model is None:
            self.label.setText(CONSTANT_TEXT)
            self.label.setToolTip("Depth at the relative permittivity of the Permittivity box")
        else:
            self.label.setText(model_name(model))
            self.label.setToolTip(model.description)
        self.button_clear.setEnabled(model is not None)
