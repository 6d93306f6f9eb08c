"""The tabs of the ALPS window.

Each name in :data:`TAB_MODULES` is a module of this package exposing

* ``TITLE: str``, the text of its tab, and
* ``create_tab(parent=None) -> QWidget``, which builds the tab's widget.

The widget may also offer ``show_demo()``: ``alps --demo`` calls it to fill the tab with example
content, and ``--screenshot`` waits for the work it starts in a ``TaskPanel`` before taking the
picture. Further optional hooks (menus, status messages) are listed in
:mod:`alps_app.gui.main_window`.

The main window builds its tabs from that list with :func:`load_tabs`. A module that is missing
or fails to build is logged and skipped, so the window always opens with the tabs that work.
"""

from __future__ import annotations

import importlib
import logging
from dataclasses import dataclass

from PySide6.QtWidgets import QWidget

log = logging.getLogger(__name__)

TAB_MODULES: tuple[str, ...] = (
    "picking",
    "wheel_design",
    "validation",
    "truth_model",
    "idea_replay",
)
"""Module names (in this package) of the tabs, in display order."""


@dataclass(frozen=True)
class LoadedTab:
    """A tab built from one of :data:`TAB_MODULES`."""

    name: str
    title: str
    widget: QWidget


def load_tab(name: str, parent: QWidget | None = None) -> LoadedTab | None:
    """Import ``alps_app.gui.tabs.<name>`` and build its widget; None (logged) when that fails."""
    module_name = f"{__name__}.{name}"
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name != module_name:
            log.exception("tab %r needs a module that is not installed", name)
        else:
            log.warning("tab %r is not available (no module %s)", name, module_name)
        return None
    except Exception:
        log.exception("tab %r failed to import", name)
        return None
    try:
        widget = module.create_tab(parent)
        title = str(module.TITLE)
    except Exception:
        log.exception("tab %r failed to build", name)
        return None
    return LoadedTab(name, title, widget)


def load_tabs(
    parent: QWidget | None = None, names: tuple[str, ...] = TAB_MODULES
) -> list[LoadedTab]:
    """Build every tab of ``names`` that can be built, in order."""
    tabs = (load_tab(name, parent) for name in names)
    return [tab for tab in tabs if tab is not None]
