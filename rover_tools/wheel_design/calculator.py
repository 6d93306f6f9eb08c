"""One operating point of the wheel-design calculator (thesis section 3.7)."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy.constants import g as STANDARD_GRAVITY

from rover_tools.errors import ParameterError
from rover_tools.terramechanics import Terrain, Wheel, minimum_grousers, solve_wheel
from rover_tools.wheel_design.rovers import Drivetrain


@dataclass(frozen=True)
class DesignPoint:
    """Everything the calculator reports for one rover, wheel, snow and slip (per wheel).

    Attributes
    ----------
    normal_load_N
        Weight carried by each wheel, ``m g / n_wheels``, N.
    sinkage_m, static_sinkage_m
        Sinkage with and without the terrain's slip-sinkage, m.
    theta1_rad, thetam_rad, theta2_rad
        Entry, maximum-stress and exit angles, rad.
    compaction_resistance_N, bulldozing_resistance_N, thrust_N, drawbar_pull_N
        Forces, N (resistances positive opposing motion).
    resistive_torque_Nm
        Torque the wheel must be driven with, Nm.
    mobility_efficiency
        Drawbar pull per resistive torque, N/Nm (thesis section 3.7, fig. 3.8).
    traction_coefficient
        Drawbar pull per wheel load, dimensionless.
    motor_torque_Nm
        Motor torque through the gearbox ratio and efficiency, Nm.
    motor_current_A
        Motor current, A (None without a torque constant).
    grousers_required
        Bound of eq. 3.16 on the grouser count (``inf`` without grousers).
    grousers_sufficient
        Whether the wheel has more grousers than required.
    status
        ``"ok"`` or ``"immobilized"`` (the snow cannot carry the load above the axle).
    """

    normal_load_N: float
    sinkage_m: float
    static_sinkage_m: float
    theta1_rad: float
    thetam_rad: float
    theta2_rad: float
    compaction_resistance_N: float
    bulldozing_resistance_N: float
    thrust_N: float
    drawbar_pull_N: float
    resistive_torque_Nm: float
    mobility_efficiency: float
    traction_coefficient: float
    motor_torque_Nm: float
    motor_current_A: float | None
    grousers_required: float
    grousers_sufficient: bool
    status: str

    def as_dict(self) -> dict[str, float | bool | str | None]:
        """The fields by name (JSON-ready apart from an infinite grouser bound)."""
        return asdict(self)


def wheel_load_N(mass_kg: float, n_wheels: int) -> float:
    """Weight per wheel, N, of a rover of ``mass_kg`` on ``n_wheels`` equally loaded wheels."""
    if not mass_kg > 0:
        raise ParameterError(f"rover mass must be > 0 kg, got {mass_kg}")
    if int(n_wheels) != n_wheels or n_wheels < 1:
        raise ParameterError(f"number of wheels must be an integer >= 1, got {n_wheels}")
    return mass_kg * STANDARD_GRAVITY / n_wheels


def design_point(
    mass_kg: float,
    n_wheels: int,
    wheel: Wheel,
    terrain: Terrain,
    slip: float,
    drivetrain: Drivetrain | None = None,
) -> DesignPoint:
    """Solve one wheel of a rover for its share of the weight at a slip.

    Parameters
    ----------
    mass_kg
        Rover mass, kg.
    n_wheels
        Number of wheels sharing the weight.
    wheel
        Wheel geometry.
    terrain
        Snow.
    slip
        Slip ratio, in [-1, 1] (thesis eq. 5.3).
    drivetrain
        Gearbox and motor for the motor torque and current (a direct drive when None).
    """
    drivetrain = drivetrain or Drivetrain()
    load = wheel_load_N(mass_kg, n_wheels)
    state = solve_wheel(wheel, terrain, load, slip)
    torque = state.resistive_torque_Nm
    required = float(
        minimum_grousers(wheel.radius_m, wheel.grouser_height_m, state.sinkage_m, slip)
    )
    current = drivetrain.motor_current_A(torque)
    return DesignPoint(
        normal_load_N=load,
        sinkage_m=state.sinkage_m,
        static_sinkage_m=state.static_sinkage_m,
        theta1_rad=state.theta1_rad,
        thetam_rad=state.thetam_rad,
        theta2_rad=state.theta2_rad,
        compaction_resistance_N=state.compaction_resistance_N,
        bulldozing_resistance_N=state.bulldozing_resistance_N,
        thrust_N=state.thrust_N,
        drawbar_pull_N=state.drawbar_pull_N,
        resistive_torque_Nm=torque,
        mobility_efficiency=mobility_efficiency(state.drawbar_pull_N, torque),
        traction_coefficient=state.drawbar_pull_N / load,
        motor_torque_Nm=float(drivetrain.motor_torque_Nm(torque)),
        motor_current_A=None if current is None else float(current),
        grousers_required=required,
        grousers_sufficient=bool(wheel.n_grousers > required),
        status=state.status,
    )


def mobility_efficiency(
    drawbar_pull_N: np.ndarray | float, torque_Nm: np.ndarray | float
) -> np.ndarray | float:
    """Drawbar pull per resistive torque, N/Nm (thesis section 3.7); 0 where the torque is 0."""
    torque = np.asarray(torque_Nm, dtype=float)
    safe = np.where(torque != 0, torque, 1.0)
    ratio = np.where(torque != 0, np.asarray(drawbar_pull_N) / safe, 0.0)
    return float(ratio) if ratio.ndim == 0 else ratio
