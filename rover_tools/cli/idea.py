"""``rover-tools idea``: replay the immobilization detector over logs, identify hypotheses.

``rover-tools idea replay LOG... [--bank FILE] [--json OUT|-] [--csv OUT] [--plot DIR]``
    runs the detector over each log (CSV, HDF5 or FrostyBoy ``.mat``), prints one line per log
    and writes the JSON report (layout in :mod:`rover_tools.idea.report`), the metrics CSV
    and one timeline PNG per log plus the bank scatter.

``rover-tools idea identify LOG... --segments SPEC [--segments SPEC...] --out bank.json``
    fits a hypothesis bank from log segments (``SPEC`` as in
    :func:`rover_tools.idea.identify.parse_segments`; one ``--segments`` for all logs or one
    per log).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from rover_tools.cli.arguments import add_force_argument, check_outputs, finite_float
from rover_tools.errors import ParameterError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``idea`` command and its ``replay`` and ``identify`` sub-commands."""
    parser = subparsers.add_parser(
        "idea", help="incipient-immobilization detection (replay, identify)"
    )
    sub = parser.add_subparsers(dest="idea_command", required=True, metavar="SUBCOMMAND")

    rep = sub.add_parser("replay", help="run the detector over rover logs")
    rep.add_argument("logs", nargs="+", type=Path, metavar="LOG")
    rep.add_argument("--bank", type=Path, help="hypothesis bank JSON (default: FrostyBoy)")
    rep.add_argument("--json", dest="json_out", metavar="OUT", help="JSON report, '-' = stdout")
    rep.add_argument("--csv", dest="csv_out", type=Path, metavar="OUT", help="metrics CSV")
    rep.add_argument("--plot", type=Path, metavar="DIR", help="write PNG figures into DIR")
    rep.add_argument("--threshold", type=finite_float, default=0.0, help="pair threshold (0)")
    rep.add_argument("--gate-speed", type=finite_float, default=1.0, help="gate speed, m/s (1)")
    rep.add_argument("--arm-speed", type=finite_float, default=0.3, help="arming speed, m/s (0.3)")
    rep.add_argument(
        "--average",
        type=int,
        default=None,
        help="trailing samples the pair values are averaged over (default 2: reproduces the "
        "published detections best; 1: none)",
    )
    rep.set_defaults(func=run_replay)

    ide = sub.add_parser("identify", help="identify a hypothesis bank from log segments")
    ide.add_argument("logs", nargs="+", type=Path, metavar="LOG")
    ide.add_argument(
        "--segments",
        action="append",
        required=True,
        metavar="SPEC",
        help="GROUP:START:STOP[,...], e.g. nominal:20:80,immobilization:start-20:stop, or "
        "'auto': from the log's start/stop annotations (nominal: from rest through the ramp "
        "to 90 %% of the cruise speed and 50 samples more, one model per wheel; "
        "immobilization: start through stop, one model of the wheels' mean)",
    )
    ide.add_argument("--out", type=Path, required=True, help="bank JSON to write")
    ide.add_argument(
        "--no-refine", action="store_true", help="least squares only (implies --unconstrained)"
    )
    ide.add_argument(
        "--unconstrained",
        action="store_true",
        help="fit without the bounds 0 < Phi <= 1 and the published Gamma signs of each group",
    )
    ide.add_argument(
        "--compare",
        metavar="BANK",
        help="compare with a reference bank ('published' for the thesis bank): parameter "
        "distances and detection agreement over the logs",
    )
    ide.add_argument("--report", type=Path, help="JSON file of the comparison to write")
    ide.add_argument(
        "--tolerance", type=finite_float, default=0.05, help="duplicate tolerance (0.05)"
    )
    ide.add_argument("--plot", type=Path, metavar="DIR", help="write the Phi-Gamma scatter")
    add_force_argument(ide, "bank file")
    ide.set_defaults(func=run_identify)


