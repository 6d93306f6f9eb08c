"""Processing a file as one undoable step, and the raw/processed toggle.

The step swaps the file's radargram and layer set for processed ones whose layers were mapped
through the change of the trace axis (:mod:`alps_app.picking.reprocess`); undo swaps them
back. It sits on the file's undo history like any edit, so Ctrl+Z after processing returns
to the raw data with the layers as they were.
"""

from __future__ import annotations

from collections.abc import Callable

from alps_app.gui.transect import FileState
from alps_app.io.radargram import Radargram
from alps_app.picking.layers import LayerSet


class SwapData:
    """Replace a file's radargram and layers (a core-command look-alike for the undo stack).

    Parameters
    ----------
    state
        The file.
    after
        Radargram and layer set shown after the step.
    text
        What the step did, for the Undo menu ("Process with default: 1000 -> 86 traces").
    changed
        Called after every swap (redraw).
    """

    merge_id = -1

    def __init__(
        self,
        state: FileState,
        after: tuple[Radargram, LayerSet],
        text: str,
        changed: Callable[[], None],
    ) -> None:
        self.state = state
        self.before = (state.radargram, state.layerset)
        self.after = after
        self.text = text
        self._changed = changed

    def do(self) -> None:
        self.state.set_data(*self.after)
        self._changed()

    def undo(self) -> None:
        self.state.set_data(*self.before)
        self._changed()

    def merge_with(self, other: object) -> bool:
        return False
