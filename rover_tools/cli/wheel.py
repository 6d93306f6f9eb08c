"""Wheel-design sub-commands: ``wheel``, ``sweep``, ``slip-curve`` and ``presets``.

Examples::

    rover-tools wheel --mass 90 --wheels 4 --radius 0.265 --width 0.45 \\
        --snow poorly-bonded-low-stiffness --slip 0.25 --json
    rover-tools sweep --width 0.1:0.5:9 --radius 0.2:0.5:7 --mass 60,75,90 \\
        --snow poorly-bonded-low-stiffness --out sweep.csv --plot sweep.png
    rover-tools slip-curve --rover frostyboy --snow well-bonded-high-stiffness \\
        --snow poorly-bonded-low-stiffness --out curve.csv --plot curve.png
    rover-tools presets

Departures from the thesis that change its numbers (README, "Departures from the thesis"):

* SI units throughout; bulldozing (eq. 3.14) follows the snow's ``bulldozing_model``:
  ``thesis-code`` (default, the cohesion term as the thesis' code evaluates it: 1000 times
  smaller than in SI; the setting the FrostyBoy logs support, ``rover-tools validate``), ``si``
  (eq. 3.14 as printed: on the table 6.2 snow FrostyBoy then has about -260 N of drawbar pull at
  every slip) or ``none``; ``--bulldozing`` overrides it.
* The rear region of the Bekker wheel uses theta_2 as eq. 3.5 states (the thesis' code ignores
  it). This reverses the conclusion of fig. 3.6b: in the well-bonded snow of table 3.3,
  widening a 60 kg rover's wheel 0.1 -> 0.4 m lowers its compaction resistance by 60 %,
  enlarging the radius 0.2 -> 0.5 m by 47 % (the thesis: radius more effective). Fig. 3.6a
  (poorly bonded snow) keeps its conclusion.
* Eq. 3.6 with the factor zm, so that k keeps its unit kPa/m (figs 3.4-3.8 in SI).
* The grouser criterion (eq. 3.16) with its two square roots the right way round: FrostyBoy's
  68 grousers suffice only above about 26 % slip.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from rover_tools.cli.arguments import check_outputs, check_plot
from rover_tools.terramechanics import Terrain, Wheel, list_presets, load_terrain
from rover_tools.terramechanics.terrain import BULLDOZING_MODELS
from rover_tools.wheel_design.rovers import Drivetrain, list_rovers, load_rover

JSON_KEYS = (
    "normal_load_N",
    "sinkage_m",
    "theta1_rad",
    "thetam_rad",
    "theta2_rad",
    "compaction_resistance_N",
    "bulldozing_resistance_N",
    "thrust_N",
    "drawbar_pull_N",
    "resistive_torque_Nm",
    "mobility_efficiency",
    "traction_coefficient",
    "motor_torque_Nm",
    "motor_current_A",
    "static_sinkage_m",
    "grousers_required",
    "grousers_sufficient",
    "status",
    "warnings",
    "bulldozing_model",
)
DEFAULT_CURVE_SNOWS = ("well-bonded-high-stiffness", "poorly-bonded-low-stiffness")


def number_list(text: str) -> np.ndarray:
    """``"start:stop:count"`` (inclusive, evenly spaced) or ``"a,b,c"`` as a float array."""
    try:
        if ":" in text:
            start, stop, count = text.split(":")
            if int(count) < 1:
                raise ValueError
            return np.linspace(float(start), float(stop), int(count))
        return np.array([float(v) for v in text.split(",")])
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected start:stop:count or a comma-separated list, got {text!r}"
        ) from None


def _add_bulldozing_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--bulldozing",
        choices=BULLDOZING_MODELS,
        help="bulldozing model of eq. 3.14, overriding the snow's bulldozing_model "
        "(thesis-code: cohesion term as the thesis' code, the default the FrostyBoy logs "
        "support; si: as printed, in SI; none)",
    )


def _terrain(args: argparse.Namespace, snow: str) -> Terrain:
    terrain = load_terrain(snow)
    if args.bulldozing is not None:
        terrain = terrain.with_values(bulldozing_model=args.bulldozing)
    return terrain


def _add_rover_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--rover",
        default="frostyboy",
        help="rover preset or TOML file giving the defaults below (default: frostyboy)",
    )
    parser.add_argument("--mass", type=float, help="rover mass [kg]")
    parser.add_argument("--wheels", type=int, help="number of wheels sharing the weight")
    parser.add_argument("--radius", type=float, help="wheel radius [m]")
    parser.add_argument("--width", type=float, help="wheel width [m]")
    parser.add_argument("--grousers", type=int, help="number of grousers")
    parser.add_argument("--grouser-height", type=float, help="grouser height [m]")


def _design_parser(
    subparsers: argparse._SubParsersAction, name: str, summary: str, title: str
) -> argparse.ArgumentParser:
    """A calculator sub-command whose help states the departures from the thesis, with the
    ``--bulldozing`` option."""
    departures = "Departures" + __doc__.split("Departures", 1)[1]
    parser = subparsers.add_parser(
        name,
        help=summary,
        description=f"{title}\n\n{departures}",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _add_bulldozing_option(parser)
    return parser


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the wheel-design sub-commands to the ``rover-tools`` parser."""
    wheel = _design_parser(
        subparsers, "wheel", "one wheel operating point", "One operating point of the calculator."
    )
    _add_rover_options(wheel)
    wheel.add_argument("--snow", required=True, help="snow preset or terrain TOML file")
    wheel.add_argument("--slip", type=float, default=0.2, help="slip ratio in [-1, 1]")
    wheel.add_argument("--gear-ratio", type=float, help="gearbox ratio (motor turns per wheel)")
    wheel.add_argument("--gearbox-efficiency", type=float, help="gearbox efficiency in (0, 1]")
    wheel.add_argument("--json", action="store_true", help="print the results as JSON")
    wheel.set_defaults(func=run_wheel)

    sweep_parser = _design_parser(
        subparsers,
        "sweep",
        "width x radius x mass sweep",
        "Width x radius x mass sweep (figs 3.6-3.8).",
    )
    sweep_parser.add_argument("--width", type=number_list, required=True, help="widths [m]")
    sweep_parser.add_argument("--radius", type=number_list, required=True, help="radii [m]")
    sweep_parser.add_argument("--mass", type=number_list, required=True, help="masses [kg]")
    sweep_parser.add_argument("--wheels", type=int, default=4, help="number of wheels")
    sweep_parser.add_argument("--snow", required=True, help="snow preset or terrain TOML file")
    sweep_parser.add_argument("--slip", type=float, default=0.25, help="slip ratio in [-1, 1]")
    sweep_parser.add_argument("--out", help="CSV file to write")
    sweep_parser.add_argument("--plot", help="PNG file to write")
    sweep_parser.set_defaults(func=run_sweep)

    curve = _design_parser(
        subparsers,
        "slip-curve",
        "forces against slip for one or more snows",
        "Forces against slip (thesis fig. 3.4).",
    )
    _add_rover_options(curve)
    curve.add_argument(
        "--snow",
        action="append",
        help="snow preset or TOML file, repeatable (default: the two snows of thesis table 3.3)",
    )
    curve.add_argument("--slips", type=number_list, default=np.linspace(0.0, 1.0, 21), help="slips")
    curve.add_argument("--out", help="CSV file to write")
    curve.add_argument("--plot", help="PNG file to write")
    curve.set_defaults(func=run_slip_curve)

    presets = subparsers.add_parser("presets", help="list the snow and rover presets")
    presets.set_defaults(func=run_presets)