def run_replay(args: argparse.Namespace) -> int:
    """Replay every log; print one line each; write the requested outputs."""
    from rover_tools.idea.bank import default_bank, load_bank
    from rover_tools.idea.plots import bank_figure, replay_figure, save_figure
    from rover_tools.idea.replay import replay
    from rover_tools.idea.report import document_json, metrics_csv, write_text
    from rover_tools.logio import read_log

    outputs = [("--json", args.json_out), ("--csv", args.csv_out)]
    if args.plot:
        outputs.append(("--plot", args.plot / "bank.png"))
        outputs += [("--plot", args.plot / f"{p.stem}_replay.png") for p in args.logs]
    check_outputs(outputs, [*args.logs, args.bank])
    bank = default_bank() if args.bank is None else load_bank(args.bank)
    settings = {
        "threshold": args.threshold,
        "gate_speed": args.gate_speed,
        "arm_speed": args.arm_speed,
    }
    if args.average is not None:  # else the detector's own default
        settings["average"] = args.average
    replays = [replay(read_log(path), bank, **settings) for path in args.logs]
    names = [str(path) for path in args.logs]
    if args.json_out == "-":
        sys.stdout.write(document_json(replays, names))
    else:
        for name, r in zip(names, replays):
            found = ", ".join(f"{d.index} ({d.t_s:.1f} s, {d.v_mps:.2f} m/s)" for d in r.detections)
            print(f"{name}: {len(r.detections)} detection(s) {found}".rstrip())
        if args.json_out:
            write_text(args.json_out, document_json(replays, names))
    if args.csv_out:
        write_text(args.csv_out, metrics_csv(replays, names))
    if args.plot:
        save_figure(bank_figure(bank), args.plot / "bank.png")
        for path, r in zip(args.logs, replays):
            save_figure(replay_figure(r), args.plot / f"{path.stem}_replay.png")
    return 0


def run_identify(args: argparse.Namespace) -> int:
    """Identify a bank from the logs' segments and write it."""
    from rover_tools.idea.bank import default_bank, load_bank, save_bank
    from rover_tools.idea.compare import compare_banks
    from rover_tools.idea.identify import auto_segments, identify_bank, parse_segments
    from rover_tools.idea.plots import bank_figure, save_figure
    from rover_tools.idea.report import write_text
    from rover_tools.logio import read_log

    outputs = [("--out", args.out), ("--report", args.report)]
    if args.report and not args.compare:
        raise ParameterError("--report needs --compare BANK")
    if args.plot:
        outputs.append(("--plot", args.plot / f"{args.out.stem}.png"))
    check_outputs(
        outputs, [*args.logs, args.compare], recorded={"--out": "bank file"}, force=args.force
    )
    logs = [read_log(path) for path in args.logs]
    specs = args.segments * len(logs) if len(args.segments) == 1 else args.segments
    if len(specs) != len(logs):
        raise ParameterError(f"{len(args.segments)} --segments for {len(logs)} logs")
    segments = [
        auto_segments(log) if spec.strip() == "auto" else parse_segments(spec, log)
        for spec, log in zip(specs, logs)
    ]
    bank = identify_bank(
        logs,
        segments,
        refine=not args.no_refine,
        tolerance=args.tolerance,
        name=args.out.stem,
        constrained=not (args.unconstrained or args.no_refine),
    )
    save_bank(args.out, bank)
    print(
        f"{args.out}: {bank.n_nominal} nominal and {bank.n_immobilization} immobilization "
        "hypotheses"
    )
    if args.compare:
        reference = default_bank() if args.compare == "published" else load_bank(args.compare)
        comparison = compare_banks(bank, reference, logs, [str(p) for p in args.logs])
        print(comparison.text())
        if args.report:
            write_text(args.report, json.dumps(comparison.as_dict(), indent=2) + "\n")
    if args.plot:
        save_figure(bank_figure(bank), args.plot / f"{args.out.stem}.png")
    return 0
