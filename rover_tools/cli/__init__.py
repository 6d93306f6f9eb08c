"""``rover-tools``: headless rover commands (wheel design, truth-model simulation, IDeA).

Each group of sub-commands lives in its own module of this package and exposes
``register(subparsers)``, which adds its parsers and sets ``func(args) -> int`` as default.
Errors raised on purpose (:class:`~rover_tools.errors.RoverToolsError`, and the
:class:`~alps_app.errors.ALPSError` of the shared output checks and writers) end the program
with exit code 1 and a one-line message on standard error; Ctrl-C and SIGTERM end it with exit
code 130 after the clean-up (a Monte Carlo keeps its finished runs).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from alps_app.errors import ALPSError
from alps_app.interrupts import INTERRUPTED_EXIT, run_command
from rover_tools import __version__
from rover_tools.errors import RoverToolsError

_COMMAND_MODULES = ("wheel", "validate", "simulate", "idea")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="rover-tools",
        description="Snow-rover wheel design, truth-model simulation and immobilization detection.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in _COMMAND_MODULES:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
    except KeyboardInterrupt:  # while the commands' modules are imported
        print("rover-tools: interrupted", file=sys.stderr)
        return INTERRUPTED_EXIT

    def command() -> int:
        try:
            return int(args.func(args) or 0)
        except (RoverToolsError, ALPSError, OSError) as exc:
            print(f"rover-tools {args.command}: error: {exc}", file=sys.stderr)
            return 1

    return run_command(f"rover-tools {args.command}", command)


if __name__ == "__main__":
    sys.exit(main())
