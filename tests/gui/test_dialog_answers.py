"""The three-answer questions, answered by clicking their real buttons."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt, QTimer
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QApplication, QMessageBox, QPushButton

from alps_app.gui import dialogs


def _click_when_shown(text: str) -> None:
    def click() -> None:
        box = QApplication.activeModalWidget()
        if not isinstance(box, QMessageBox):
            QTimer.singleShot(10, click)
            return
        if text == "Cancel":
            button = box.button(QMessageBox.StandardButton.Cancel)
        else:
            button = next(b for b in box.findChildren(QPushButton) if b.text() == text)
        QTest.mouseClick(button, Qt.MouseButton.LeftButton)

    QTimer.singleShot(10, click)


@pytest.mark.parametrize(
    ("ask", "button", "answer"),
    [
        (lambda: dialogs.ask_retrace(None, "L1", "P 4 -> 8"), "Keep the picks", "settings"),
        (
            lambda: dialogs.ask_retrace(None, "L1", "P 4 -> 8"),
            "Retrace with these settings",
            "retrace",
        ),
        (lambda: dialogs.ask_import_loaded(None, "a.h5", 1, 2), "Add as copies", "copies"),
        (lambda: dialogs.ask_import_loaded(None, "a.h5", 1, 2), "Replace", "replace"),
        (lambda: dialogs.ask_import_loaded(None, "a.h5", 1, 2), "Cancel", "cancel"),
        (lambda: dialogs.ask_next_file_action(None, "b.DZT"), "Import", "import"),
    ],
)
def test_each_button_gives_its_answer(qapp, ask, button, answer):
    _click_when_shown(button)
    assert ask() == answer
