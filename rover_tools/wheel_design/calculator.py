"""One operating point of the wheel-design calculator (thesis section 3.7)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy.constants import g as STANDARD_GRAVITY

from rover_tools.errors import ParameterError
from rover_tools.terramechanics import (
    STATUS_IMMOBILIZED,
    Terrain,
    Wheel,
    minimum_grousers,
    solve_wheel,
)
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
        ``"ok"`` or ``"immobilized"`` (the snow cannot carry the load above the axle). An
        immobilized point has no equilibrium: its sinkages, angles, forces, torques and the
        quantities derived from them are NaN (``null`` in JSON, empty in CSV).
    warnings
        What an engineer must not overlook (:func:`design_warnings`): immobilized, negative
        drawbar pull, torque above the motor's limit, grousers insufficient.
    bulldozing_model
        The terrain's bulldozing model the point was computed with (eq. 3.14).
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
    warnings: tuple[str, ...] = ()
    bulldozing_model: str = ""

    def as_dict(self) -> dict[str, float | bool | str | None]:
        """The fields by name (JSON-ready apart from NaN and an infinite grouser bound)."""
        values = asdict(self)
        values["warnings"] = list(self.warnings)
        return values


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
    values = {
        "sinkage_m": state.sinkage_m,
        "static_sinkage_m": state.static_sinkage_m,
        "theta1_rad": state.theta1_rad,
        "thetam_rad": state.thetam_rad,
        "theta2_rad": state.theta2_rad,
        "compaction_resistance_N": state.compaction_resistance_N,
        "bulldozing_resistance_N": state.bulldozing_resistance_N,
        "thrust_N": state.thrust_N,
        "drawbar_pull_N": state.drawbar_pull_N,
        "resistive_torque_Nm": torque,
        "mobility_efficiency": float(mobility_efficiency(state.drawbar_pull_N, torque)),
        "traction_coefficient": state.drawbar_pull_N / load,
        "motor_torque_Nm": float(drivetrain.motor_torque_Nm(torque)),
        "grousers_required": required,
    }
    immobilized = state.status == STATUS_IMMOBILIZED
    if immobilized:
        values = dict.fromkeys(values, math.nan)
    point = DesignPoint(
        normal_load_N=load,
        **values,
        motor_current_A=None if current is None or immobilized else float(current),
        grousers_sufficient=bool(not immobilized and wheel.n_grousers > required),
        status=state.status,
        bulldozing_model=terrain.wheel_terrain.bulldozing_model,
    )
    return dataclasses.replace(point, warnings=design_warnings(point, wheel, drivetrain))


def design_warnings(point: DesignPoint, wheel: Wheel, drivetrain: Drivetrain) -> tuple[str, ...]:
    """The warnings of an operating point, most severe first.

    * ``immobilized``: the snow cannot carry the wheel's load above its axle;
    * negative drawbar pull: the wheel cannot pull the rover at this slip (it needs a push);
    * torque above the motor's limit: the wheel torque exceeds what the drivetrain delivers at
      its current limit (:attr:`Drivetrain.torque_limit_Nm`);
    * grousers insufficient: fewer grousers than eq. 3.16 requires.
    """
    if point.status == STATUS_IMMOBILIZED:
        return ("immobilized: the snow cannot carry the load above the wheel's axle",)
    warnings = []
    if point.drawbar_pull_N < 0:
        warnings.append(
            f"negative drawbar pull ({point.drawbar_pull_N:.1f} N): the wheel cannot pull the "
            "rover at this slip"
        )
    limit = drivetrain.torque_limit_Nm
    if limit is not None and point.resistive_torque_Nm > limit:
        warnings.append(
            f"torque {point.resistive_torque_Nm:.1f} Nm above the motor's limit {limit:.1f} Nm "
            f"({drivetrain.current_limit_A:g} A)"
        )
    if not point.grousers_sufficient:
        warnings.append(
            f"grousers insufficient: {wheel.n_grousers} on the wheel, eq. 3.16 needs more than "
            f"{point.grousers_required:.1f}"
        )
    return tuple(warnings)


def mobility_efficiency(
    drawbar_pull_N: np.ndarray | float, torque_Nm: np.ndarray | float
) -> np.ndarray | float:
    """Drawbar pull per resistive torque, N/Nm (thesis section 3.7); 0 where the torque is 0."""
    torque = np.asarray(torque_Nm, dtype=float)
    safe = np.where(torque != 0, torque, 1.0)
    ratio = np.where(torque != 0, np.asarray(drawbar_pull_N) / safe, 0.0)
    return float(ratio) if ratio.ndim == 0 else ratio
