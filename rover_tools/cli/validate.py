"""``rover-tools validate``: the calculator against rover logs, for each bulldozing model.

Example::

    rover-tools validate ../shared/data/frostyboy_events/event_1_*.mat --snow simulation \\
        --csv validation.csv --plot validation.png

Prints, per bulldozing model (thesis eq. 3.14: ``thesis-code``, ``si``, ``none``), the model
torque, drawbar pull, slip and speed at the logged operating points with the residuals (logged
minus model), and names the model the logs support (the smallest drawbar-pull residual of a
rover cruising without a tow). The method is in :mod:`rover_tools.wheel_design.validation`.
"""

from __future__ import annotations

import argparse
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``validate`` sub-command to the ``rover-tools`` parser."""
    parser = subparsers.add_parser(
        "validate",
        help="model vs logged torque, slip and speed for each bulldozing model",
        description=__doc__.split("\n\n")[0],
    )
    parser.add_argument("logs", nargs="+", type=Path, metavar="LOG", help="rover log files")
    parser.add_argument("--snow", default="simulation", help="snow preset or terrain TOML file")
    parser.add_argument("--rover", default="frostyboy", help="rover preset or TOML file")
    parser.add_argument("--csv", type=Path, help="CSV file of the operating points to write")
    parser.add_argument("--plot", type=Path, help="PNG file to write")
    parser.set_defaults(func=run_validate)


def run_validate(args: argparse.Namespace) -> int:
    from rover_tools.cli.arguments import check_outputs, check_plot
    from rover_tools.logio import read_log
    from rover_tools.terramechanics import load_terrain
    from rover_tools.wheel_design.rovers import load_rover
    from rover_tools.wheel_design.validation import validate

    check_plot("--plot", args.plot)
    check_outputs([("--csv", args.csv), ("--plot", args.plot)], [*args.logs, args.snow, args.rover])
    logs = [read_log(path) for path in args.logs]
    result = validate(logs, load_terrain(args.snow), load_rover(args.rover))
    log = result.logged
    low, high = log.cruise_torque_iqr_Nm
    print(
        f"{result.rover} on {result.snow}: {log.all_slip.size} wheel samples of {log.n_logs} "
        f"logs; cruise median slip {100 * log.cruise_slip:.1f} %, torque "
        f"{log.cruise_torque_Nm:.1f} Nm (IQR {low:.1f}-{high:.1f}), speed "
        f"{log.cruise_speed_m_s:.2f} m/s"
    )
    header = "slip[%]  logged T[Nm]  model T[Nm]  pull[N]  model slip[%]  v log/model [m/s]"
    for model in result.models:
        rms = result.rms(model.bulldozing_model)
        print(
            f"\nbulldozing {model.bulldozing_model}: at the cruise slip drawbar pull "
            f"{model.cruise_drawbar_pull_N:.1f} N, torque {model.cruise_torque_Nm:.1f} Nm; RMS "
            f"residuals torque {rms['torque_Nm']:.1f} Nm, drawbar pull "
            f"{rms['drawbar_pull_N']:.1f} N, slip {100 * rms['slip']:.1f} %, speed "
            f"{rms['speed_m_s']:.2f} m/s"
        )
        print(header)
        for n in range(log.slip.size):
            print(
                f"{100 * log.slip[n]:7.1f}  {log.torque_Nm[n]:12.1f}  {model.torque_Nm[n]:11.1f}"
                f"  {model.drawbar_pull_N[n]:7.1f}  {100 * model.slip[n]:13.1f}"
                f"  {log.speed_m_s[n]:6.2f} / {model.speed_m_s[n]:.2f}"
            )
    print(
        f"\nsupported by the logs: bulldozing_model = {result.supported_model!r} (the torque, "
        "slip and speed do not depend on the bulldozing model)"
    )
    if args.csv:
        result.to_csv(args.csv)
    if args.plot:
        from rover_tools.wheel_design.validation_plot import plot_validation

        plot_validation(result, args.plot)
    return 0
