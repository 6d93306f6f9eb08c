"""Undo and Redo menu actions bound to the :class:`~alps_app.picking.commands.CommandStack` of
the file shown, so Ctrl+Z in the window runs the same undo history that scripts and tests use."""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import QObject
from PySide6.QtGui import QAction, QKeySequence

from alps_app.picking.commands import CommandStack


class UndoActions(QObject):
    """``undo`` (Ctrl+Z) and ``redo`` (Ctrl+Y, Ctrl+Shift+Z) actions of one bound stack.

    The actions are enabled and named after the command they would undo or redo, following
    the stack's ``index_changed`` signal.
    """

    def __init__(self, parent: QObject) -> None:
        super().__init__(parent)
        self.undo = QAction("&Undo", parent)
        self.undo.setShortcuts([QKeySequence(QKeySequence.StandardKey.Undo)])
        self.redo = QAction("&Redo", parent)
        self.redo.setShortcuts([QKeySequence("Ctrl+Y"), QKeySequence("Ctrl+Shift+Z")])
        self.undo.triggered.connect(lambda _checked=False: self._run("undo"))
        self.redo.triggered.connect(lambda _checked=False: self._run("redo"))
        self._stack: CommandStack | None = None
        self._blocked = False
        self.refresh()

    @property
    def stack(self) -> CommandStack | None:
        """The bound stack (None: nothing to undo)."""
        return self._stack

    def bind(self, stack: CommandStack | None) -> None:
        """Follow ``stack`` from now on (the current file's history)."""
        if self._stack is not None:
            self._stack.index_changed.disconnect(self.refresh)
        self._stack = stack
        if stack is not None:
            stack.index_changed.connect(self.refresh)
        self.refresh()

    def set_blocked(self, blocked: bool) -> None:
        """Refuse undo and redo while ``blocked`` (a worker reads the layers)."""
        self._blocked = bool(blocked)
        self.refresh()

    def _run(self, name: str) -> None:
        if self._stack is not None and not self._blocked:
            getattr(self._stack, name)()

    def refresh(self, *_args: Any) -> None:
        """Enable and name the actions after the bound stack's state."""
        stack = self._stack
        can_undo = stack is not None and stack.can_undo() and not self._blocked
        can_redo = stack is not None and stack.can_redo() and not self._blocked
        self.undo.setEnabled(can_undo)
        self.redo.setEnabled(can_redo)
        self.undo.setText(f"&Undo {stack.undo_text()}" if can_undo else "&Undo")
        self.redo.setText(f"&Redo {stack.redo_text()}" if can_redo else "&Redo")
