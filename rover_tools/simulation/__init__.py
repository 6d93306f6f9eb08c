"""Truth model of a skid-steer four-wheel rover on variable snow (thesis chapter 6). No Qt.

Rigid-body longitudinal and yaw dynamics (eqs 6.1-6.6) with pitch and acceleration weight
transfer (eqs 6.7-6.11), a rigid chassis (eq. 6.12, with optional excavation sinkage) or a
roll-compliant one, the terramechanics of :mod:`rover_tools.terramechanics` through fast
tables, dynamic slip-sinkage (eq. 6.13), open-loop or PI speed-controlled BLDC drives, and
terrain that varies by steps or random walks (eqs 6.15-6.16).

Typical use::

    from rover_tools.simulation import load_scenario, simulate
    result = simulate(load_scenario("fig6_12"), seed=1)
    log = result.at_rate(10.0).to_rover_log()

Departures of the thesis' MATLAB truth model from its text are parameters whose defaults
follow the text: ``RoverBody.restoring_moment_Nm_per_rad_s`` (code: 100, text: 0.3),
``RoverBody.d_front_m``/``d_rear_m`` (code: 0.547/0.547, text: 0.579/0.515),
``SinkageModel.S`` (code: 1, table 6.2: 1.82), ``BulldozingOptions.cohesion`` (code: the global
cohesion), ``SinkageModel.load_slip`` (code: the front-left slip for every wheel's theta_m when
solving the loads). Bulldozing follows the snow's ``wheel_terrain.bulldozing_model``, the one
setting shared with the calculator (default ``"thesis-code"``: kPa added to N/m^3, as the code).
"""

from rover_tools.simulation.chassis import SinkageModel
from rover_tools.simulation.commands import DriveCommand, SideCommand
from rover_tools.simulation.engine import direct_model, simulate
from rover_tools.simulation.montecarlo import RunSummary, run_montecarlo, summarize
from rover_tools.simulation.motor import MotorModel
from rover_tools.simulation.plotting import plot_result
from rover_tools.simulation.result import SimulationResult
from rover_tools.simulation.rover import RoverBody
from rover_tools.simulation.scenario import Scenario, load_scenario, scenario_names
from rover_tools.simulation.terrain_field import RandomWalkSpec, TerrainField, TerrainStep
from rover_tools.simulation.wheel_model import BulldozingOptions

__all__ = [
    "BulldozingOptions",
    "DriveCommand",
    "MotorModel",
    "RandomWalkSpec",
    "RoverBody",
    "RunSummary",
    "Scenario",
    "SideCommand",
    "SimulationResult",
    "SinkageModel",
    "TerrainField",
    "TerrainStep",
    "direct_model",
    "load_scenario",
    "plot_result",
    "run_montecarlo",
    "scenario_names",
    "simulate",
    "summarize",
]
