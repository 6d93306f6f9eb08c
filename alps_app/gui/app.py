"""Entry point of the ``alps`` desktop application.

Usage::

    alps                       # empty window
    alps FILE [FILE ...]       # open the files of a transect, the first one displayed
    alps --demo                # open the bundled sample transect
    alps --demo --screenshot OUT.png [--tab NAME] [--mode MODE]
                               # render the window offscreen (sample layers picked) and exit
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from alps_app.gui.demo import demo_files
from alps_app.gui.tabs import TAB_MODULES

SCREENSHOT_SIZE = (1400, 860)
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
        "--mode",
        default="view",
        help="picking mode to show: view, add, delete, modify, move, smooth",
    )
    return parser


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
    picking = window.tab("picking")
    files = list(args.files) or (demo_files() if args.demo else [])
    screenshot = args.screenshot is not None
    if picking is not None:
        if files:
            picking.open_files(files, wait=screenshot)
        if screenshot and args.demo:
            picking.pick_demo_layers()
        if args.mode != "view":
            picking.set_mode(args.mode)
    window.show_tab(args.tab)

    if screenshot:
        window.resize(*SCREENSHOT_SIZE)
        window.show()
        for _ in range(5):
            app.processEvents()
        saved = window.grab().save(str(args.screenshot))
        return 0 if saved else 1

    window.show()
    if picking is not None and not files:
        picking.offer_recovery()
    return app.exec()


if __name__ == "__main__":
    sys.exit(main())
