"""Bridge between the core's command objects and Qt's ``QUndoStack``.

The core command (:mod:`alps_app.picking.commands`) holds the edit; the ``QUndoCommand`` only
forwards ``redo``/``undo``/merging to it, so Ctrl+Z in the window and a script's
``CommandStack`` share one implementation.
"""

from __future__ import annotations

from typing import Protocol

from PySide6.QtGui import QUndoCommand, QUndoStack


class CoreCommand(Protocol):
    """What the GUI needs of a core command."""

    text: str
    merge_id: int

    def do(self) -> None: ...

    def undo(self) -> None: ...

    def merge_with(self, other: CoreCommand) -> bool: ...


class CoreUndoCommand(QUndoCommand):
    """A ``QUndoCommand`` forwarding to a core command that has already been done once."""

    def __init__(self, command: CoreCommand) -> None:
        super().__init__(command.text)
        self.command = command
        self._pending_first_redo = True

    def redo(self) -> None:
        if self._pending_first_redo:
            self._pending_first_redo = False
            return
        self.command.do()

    def undo(self) -> None:
        self.command.undo()

    def id(self) -> int:
        return self.command.merge_id

    def mergeWith(self, other: QUndoCommand) -> bool:
        if not isinstance(other, CoreUndoCommand):
            return False
        merged = self.command.merge_with(other.command)
        if merged:
            self.setText(self.command.text)
        return merged


def push_command(stack: QUndoStack, command: CoreCommand) -> None:
    """Do ``command`` and record it on ``stack``.

    The command is done *before* it is recorded, so an edit that raises (a bad seed, invalid
    parameters) leaves neither the model nor the undo history changed; the exception propagates
    to the caller.
    """
    command.do()
    stack.push(CoreUndoCommand(command))
