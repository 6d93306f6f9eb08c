"""``alps-cli convert IN OUT``: convert a radargram of any readable format to DZT, MATLAB, HDF5
or SEG-Y (the output format by suffix)."""

from __future__ import annotations

import argparse
from pathlib import Path

from alps_app.cli.info import add_selection_arguments
from alps_app.io import read_radargram, write_radargram
from alps_app.io.dzt import SUPPORTED_BITS, write_dzt
from alps_app.output_paths import refuse_input_as_output


def run(args: argparse.Namespace) -> int:
    refuse_input_as_output([("OUT", args.output)], [args.input])
    rg = read_radargram(args.input, channel=args.channel, line=args.line, component=args.component)
    if Path(args.output).suffix.lower() == ".dzt":
        write_dzt(args.output, rg, bits=args.bits)
    else:
        write_radargram(args.output, rg)
    print(f"{args.input} -> {args.output}: {rg.n_samples} samples x {rg.n_traces} traces")
    return 0


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("input", help="radargram to read (any format alps-cli info reads)")
    parser.add_argument("output", help="file to write (.DZT, .mat, .h5/.hdf5, .sgy/.segy)")
    add_selection_arguments(parser)
    parser.add_argument(
        "--bits",
        type=int,
        choices=SUPPORTED_BITS,
        default=16,
        help="sample size of a DZT output (16); amplitudes must fit the integer range",
    )
    parser.set_defaults(func=run)
