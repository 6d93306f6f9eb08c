"""Fixtures of the GUI tests: a writable sample transect, scripted dialog answers, windows."""

from __future__ import annotations

import gc
import shutil
from pathlib import Path

import pytest
from PySide6.QtCore import QThreadPool
from PySide6.QtWidgets import QApplication, QMessageBox

from alps_app.gui import dialogs
from alps_app.gui.main_window import MainWindow
from alps_app.resources import sample_data_path


@pytest.fixture(autouse=True)
def collect_qt_objects_in_the_main_thread(qapp):
    """After each GUI test: let its workers finish, then free its widgets here, now.

    Otherwise Python's garbage collector may free them later from a worker thread of another
    test, and PySide defers that deletion to the main thread while the worker waits, which can
    deadlock the two threads.
    """
    yield
    QThreadPool.globalInstance().waitForDone(30_000)
    QApplication.processEvents()
    gc.collect()
    QApplication.processEvents()


@pytest.fixture
def transect(tmp_path) -> list[Path]:
    """A writable copy of the sample transect (sessions are saved next to the radargrams)."""
    src = sample_data_path()
    for f in src.glob("transect_*"):
        shutil.copy(f, tmp_path / f.name)
    return sorted(tmp_path.glob("transect_*.DZT"))


@pytest.fixture
def answers(monkeypatch):
    """Answers to the application's questions; tests change them. Records what was asked."""
    state = {
        "confirm": True,
        "next": "propagate",
        "save": "discard",
        "restore": True,
        "retrace": "settings",
        "import": "copies",
        "asked": [],
    }

    def record(name, value):
        def answer(*args):
            state["asked"].append(name)
            return state[value] if isinstance(value, str) else value

        return answer

    monkeypatch.setattr(dialogs, "confirm", record("confirm", "confirm"))
    monkeypatch.setattr(dialogs, "ask_next_file_action", record("next", "next"))
    monkeypatch.setattr(dialogs, "ask_save_changes", record("save", "save"))
    monkeypatch.setattr(dialogs, "ask_restore", record("restore", "restore"))
    monkeypatch.setattr(dialogs, "ask_retrace", record("retrace", "retrace"))
    monkeypatch.setattr(dialogs, "ask_import_loaded", record("import", "import"))
    monkeypatch.setattr(dialogs, "inform", record("inform", None))
    errors = []
    monkeypatch.setattr(
        QMessageBox, "critical", lambda parent, title, text, *a: errors.append(text)
    )
    state["errors"] = errors
    return state


@pytest.fixture
def make_window(qtbot, tmp_path, monkeypatch, answers):
    """Build main windows (picking tab only) with settings and recovery files under tmp_path."""
    monkeypatch.setenv("ALPS_CONFIG_DIR", str(tmp_path / "config"))
    monkeypatch.setenv("ALPS_RECOVERY_DIR", str(tmp_path / "recovery"))

    alive = []

    def make(register: bool = True) -> MainWindow:
        window = MainWindow(tab_names=("picking",))
        alive.append(window)
        if register:
            qtbot.addWidget(window)
        window.resize(1400, 900)
        window.show()
        qtbot.waitExposed(window)
        return window

    return make
