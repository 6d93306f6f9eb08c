"""The questions the application asks the user, each one function.

Keeping every modal dialog behind a function of this module lets tests answer them by
monkeypatching (``monkeypatch.setattr(dialogs, "confirm", lambda *a: True)``), so no test ever
blocks on a dialog.
"""

from __future__ import annotations

from PySide6.QtWidgets import QFileDialog, QMessageBox, QWidget

RADARGRAM_FILTER = (
    "GPR files (*.DZT *.dzt *.mat *.h5 *.hdf5 *.nc *.rd3 *.rd7 *.rad *.HD *.hd *.DT1 *.dt1 "
    "*.sgy *.segy *.SGY *.SEGY);;All files (*)"
)
LAYER_FILTER = (
    "Sessions, ALPS and ImpDAR layer files (*.h5 *.hdf5 *_layers.mat *.mat);;All files (*)"
)
SESSION_FILTER = "ALPS session (*.h5)"
EXPORT_FILTER = (
    "CSV table (*.csv);;GeoJSON (*.geojson);;KML (*.kml);;ALPS layer file (*_layers.mat)"
)
RECIPE_FILTER = "Processing recipe (*.toml *.json)"


def confirm(parent: QWidget | None, title: str, text: str) -> bool:
    """Ask a yes/no question; True for yes."""
    answer = QMessageBox.question(parent, title, text)
    return answer == QMessageBox.StandardButton.Yes


def inform(parent: QWidget | None, title: str, text: str) -> None:
    """Show an information message."""
    QMessageBox.information(parent, title, text)


def _choose(parent: QWidget | None, title: str, text: str, first: str, second: str) -> int:
    """A question with two answers and Cancel: 0 for ``first`` (the default), 1 for ``second``,
    -1 for Cancel."""
    box = QMessageBox(parent)
    box.setWindowTitle(title)
    box.setText(text)
    buttons = [
        box.addButton(first, QMessageBox.ButtonRole.AcceptRole),
        box.addButton(second, QMessageBox.ButtonRole.ActionRole),
    ]
    box.addButton(QMessageBox.StandardButton.Cancel)
    box.setDefaultButton(buttons[0])
    box.exec()
    clicked = box.clickedButton()
    return next((i for i, b in enumerate(buttons) if clicked is b), -1)


def _answer(choice: int, first: str, second: str) -> str:
    return first if choice == 0 else second if choice == 1 else "cancel"


def ask_next_file_action(parent: QWidget | None, name: str) -> str:
    """Ask how to get layers onto the next file: ``"propagate"``, ``"import"`` or ``"cancel"``."""
    text = f"Open {name}: propagate the current layers onto it, or import layers from a file?"
    choice = _choose(parent, "Next file", text, "Propagate", "Import")
    return _answer(choice, "propagate", "import")


def ask_retrace(parent: QWidget | None, name: str, change: str) -> str:
    """Ask whether a change of tracing settings of layer ``name`` retraces it: ``"retrace"``,
    ``"settings"`` (keep the picks) or ``"cancel"``."""
    text = f"{change} of {name}: retrace the layer from its seeds with these settings?"
    choice = _choose(
        parent, "Tracing settings changed", text, "Retrace with these settings", "Keep the picks"
    )
    return _answer(choice, "retrace", "settings")


def ask_import_loaded(parent: QWidget | None, name: str, loaded: int, total: int) -> str:
    """``loaded`` of the ``total`` layers of file ``name`` are already loaded: ``"replace"``
    them by the file's version, add all as ``"copies"``, or ``"cancel"``."""
    text = (
        f"{loaded} of the {total} layer(s) of {name} are already loaded. Replace them by the "
        "file's version, or add all the file's layers as copies?"
    )
    choice = _choose(parent, "Layers already loaded", text, "Replace", "Add as copies")
    return _answer(choice, "replace", "copies")


def ask_save_changes(parent: QWidget | None, name: str) -> str:
    """Ask what to do with unsaved edits of ``name``: ``"save"``, ``"discard"`` or ``"cancel"``."""
    buttons = (
        QMessageBox.StandardButton.Save
        | QMessageBox.StandardButton.Discard
        | QMessageBox.StandardButton.Cancel
    )
    answer = QMessageBox.question(
        parent, "Unsaved layers", f"The layers of {name} have unsaved edits. Save them?", buttons
    )
    if answer == QMessageBox.StandardButton.Save:
        return "save"
    if answer == QMessageBox.StandardButton.Discard:
        return "discard"
    return "cancel"


def ask_restore(parent: QWidget | None, description: str) -> bool:
    """Offer to restore edits found in a recovery file after a crash."""
    return confirm(
        parent,
        "Restore unsaved work",
        f"ALPS did not close normally. Unsaved layers were recovered:\n\n{description}\n\n"
        "Restore them?",
    )


def open_file_names(parent: QWidget | None, caption: str, folder: str, filt: str) -> list[str]:
    """Choose one or more existing files (empty list when cancelled)."""
    names, _ = QFileDialog.getOpenFileNames(parent, caption, folder, filt)
    return list(names)


def open_file_name(parent: QWidget | None, caption: str, folder: str, filt: str) -> str:
    """Choose one existing file ("" when cancelled)."""
    name, _ = QFileDialog.getOpenFileName(parent, caption, folder, filt)
    return name


def save_file_name(parent: QWidget | None, caption: str, path: str, filt: str) -> str:
    """Choose a file to write ("" when cancelled)."""
    name, _ = QFileDialog.getSaveFileName(parent, caption, path, filt)
    return name
