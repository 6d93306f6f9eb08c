"""``alps-cli convert IN OUT``: convert a radargram between DZT, MATLAB and HDF5 (by suffix)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from alps_app.io import read_radargram, write_radargram
from alps_app.io.dzt import SUPPORTED_BITS, write_dzt
from alps_app.output_paths import refuse_input_as_output


def run(args: argparse.Namespace) -> int:
    refuse_input_as_output([("OUT", args.output)], [args.input])
    rg = read_radargram(args.input, channel=args.channel)
    if Path(args.output).suffix.lower() == ".dzt":
        write_dzt(args.output, rg, bits=args.bits)
    else:
        write_radargram(args.output, rg)
    print(f"{args.input} -> {args.output}: {rg.n_samples} samples x {rg.n_traces} traces")
    return 0


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "convert", help="convert a radargram between .DZT, .mat and .h5 (format by suffix)"
    )
    p.add_argument("input", help="radargram to read (.DZT, .mat, .h5/.hdf5)")
    p.add_argument("output", help="file to write (.DZT, .mat, .h5/.hdf5)")
    p.add_argument("--channel", type=int, default=0, help="channel of a multi-channel DZT (0)")
    p.add_argument(
        "--bits",
        type=int,
        choices=SUPPORTED_BITS,
        default=16,
        help="sample size of a DZT output (16); amplitudes must fit the integer range",
    )
    p.set_defaults(func=run)
