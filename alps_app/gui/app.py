"""Entry point of the ``alps`` desktop application.

Usage::

    alps                       # empty window
    alps FILE [FILE ...]       # open the files of a transect, the first one displayed
    alps --demo                # open the bundled sample transect
    alps --demo --screenshot OUT.png [--tab NAME] [--mode MODE]
                               # render the window offscreen (sample layers picked) and exit;
                               # the PNG keeps the window's full colour
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from alps_app.gui.interaction import Mode
from alps_app.gui.tabs import TAB_MODULES
from alps_app.sample_truth import sample_files

if TYPE_CHECKING:
    from PySide6.QtWidgets import QWidget

SCREENSHOT_SIZE = (1400, 900)
"""Window size (pixels) of ``--screenshot`` images."""


def build_parser() -> argparse.ArgumentParser:
    """The command-line parser of ``alps``."""
    parser = argparse.ArgumentParser(prog="alps", description="ALPS desktop application.")
    parser.add_argument("files", nargs="*", type=Path, help="radargrams of one transect, in order")
    parser.add_argument("--demo", action="store_true", help="open the bundled sample transect")
    parser.add_argument(
        "--screenshot", type=Path, metavar="OUT.png", help="render the window offscreen and exit"
    )
    parser.add_argument("--tab", choices=TAB_MODULES, default="picking", help="tab to show")
    parser.add_argument(
        "--mode", choices=[m.value for m in Mode], default="view", help="picking mode to show"
    )
    return parser


def install_error_hook(window: QWidget) -> None:
    """Show exceptions that escape a Qt slot in an error dialog instead of a console traceback."""
    from alps_app.gui.common import show_error

    def hook(exc_type, exc, tb) -> None:
        if issubclass(exc_type, KeyboardInterrupt):
            sys.__excepthook__(exc_type, exc, tb)
            return
        show_error(window, exc.with_traceback(tb))

    sys.excepthook = hook


def wait_for_workers(window: QWidget, timeout_s: float = 60.0, settle_ms: int = 300) -> None:
    """Process events until no :class:`~alps_app.gui.common.TaskPanel` of ``window`` is busy.

    Events keep being processed for ``settle_ms`` after the last busy panel, so results that
    arrive through timers are drawn too.
    """
    from PySide6.QtCore import QElapsedTimer, QEventLoop, QThreadPool

    from alps_app.gui.common import TaskPanel

    clock, idle_since = QElapsedTimer(), None
    clock.start()
    loop = QEventLoop()
    pool = QThreadPool.globalInstance()
    while clock.elapsed() < timeout_s * 1000:
        loop.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 20)
        panels = window.findChildren(TaskPanel)
        if pool.activeThreadCount() or any(panel.busy for panel in panels):
            idle_since = None
        elif idle_since is None:
            idle_since = clock.elapsed()
        elif clock.elapsed() - idle_since >= settle_ms:
            return


def stop_workers(window: QWidget, timeout_s: float = 10.0) -> None:
    """Ask every running task of ``window`` to cancel and wait for the worker threads to end."""
    from PySide6.QtCore import QThreadPool

    from alps_app.gui.common import TaskPanel

    for panel in window.findChildren(TaskPanel):
        panel.cancel()
    QThreadPool.globalInstance().waitForDone(int(timeout_s * 1000))


def save_screenshot(widget: QWidget, path: Path) -> bool:
    """Save an image of ``widget`` in full colour (24-bit RGB, no palette)."""
    from PySide6.QtGui import QImage

    image = widget.grab().toImage().convertToFormat(QImage.Format.Format_RGB888)
    return image.save(str(path))


def main(argv: Sequence[str] | None = None) -> int:
    """Run the application; returns the exit code."""
    args = build_parser().parse_args(argv)
    if args.screenshot is not None:
        os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(name)s: %(message)s")

    from PySide6.QtWidgets import QApplication

    from alps_app.gui.main_window import MainWindow

    app = QApplication.instance() or QApplication([sys.argv[0]])
    app.setApplicationName("ALPS")
    app.setOrganizationName("ALPS")

    window = MainWindow()
    install_error_hook(window)
    picking = window.tab("picking")
    files = list(args.files) or (sample_files() if args.demo else [])
    screenshot = args.screenshot is not None
    if picking is not None:
        picking.set_autosave(not screenshot)
        if files:
            picking.open_files(files, wait=screenshot)
        if screenshot and args.demo:
            picking.pick_demo_layers()
        if args.mode != "view":
            picking.set_mode(args.mode)
            if screenshot and args.demo:
                picking.stage_demo_selection()
    if args.demo:
        for tab in window.loaded:
            show_demo = getattr(tab.widget, "show_demo", None)
            if tab.name != "picking" and show_demo is not None:
                show_demo()
    window.show_tab(args.tab)

    if screenshot:
        window.resize(*SCREENSHOT_SIZE)
        window.show()
        wait_for_workers(window)
        saved = save_screenshot(window, args.screenshot)
        stop_workers(window)
        return 0 if saved else 1

    window.show()
    if picking is not None and not files:
        picking.offer_recovery()
    code = app.exec()
    stop_workers(window)
    return code


if __name__ == "__main__":
    sys.exit(main())
