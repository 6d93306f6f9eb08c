"""``alps-cli``: headless GPR commands.

Each sub-command lives in its own module of this package and exposes
``register(subparsers)``, which adds its parser and sets ``func(args) -> int`` as default.
Errors raised on purpose (:class:`~alps_app.errors.ALPSError`) end the program with exit code 1
and a one-line message on standard error, never a traceback; Ctrl-C and SIGTERM end it with
exit code 130 after the clean-up (:func:`alps_app.interrupts.run_command`).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from alps_app import __version__
from alps_app.errors import ALPSError
from alps_app.interrupts import INTERRUPTED_EXIT, run_command

_COMMAND_MODULES = (
    "info",
    "convert",
    "process",
    "trace",
    "propagate",
    "export",
    "crossovers",
    "map",
    "demo",
    "quicklook",
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="alps-cli", description="Headless ALPS commands for GPR radargrams and layer picks."
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    parser.add_argument(
        "--trust",
        action="append",
        default=[],
        metavar="FILE",
        help="open this HDF5/v7.3 MAT file without the damage checks (a file you vouch for: "
        "one another program edited, or a very large archive); repeatable",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in _COMMAND_MODULES:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    try:
        args = build_parser().parse_args(argv)
    except KeyboardInterrupt:  # while the commands' modules are imported
        print("alps-cli: interrupted", file=sys.stderr)
        return INTERRUPTED_EXIT

    def command() -> int:
        try:
            if args.trust:
                from alps_app.checked_hdf5 import trust  # h5py only when needed

                for path in args.trust:
                    trust(path)
            return int(args.func(args) or 0)
        except (ALPSError, OSError) as exc:
            print(f"alps-cli {args.command}: error: {exc}", file=sys.stderr)
            return 1

    return run_command(f"alps-cli {args.command}", command)


if __name__ == "__main__":
    sys.exit(main())
