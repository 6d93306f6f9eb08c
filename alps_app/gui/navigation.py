"""Navigation of the picking view: fit, box zoom, per-axis reset, and the keyboard shortcuts.

One table (:data:`MODE_SHORTCUTS`, :data:`VIEW_SHORTCUTS`) gives every key; tooltips, the
Help menu's list and the actions all come from it, so they cannot disagree.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import QWidget

from alps_app.gui.interaction import MODE_TITLES, Mode

MODE_SHORTCUTS: dict[Mode, str] = {
    Mode.VIEW: "V",
    Mode.ADD: "A",
    Mode.DELETE: "D",
    Mode.MODIFY: "M",
    Mode.MOVE: "P",
    Mode.SMOOTH: "S",
}
"""Key that enters each picking mode (Esc also returns to View)."""

VIEW_SHORTCUTS: dict[str, tuple[str, str]] = {
    "fit": ("Fit View", "Home"),
    "fit_width": ("Fit Width (all traces)", "Ctrl+Home"),
    "fit_height": ("Fit Height (all samples)", "Shift+Home"),
    "box_zoom": ("Box Zoom (drag a rectangle)", "Z"),
}
"""View actions: key -> (menu text, shortcut)."""

MOUSE_HELP = (
    ("Drag", "pan (View mode)"),
    ("Wheel", "zoom"),
    ("Shift+drag", "zoom to the rectangle dragged"),
)


def with_shortcut(tip: str, shortcut: str) -> str:
    """A tooltip that names its key: ``"Add a layer (A)"``."""
    return f"{tip} ({QKeySequence(shortcut).toString(QKeySequence.SequenceFormat.NativeText)})"


def mode_action(parent: QWidget, mode: Mode, slot: Callable[[], None]) -> QAction:
    """The action entering ``mode``, with its key from :data:`MODE_SHORTCUTS`."""
    action = QAction(MODE_TITLES[mode], parent)
    action.setShortcut(QKeySequence(MODE_SHORTCUTS[mode]))
    action.setToolTip(with_shortcut(MODE_TITLES[mode], MODE_SHORTCUTS[mode]))
    action.triggered.connect(lambda _checked=False: slot())
    return action


def view_actions(parent: QWidget, slots: dict[str, Callable[[], None]]) -> dict[str, QAction]:
    """The actions of :data:`VIEW_SHORTCUTS`, connected to ``slots`` of the same keys."""
    actions = {}
    for key, (text, shortcut) in VIEW_SHORTCUTS.items():
        action = QAction(text, parent)
        action.setShortcut(QKeySequence(shortcut))
        action.setToolTip(with_shortcut(text, shortcut))
        action.triggered.connect(lambda _checked=False, slot=slots[key]: slot())
        actions[key] = action
    return actions


def shortcuts_html(actions: Iterable[QAction]) -> str:
    """A table of every action's shortcut and the mouse gestures, for the Help menu."""
    rows = [
        f"<tr><td><b>{a.shortcut().toString(QKeySequence.SequenceFormat.NativeText)}</b></td>"
        f"<td>{a.text().replace('&', '')}</td></tr>"
        for a in actions
        if not a.shortcut().isEmpty()
    ]
    rows += [f"<tr><td><b>{k}</b></td><td>{v}</td></tr>" for k, v in MOUSE_HELP]
    return "<table cellspacing='4'>" + "".join(rows) + "</table>"
