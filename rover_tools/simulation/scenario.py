"""Scenario: everything that defines one simulated run, and its TOML file format.

A scenario file (``resources/scenarios/*.toml``) has these tables, all optional except where
noted; keys carry their units::

    name = "fig6_12"                      # required
    description = "..."
    [run]        duration_s = 15.0, dt_s = 0.01, output_rate_Hz = 10.0, seed = 0,
                 stop_speed_m_s = 0.02, initial_speed_m_s = 0.0
    [rover]      preset = "frostyboy" (a rover preset of resources/rovers or a file: mass,
                 wheel, table 6.1 chassis values, rated voltage, no-load speed and current
                 limit), chassis = "rigid" | "roll-compliant", excavation = true,
                 hold_margin_m = 0.01 (rigid chassis, see chassis.SinkageModel), and any
                 RoverBody field or wheel_width_m, n_grousers, grouser_height_m to override
                 the preset (e.g. restoring_moment_Nm_per_rad_s = 100 as the thesis' code)
    [terrain]    preset = "simulation-sinkage-ratio" (a snow preset or file),
                 k_kPa_per_m = 40.0, c_kPa = 1.2, slip_sinkage = "modified", S = 1.82,
                 load_slip = "own" | "front-left", any other terrain parameter of the
                 preset (sinkage_ratio = 0.07, phi_deg = 9, ...),
                 bulldozing_model = "thesis-code" | "si" | "none" (the terrain's setting
                 shared with the calculator, default from the preset),
                 bulldozing_cohesion = "wheel" | "global"
    [[terrain.steps]]  parameter = "k" | "c", value = 65.0, wheels = ["fl", "rr"],
                       time_s = 4.0 (or distance_m = ...)
    [terrain.random_walk]  k_sigma_kPa_per_m2 = 50, c_sigma_kPa_per_m = 1, step_m = 0.01,
                           start_time_s = 4.0, k_floor_kPa_per_m = 5, c_floor_kPa = 0.05
    [motor]      mode = "open-loop" | "closed-loop", and any MotorModel field (the wheel
                 torque per ampere and the torque-speed slope come from the rover preset)
    [[command]]  time_s = 0.0, left = 0.375, right = 0.375   (voltage fractions in open loop,
                 wheel-speed setpoints in rad/s in closed loop), ramp_s = 0.0 (a linear ramp
                 from the previous command); without [[command]]: 37.5 %
    [detector]   enabled = false, reaction_rad_s = 3.5 (omit for no reaction)
    [table]      n_sinkage = 41, n_slip = 41  (force-table resolution; k and c are exact)

Scenarios are found by file path or by preset name (the file stem in ``resources/scenarios``).
A key that is not listed here is an error naming it, never silently ignored.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path
from typing import Any

from alps_app.resources import resource_path
from rover_tools.errors import LogFormatError, ParameterError, RoverToolsError
from rover_tools.logs import WHEELS
from rover_tools.simulation.chassis import SinkageModel
from rover_tools.simulation.commands import DriveCommand, SideCommand
from rover_tools.simulation.motor import MotorModel
from rover_tools.simulation.rover import DEFAULT_ROVER, RoverBody
from rover_tools.simulation.terrain_field import RandomWalkSpec, TerrainStep
from rover_tools.simulation.wheel_model import BulldozingOptions
from rover_tools.terramechanics.presets import load_terrain
from rover_tools.terramechanics.terrain import PrestonThomas, Terrain
from rover_tools.terramechanics.wheel import Wheel
from rover_tools.wheel_design.rovers import Drivetrain, load_rover

DEFAULT_TERRAIN = "simulation-sinkage-ratio"
"""Snow preset of the simulations: thesis table 6.2 with the wheel sinkage ratio of eq. 6.14."""

SCENARIO_DIR = ("scenarios",)
"""Folder of the scenario presets under ``resources/``."""

MAX_STEPS = 1_000_000
"""Most integration steps of one run (``duration_s / dt_s``): 10 s at 10 us. About half an hour
and 400 MB of per-step results; a smaller ``dt_s`` is a typo, not a simulation."""


def default_terrain() -> Terrain:
    """The table 6.2 snow with ``lambda`` = 0.07 (eq. 6.14), ``k`` = 40 kPa/m, ``c`` = 1.2 kPa."""
    return load_terrain(DEFAULT_TERRAIN).with_values(k_kPa_per_m=40.0, c_kPa=1.2)


def preston_thomas(terrain: Terrain) -> PrestonThomas:
    """The Preston-Thomas law of a simulated terrain, whose ``k`` (kPa/m) the runs vary.

    Raises
    ------
    ParameterError
        When the terrain uses another pressure-sinkage law (Bekker).
    """
    if not isinstance(terrain.pressure, PrestonThomas):
        raise ParameterError(
            f"the simulator varies the Preston-Thomas stiffness k, but terrain "
            f"{terrain.name or terrain.source or '(unnamed)'} uses the "
            f"{terrain.pressure.model} pressure-sinkage law"
        )
    return terrain.pressure


@dataclass(frozen=True)
class TableResolution:
    """Grid sizes of the wheel-force table built for a run, in sinkage and in slip.

    The forces are affine in ``k`` and ``c``, so those axes need only their two end points.
    """

    n_sinkage: int = 41
    n_slip: int = 41

    def __post_init__(self) -> None:
        if self.n_sinkage < 3 or self.n_slip < 3:
            raise ParameterError("force tables need at least 3 sinkages and 3 slips")


@dataclass(frozen=True)
class Scenario:
    """One simulated run, fully specified.

    Attributes
    ----------
    name, description
        Identification (the description states the scenario's origin).
    rover
        Rigid-body parameters (by default those of the FrostyBoy preset, table 6.1).
    wheel
        The wheel (by default the FrostyBoy preset's: r 0.265 m, b 0.45 m).
    terrain
        The nominal terrain (table 6.2 snow), with its nominal ``k`` and ``c``.
    sinkage
        Chassis and slip-sinkage model.
    bulldozing
        Bulldozing cohesion option (the model is the terrain's ``bulldozing_model``).
    motor
        Drive parameters.
    command
        Drive schedule and detector reaction.
    steps
        Sudden changes of ``k`` or ``c``.
    random_walk
        Random walks of ``k`` and ``c`` (None: none).
    duration_s, dt_s
        Simulated time and integration step, s.
    initial_speed_m_s
        Speed of the rover at t = 0, m/s, with the wheels rolling at zero slip.
    output_rate_Hz
        Rate of the decimated output (rover-log rate), Hz.
    seed
        Default seed of the random generator (torque noise and random walks).
    detector
        Whether the immobilization detector runs along (at the output rate).
    stop_speed_m_s
        Speed under which the rover counts as immobilized, m/s.
    table
        Resolution of the wheel-force table.
    """

    name: str
    rover: RoverBody = field(default_factory=RoverBody.preset)
    wheel: Wheel = field(default_factory=lambda: load_rover(DEFAULT_ROVER).wheel)
    terrain: Terrain = field(default_factory=default_terrain)
    sinkage: SinkageModel = field(default_factory=SinkageModel)
    bulldozing: BulldozingOptions = field(default_factory=BulldozingOptions)
    motor: MotorModel = field(
        default_factory=lambda: MotorModel.from_drivetrain(load_rover(DEFAULT_ROVER).drivetrain)
    )
    command: DriveCommand = field(default_factory=DriveCommand)
    steps: tuple[TerrainStep, ...] = ()
    random_walk: RandomWalkSpec | None = None
    duration_s: float = 10.0
    dt_s: float = 0.01
    initial_speed_m_s: float = 0.0
    output_rate_Hz: float = 10.0
    seed: int = 0
    detector: bool = False
    stop_speed_m_s: float = 0.02
    table: TableResolution = field(default_factory=TableResolution)
    description: str = ""

    def __post_init__(self) -> None:
        preston_thomas(self.terrain)
        for name in ("duration_s", "dt_s", "initial_speed_m_s", "stop_speed_m_s"):
            if not math.isfinite(getattr(self, name)):
                raise ParameterError(f"scenario {name} must be finite, got {getattr(self, name)}")
        if not (self.duration_s > 0 and self.dt_s > 0 and self.dt_s < self.duration_s):
            raise ParameterError("scenario needs 0 < dt_s < duration_s")
        steps = self.duration_s / self.dt_s
        if steps > MAX_STEPS:
            raise ParameterError(
                f"scenario run: duration_s = {self.duration_s:g} s at dt_s = {self.dt_s:g} s is "
                f"{steps:.3g} integration steps, more than {MAX_STEPS:,} (use dt_s >= "
                f"{self.duration_s / MAX_STEPS:.3g} s; the shipped scenarios use 0.01 s)"
            )
        if not self.output_rate_Hz > 0:
            raise ParameterError("scenario output_rate_Hz must be > 0")
        stride = round(1.0 / (self.output_rate_Hz * self.dt_s))
        if stride < 1 or not math.isclose(
            stride * self.output_rate_Hz * self.dt_s, 1.0, rel_tol=1e-6
        ):
            raise ParameterError(
                f"scenario output_rate_Hz {self.output_rate_Hz} must divide the integration "
                f"rate 1 / dt_s = {1.0 / self.dt_s:g} Hz"
            )

    @property
    def k_nominal_kPa_per_m(self) -> float:
        """Nominal Preston-Thomas stiffness of the run's snow, kPa/m."""
        return float(preston_thomas(self.terrain).k_kPa_per_m)

    @property
    def c_nominal_kPa(self) -> float:
        """Nominal cohesion of the run's snow, kPa."""
        return float(self.terrain.shear.c_kPa)

    def replace(self, **changes: Any) -> Scenario:
        """Copy with some fields replaced."""
        return dataclasses.replace(self, **changes)


def scenario_names() -> list[str]:
    """Names of the shipped scenarios."""
    folder = resource_path(*SCENARIO_DIR)
    return sorted(p.stem for p in folder.glob("*.toml"))


def scenario_file(name_or_path: str | PathLike[str]) -> Path:
    """The file of a scenario given by path or by preset name."""
    path = Path(name_or_path)
    if path.suffix == ".toml" and (path.is_file() or path.parent != Path(".")):
        return path
    preset = resource_path(*SCENARIO_DIR, f"{path.stem}.toml")
    return preset if preset.is_file() else path


def load_scenario(name_or_path: str | PathLike[str]) -> Scenario:
    """Read a scenario from a TOML file or a preset name.

    Raises
    ------
    LogFormatError
        When the file is missing, is not valid TOML, or holds invalid values (the message
        names the file and the problem).
    """
    path = scenario_file(name_or_path)
    if not path.is_file():
        known = ", ".join(scenario_names())
        raise LogFormatError(path, f"no such scenario file or preset (presets: {known})")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise LogFormatError(path, f"not a readable TOML file: {exc}") from None
    return parse_scenario_text(text, path)


def parse_scenario_text(text: str, origin: str | PathLike[str] = "scenario") -> Scenario:
    """A scenario from the text of a TOML scenario file (an editor's content, a file's).

    Raises
    ------
    LogFormatError
        Naming ``origin`` (the file, or the editor) when the text is not TOML or holds invalid
        or unknown keys or values.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise LogFormatError(origin, f"not a readable TOML file: {exc}") from None
    try:
        return scenario_from_dict(data)
    except KeyError as exc:
        raise LogFormatError(origin, f"invalid scenario: missing key {exc}") from None
    except (RoverToolsError, TypeError, ValueError, OverflowError) as exc:
        raise LogFormatError(origin, f"invalid scenario: {exc}") from None


TOP_LEVEL_KEYS = frozenset(
    ("name", "description", "run", "rover", "terrain", "motor", "command", "detector", "table")
)
RUN_KEYS = frozenset(
    ("duration_s", "dt_s", "output_rate_Hz", "seed", "stop_speed_m_s", "initial_speed_m_s")
)
DETECTOR_KEYS = frozenset(("enabled", "reaction_rad_s"))
COMMAND_KEYS = frozenset(("time_s", "left", "right", "ramp_s"))
STEP_KEYS = frozenset(("parameter", "value", "wheels", "time_s", "distance_m"))


def _check_keys(table: str, section: dict[str, Any], allowed: frozenset[str]) -> None:
    """Raise :class:`ParameterError` naming the keys of ``section`` that are not ``allowed``."""
    extra = sorted(set(section) - allowed)
    if extra:
        raise ParameterError(
            f"unknown {table} key(s) {extra} (known: {', '.join(sorted(allowed))})"
        )


def _wheel_indices(names: list[str]) -> tuple[int, ...]:
    unknown = [n for n in names if n not in WHEELS]
    if unknown:
        raise ParameterError(f"unknown wheels {unknown} (use {', '.join(WHEELS)})")
    return tuple(WHEELS.index(n) for n in names)


WHEEL_KEYS = {
    "wheel_width_m": "width_m",
    "n_grousers": "n_grousers",
    "grouser_height_m": "grouser_height_m",
}
"""``[rover]`` keys of the wheel (the radius is ``wheel_radius_m`` of :class:`RoverBody`)."""


def _rover_and_wheel(section: dict[str, Any]) -> tuple[RoverBody, Wheel, Drivetrain]:
    body_fields = {f.name for f in dataclasses.fields(RoverBody)}
    chassis_keys = {"preset", "chassis", "excavation", "hold_margin_m"}
    extra = set(section) - body_fields - set(WHEEL_KEYS) - chassis_keys
    if extra:
        raise ParameterError(f"unknown [rover] keys {sorted(extra)}")
    preset = load_rover(section.get("preset", DEFAULT_ROVER))
    rover = RoverBody.from_rover(preset, **{k: v for k, v in section.items() if k in body_fields})
    wheel_values = {
        "radius_m": rover.wheel_radius_m,
        "width_m": preset.wheel.width_m,
        "n_grousers": preset.wheel.n_grousers,
        "grouser_height_m": preset.wheel.grouser_height_m,
    }
    wheel_values.update({WHEEL_KEYS[k]: v for k, v in section.items() if k in WHEEL_KEYS})
    return rover, Wheel(**wheel_values), preset.drivetrain


def scenario_from_dict(data: dict[str, Any]) -> Scenario:
    """Build a :class:`Scenario` from the parsed TOML tables (see the module docstring).

    Raises
    ------
    ParameterError
        When the name is missing, a key of the top level, ``[run]``, ``[detector]``,
        ``[[command]]`` or ``[[terrain.steps]]`` is unknown (a misspelt key is never ignored),
        or a value is out of range; other tables are checked by the types they build.
    """
    _check_keys("top-level", data, TOP_LEVEL_KEYS)
    if "name" not in data:
        raise ParameterError("a scenario needs a name (top-level key 'name')")
    run = dict(data.get("run", {}))
    _check_keys("[run]", run, RUN_KEYS)
    rover_section = dict(data.get("rover", {}))
    rover, wheel, drivetrain = _rover_and_wheel(rover_section)
    terrain_section = dict(data.get("terrain", {}))
    for step in terrain_section.get("steps", []):
        _check_keys("[[terrain.steps]]", step, STEP_KEYS)
    steps = tuple(
        TerrainStep(
            parameter=s["parameter"],
            value=float(s["value"]),
            wheels=_wheel_indices(list(s["wheels"])),
            time_s=s.get("time_s"),
            distance_m=s.get("distance_m"),
        )
        for s in terrain_section.pop("steps", [])
    )
    walk_section = terrain_section.pop("random_walk", None)
    walk = RandomWalkSpec(**walk_section) if walk_section is not None else None
    sinkage = SinkageModel(
        chassis=rover_section.get("chassis", "rigid"),
        excavation=bool(rover_section.get("excavation", True)),
        slip_sinkage=terrain_section.pop("slip_sinkage", "modified"),
        S=float(terrain_section.pop("S", 1.82)),
        load_slip=terrain_section.pop("load_slip", "own"),
        hold_margin_m=float(rover_section.get("hold_margin_m", 0.01)),
    )
    bulldozing = BulldozingOptions(cohesion=terrain_section.pop("bulldozing_cohesion", "wheel"))
    preset = terrain_section.pop("preset", DEFAULT_TERRAIN)
    values = {"k_kPa_per_m": 40.0, "c_kPa": 1.2}
    values.update(terrain_section)
    terrain = load_terrain(preset).with_values(**values)
    motor_section = dict(data.get("motor", {}))
    mode = motor_section.pop("mode", "open-loop")
    motor = MotorModel.from_drivetrain(drivetrain, **motor_section)
    detector = dict(data.get("detector", {}))
    _check_keys("[detector]", detector, DETECTOR_KEYS)
    commands = data.get("command", [{"time_s": 0.0, "left": 0.375, "right": 0.375}])
    for c in commands:
        _check_keys("[[command]]", c, COMMAND_KEYS)
    schedule = tuple(
        SideCommand(
            float(c["time_s"]), float(c["left"]), float(c["right"]), float(c.get("ramp_s", 0.0))
        )
        for c in commands
    )
    command = DriveCommand(mode, schedule, detector.get("reaction_rad_s"))
    return Scenario(
        name=str(data["name"]),
        description=str(data.get("description", "")),
        rover=rover,
        wheel=wheel,
        terrain=terrain,
        sinkage=sinkage,
        bulldozing=bulldozing,
        motor=motor,
        command=command,
        steps=steps,
        random_walk=walk,
        duration_s=float(run.get("duration_s", 10.0)),
        dt_s=float(run.get("dt_s", 0.01)),
        initial_speed_m_s=float(run.get("initial_speed_m_s", 0.0)),
        output_rate_Hz=float(run.get("output_rate_Hz", 10.0)),
        seed=int(run.get("seed", 0)),
        detector=bool(detector.get("enabled", False)),
        stop_speed_m_s=float(run.get("stop_speed_m_s", 0.02)),
        table=TableResolution(**data.get("table", {})),
    )
