"""The ALPS main window: one tab per tool, menus, status bar.

Tabs come from :mod:`alps_app.gui.tabs`. A tab widget may offer, optionally:

* ``menu_actions() -> list[tuple[str, list[QAction | None]]]``: menus (title, actions; None is a
  separator) merged into the menu bar;
* a ``statusMessage(str)`` signal, shown in the permanent status-bar field while the tab is in
  front (each tab keeps its own last message);
* ``task_panel``: a :class:`~alps_app.gui.common.TaskPanel` shown in the status bar;
* ``confirm_close() -> bool``: asked before the window closes (unsaved edits).

Tabs are also wired to each other: a run the "Truth model" tab sends (``sendToReplay``) is added
to the "IDeA replay" tab (``add_log``), which is then brought to the front.
"""

from __future__ import annotations

import logging

from PySide6.QtGui import QAction, QCloseEvent, QKeySequence
from PySide6.QtWidgets import QLabel, QMainWindow, QMenu, QMessageBox, QTabWidget, QWidget

from alps_app.gui.common import show_error
from alps_app.gui.tabs import TAB_MODULES, LoadedTab, load_tabs
from rover_tools.errors import RoverToolsError
from rover_tools.logs import RoverLog

log = logging.getLogger(__name__)


class MainWindow(QMainWindow):
    """Top-level window holding the tabs of :data:`~alps_app.gui.tabs.TAB_MODULES`."""

    def __init__(self, tab_names: tuple[str, ...] = TAB_MODULES, parent: QWidget | None = None):
        super().__init__(parent)
        self.setWindowTitle("ALPS - polar GPR layer picking and snow-rover tools[*]")
        self.tabs = QTabWidget(self)
        self.tabs.setDocumentMode(True)
        self.setCentralWidget(self.tabs)
        self._status = QLabel(self)
        self.statusBar().addPermanentWidget(self._status, 1)
        self._menus: dict[str, QMenu] = {}
        self._messages: dict[QWidget, str] = {}
        self.tabs.currentChanged.connect(self._show_tab_status)
        self.loaded: list[LoadedTab] = load_tabs(self, tab_names)
        for tab in self.loaded:
            self._add_tab(tab)
        self._connect_tabs()
        self._add_standard_menus()
        self.resize(1400, 880)

    def tab(self, name: str) -> QWidget | None:
        """The widget of the tab built from module ``name``, or None if it is not shown."""
        return next((t.widget for t in self.loaded if t.name == name), None)

    def show_tab(self, name: str) -> bool:
        """Bring the tab built from module ``name`` to the front; False if there is none."""
        widget = self.tab(name)
        if widget is None:
            return False
        self.tabs.setCurrentWidget(widget)
        return True

    def _menu(self, title: str) -> QMenu:
        if title not in self._menus:
            self._menus[title] = self.menuBar().addMenu(title)
        return self._menus[title]

    def _add_tab(self, tab: LoadedTab) -> None:
        self.tabs.addTab(tab.widget, tab.title)
        widget = tab.widget
        for title, actions in getattr(widget, "menu_actions", list)():
            menu = self._menu(title)
            for action in actions:
                if action is None:
                    menu.addSeparator()
                else:
                    menu.addAction(action)
        if hasattr(widget, "statusMessage"):
            widget.statusMessage.connect(self._tab_status)
        panel = getattr(widget, "task_panel", None)
        if panel is not None:
            self.statusBar().addPermanentWidget(panel)

    def _tab_status(self, text: str) -> None:
        widget = self.sender()
        self._messages[widget] = text
        if widget is self.tabs.currentWidget():
            self._status.setText(text)

    def _show_tab_status(self, _index: int) -> None:
        self._status.setText(self._messages.get(self.tabs.currentWidget(), ""))

    def _connect_tabs(self) -> None:
        simulator, replay = self.tab("truth_model"), self.tab("idea_replay")
        if simulator is not None and replay is not None:
            simulator.sendToReplay.connect(self._send_to_replay)

    def _send_to_replay(self, rover_log: RoverLog) -> None:
        try:
            self.tab("idea_replay").add_log(rover_log)
        except RoverToolsError as exc:
            show_error(self, exc)
            return
        self.show_tab("idea_replay")

    def _add_standard_menus(self) -> None:
        file_menu = self._menu("&File")
        file_menu.addSeparator()
        quit_action = QAction("&Quit", self)
        quit_action.setShortcut(QKeySequence.StandardKey.Quit)
        quit_action.triggered.connect(self.close)
        file_menu.addAction(quit_action)
        about = QAction("&About ALPS", self)
        about.triggered.connect(self._about)
        self._menu("&Help").addAction(about)

    def _about(self) -> None:
        QMessageBox.about(
            self,
            "About ALPS",
            "ALPS: semi-automatic picking of internal reflection horizons in polar GPR radargrams,"
            " and snow-rover terramechanics, simulation and immobilization-detection tools.",
        )

    def closeEvent(self, event: QCloseEvent) -> None:
        for tab in self.loaded:
            confirm = getattr(tab.widget, "confirm_close", None)
            if confirm is not None and not confirm():
                event.ignore()
                return
        event.accept()