def _rover_setup(args: argparse.Namespace) -> tuple[float, int, Wheel, Drivetrain]:
    rover = load_rover(args.rover)
    wheel = Wheel(
        radius_m=args.radius if args.radius is not None else rover.wheel.radius_m,
        width_m=args.width if args.width is not None else rover.wheel.width_m,
        n_grousers=args.grousers if args.grousers is not None else rover.wheel.n_grousers,
        grouser_height_m=(
            args.grouser_height if args.grouser_height is not None else rover.wheel.grouser_height_m
        ),
    )
    drive = rover.drivetrain
    if (
        getattr(args, "gear_ratio", None) is not None
        or getattr(args, "gearbox_efficiency", None) is not None
    ):
        drive = Drivetrain(
            gear_ratio=args.gear_ratio if args.gear_ratio is not None else drive.gear_ratio,
            gearbox_efficiency=(
                args.gearbox_efficiency
                if args.gearbox_efficiency is not None
                else drive.gearbox_efficiency
            ),
            torque_constant_Nm_per_A=drive.torque_constant_Nm_per_A,
            current_limit_A=drive.current_limit_A,
        )
    mass = args.mass if args.mass is not None else rover.mass_kg
    wheels = args.wheels if args.wheels is not None else rover.n_wheels
    return mass, wheels, wheel, drive


