"""``alps-cli``: headless GPR commands.

Each sub-command lives in its own module of this package and exposes ``register(parser)``,
which adds the arguments of its parser and sets ``func(args) -> int`` as default. The one-line
summaries are listed here (:data:`COMMANDS`), so that a command's module, and the libraries it
uses, is imported only when that command runs or shows its help (as pip does): ``alps-cli
--help`` imports none of them, ``alps-cli info FILE`` only ``info`` and the reader of ``FILE``.
Errors raised on purpose (:class:`~alps_app.errors.ALPSError`) end the program with exit code 1
and a one-line message on standard error, never a traceback; Ctrl-C and SIGTERM end it with
exit code 130 after the clean-up (:func:`alps_app.interrupts.run_command`).
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Collection, Sequence

from alps_app import __version__
from alps_app.errors import ALPSError
from alps_app.interrupts import INTERRUPTED_EXIT, run_command

COMMANDS = {
    "info": "describe a radargram file (DZT, MAT, HDF5, MALA, pulseEKKO, SEG-Y, ...)",
    "convert": "convert a radargram to .DZT, .mat, .h5 or .sgy (format by suffix)",
    "process": "apply a processing recipe and write an HDF5 radargram",
    "trace": "trace layers from seed points",
    "propagate": "propagate a session's layers through the next files of a transect",
    "export": "export the layers of session files (or of an ALPS or ImpDAR .mat)",
    "crossovers": "find where the tracks of sessions cross and the depth misfit of their layers",
    "map": "draw a PNG map of a GeoPackage/Shapefile export",
    "demo": "pick and propagate every layer of the bundled sample transect",
    "quicklook": "write a PNG picture of each radargram (display transform, time/depth axes)",
}
"""Sub-commands (each the module ``alps_app.cli.<name>``) and their one-line summaries."""

_GLOBAL_OPTIONS_WITH_VALUE = ("--trust",)


def command_of(argv: Sequence[str]) -> str | None:
    """The sub-command named in ``argv`` (the first word after the global options), or None."""
    words = iter(argv)
    for word in words:
        if word in _GLOBAL_OPTIONS_WITH_VALUE:
            next(words, None)
        elif not word.startswith("-"):
            return word
    return None


def build_parser(commands: Collection[str] | None = None) -> argparse.ArgumentParser:
    """The ``alps-cli`` parser; the arguments of ``commands`` (default: all) are added by their
    modules, the other sub-commands are listed with their summary only."""
    parser = argparse.ArgumentParser(
        prog="alps-cli",
        description="Headless ALPS commands for GPR radargrams and layer picks.",
        allow_abbrev=False,  # so that command_of finds the command after any global option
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
    for name, summary in COMMANDS.items():
        command = sub.add_parser(name, help=summary)
        if commands is None or name in commands:
            importlib.import_module(f"{__name__}.{name}").register(command)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    try:
        words = sys.argv[1:] if argv is None else argv
        args = build_parser([c for c in [command_of(words)] if c is not None]).parse_args(words)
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