def _json_value(value: object) -> object:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _text_value(value: object) -> str:
    if isinstance(value, float):
        return "-" if math.isnan(value) else f"{value:.4g}"
    if isinstance(value, list):
        return "; ".join(value) if value else "none"
    return str(value)


def run_wheel(args: argparse.Namespace) -> int:
    from rover_tools.wheel_design import design_point

    mass, wheels, wheel, drive = _rover_setup(args)
    point = design_point(mass, wheels, wheel, _terrain(args, args.snow), args.slip, drive)
    values = point.as_dict()
    if args.json:
        print(json.dumps({key: _json_value(values[key]) for key in JSON_KEYS}, indent=2))
        return 0
    for key in JSON_KEYS:
        print(f"{key:26s} {_text_value(values[key])}")
    for warning in point.warnings:
        print(f"WARNING: {warning}", file=sys.stderr)
    return 0


def run_sweep(args: argparse.Namespace) -> int:
    from rover_tools.wheel_design import plot_sweep, sweep

    check_plot("--plot", args.plot)
    check_outputs([("--out", args.out), ("--plot", args.plot)], [args.snow])
    result = sweep(
        _terrain(args, args.snow), args.width, args.radius, args.mass, args.slip, args.wheels
    )
    if args.out:
        result.to_csv(args.out)
    if args.plot:
        plot_sweep(result, args.plot)
    stuck = int(np.count_nonzero(result.status != "ok"))
    print(f"{result.status.size} wheel designs solved, {stuck} immobilized")
    negative = int(np.count_nonzero((result.status == "ok") & (result.drawbar_pull_N < 0)))
    if negative:
        print(
            f"WARNING: {negative} of the mobile designs have a negative drawbar pull at slip "
            f"{args.slip:g} (bulldozing {result.bulldozing_model})",
            file=sys.stderr,
        )
    return 0


def run_slip_curve(args: argparse.Namespace) -> int:
    from rover_tools.wheel_design import (
        plot_slip_curves,
        slip_curve,
        slip_curves_to_csv,
        wheel_load_N,
    )

    snows = args.snow or list(DEFAULT_CURVE_SNOWS)
    check_plot("--plot", args.plot)
    check_outputs([("--out", args.out), ("--plot", args.plot)], [*snows, args.rover])
    mass, wheels, wheel, _ = _rover_setup(args)
    load = wheel_load_N(mass, wheels)
    rover = Path(args.rover).stem
    curves = [
        slip_curve(wheel, _terrain(args, snow), load, args.slips, rover=rover) for snow in snows
    ]
    if args.out:
        slip_curves_to_csv(curves, args.out)
    if args.plot:
        plot_slip_curves(curves, args.plot)
    if not (args.out or args.plot):
        for curve in curves:
            for n in range(curve.slip.size):
                if curve.status[n] != "ok":
                    print(f"{curve.terrain_name} slip {curve.slip[n]:.3f}: {curve.status[n]}")
                    continue
                print(
                    f"{curve.terrain_name} slip {curve.slip[n]:.3f}: drawbar pull "
                    f"{curve.drawbar_pull_N[n]:.1f} N, torque {curve.resistive_torque_Nm[n]:.2f} "
                    f"Nm, sinkage {curve.sinkage_m[n]:.4f} m ({curve.status[n]})"
                )
    return 0


def run_presets(args: argparse.Namespace) -> int:
    print("snows:")
    for name in list_presets():
        print(f"  {name:30s} {load_terrain(name).source}")
    print("rovers:")
    for name in list_rovers():
        print(f"  {name:30s} {load_rover(name).source}")
    return 0
