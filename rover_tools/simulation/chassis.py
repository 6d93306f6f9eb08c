"""Normal loads and sinkages of the four wheels: rigid or roll-compliant chassis.

Thesis section 6.3.1 (eqs 6.7-6.12) and section 6.4. Wheel order ``fl, fr, rl, rr``; the wheels
of an axle are partners (``fl``-``fr``, ``rl``-``rr``).

Rigid chassis
    Both wheels of an axle sit at the same depth. Each wheel's *target* sinkage is its static
    sinkage under half the axle load plus its slip-sinkage (modified eq. 6.13). The wheel with
    the larger target is *held* above it by its partner (the *supporting* wheel); the held
    wheel carries what the snow gives at that depth (eq. 6.12), the supporting wheel the rest
    of the axle load, and the axle sinks towards the supporting wheel's target.
Rigid chassis with excavation
    The held wheel works at its *excavation sinkage* ``z0 - dz`` instead of ``z0 + dz``
    (section 6.4), where ``z0 = depth / (1 + f)`` is the static part of its depth and
    ``dz = f z0`` its slip-sinkage term (``f`` from eq. 6.13); its load and forces are
    evaluated there. The excavated share of ``dz`` grows with the depth by which the chassis
    holds the wheel above its own target, up to all of it when that deficit reaches ``dz``
    (with no deficit the load is evaluated at ``z0`` and the forces at the depth), so that
    the load and forces stay continuous when the wheels swap roles.
Roll-compliant chassis
    Each wheel carries half its axle load and sinks towards its own target.

In both, the depth (the part of the sinkage that includes slip-sinkage) changes by at most what
gravity allows in one step: each wheel's sinking speed changes by at most ``g dt`` per step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rover_tools.errors import ParameterError
from rover_tools.simulation.kinematics import G
from rover_tools.simulation.rover import CHASSIS_MODELS
from rover_tools.simulation.wheel_model import WheelTerrainModel
from rover_tools.terramechanics.slip_sinkage import slip_sinkage

PARTNER = np.array([1, 0, 3, 2])
"""Index of the other wheel of the same axle, for ``fl, fr, rl, rr``."""

LOAD_SLIP_CHOICES = ("own", "front-left")


@dataclass(frozen=True)
class SinkageModel:
    """How the wheels share the load and sink.

    Attributes
    ----------
    chassis
        ``"rigid"`` or ``"roll-compliant"`` (:data:`~rover_tools.simulation.rover.CHASSIS_MODELS`).
    excavation
        Whether a held wheel of the rigid chassis works at its excavation sinkage (section 6.4).
    slip_sinkage
        Slip-sinkage law: ``"modified"`` (eq. 6.13, default), ``"lyasko"`` (eq. 3.15) or
        ``"none"``.
    S
        Slip-sinkage coefficient (table 6.2: 1.82; the thesis' MATLAB code uses 1).
    load_slip
        Slip used for ``theta_m`` when solving the static sinkages: ``"own"`` (each wheel's, as
        the text says) or ``"front-left"`` (the front-left wheel's for all, as the MATLAB code
        does in two of its load loops).
    """

    chassis: str = "rigid"
    excavation: bool = True
    slip_sinkage: str = "modified"
    S: float = 1.82
    load_slip: str = "own"

    def __post_init__(self) -> None:
        if self.chassis not in CHASSIS_MODELS:
            raise ParameterError(f"chassis must be one of {CHASSIS_MODELS}, got {self.chassis!r}")
        if self.load_slip not in LOAD_SLIP_CHOICES:
            raise ParameterError(f"load_slip must be one of {LOAD_SLIP_CHOICES}")
        slip_sinkage(1.0, 0.5, self.S, self.slip_sinkage)

    def factor(self, slip: np.ndarray) -> np.ndarray:
        """Slip-sinkage per metre of static sinkage, ``dz / z0`` (eq. 6.13 / 3.15)."""
        return slip_sinkage(1.0, slip, self.S, self.slip_sinkage)


@dataclass
class Contact:
    """Load sharing of one step.

    Attributes
    ----------
    depth_m
        Updated depth of each wheel (static plus slip-sinkage), m.
    sinking_speed_m_s
        Updated sinking speed of each wheel, m/s (positive downwards).
    load_N
        Normal load carried by each wheel, N.
    force_sinkage_m
        Sinkage at which each wheel's drawbar pull and resistive torque are evaluated, m (the
        excavation sinkage for a held, excavating wheel; the depth otherwise).
    held
        Whether each wheel is held above its target by its partner (rigid chassis only).
    """

    depth_m: np.ndarray
    sinking_speed_m_s: np.ndarray
    load_N: np.ndarray
    force_sinkage_m: np.ndarray
    held: np.ndarray


def rate_limited(
    depth_m: np.ndarray, speed_m_s: np.ndarray, target_m: np.ndarray, dt_s: float
) -> tuple[np.ndarray, np.ndarray]:
    """Move ``depth_m`` towards ``target_m`` with the speed changing by at most ``g dt`` per step.

    Returns the new depth (m) and speed (m/s); the target is reached without overshoot.
    """
    wanted = (target_m - depth_m) / dt_s
    speed = np.clip(wanted, speed_m_s - G * dt_s, speed_m_s + G * dt_s)
    speed = np.where(wanted >= 0, np.clip(speed, 0.0, wanted), np.clip(speed, wanted, 0.0))
    return depth_m + speed * dt_s, speed


def distribute(
    model: WheelTerrainModel,
    sinkage: SinkageModel,
    axle_load_N: np.ndarray,
    slip: np.ndarray,
    k: np.ndarray,
    c: np.ndarray,
    depth_m: np.ndarray,
    speed_m_s: np.ndarray,
    dt_s: float,
) -> Contact:
    """Loads and sinkages of the four wheels for one integration step.

    Parameters
    ----------
    model
        Wheel-terrain forces.
    sinkage
        Chassis and slip-sinkage options.
    axle_load_N
        Load of each wheel's axle (eqs 6.10-6.11), N, shape ``(4,)``.
    slip
        Slip of each wheel.
    k, c
        Terrain stiffness (kPa/m) and cohesion (kPa) under each wheel.
    depth_m, speed_m_s
        Depth and sinking speed of each wheel at the start of the step.
    dt_s
        Integration step, s.
    """
    factor = sinkage.factor(slip)
    load_slip = slip if sinkage.load_slip == "own" else np.full(4, slip[0])
    half = 0.5 * axle_load_N
    target_half = model.equilibrium_sinkage(half, load_slip, k, c) * (1.0 + factor)
    if sinkage.chassis == "roll-compliant":
        depth, speed = rate_limited(depth_m, speed_m_s, target_half, dt_s)
        return Contact(depth, speed, half, depth, np.zeros(4, dtype=bool))

    held = target_half > target_half[PARTNER]
    excavating = held & sinkage.excavation

    def held_sinkages(depth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Sinkages of the load and of the forces (the depth unless excavating)."""
        static = depth / (1.0 + factor)
        slip_part = factor * static
        deficit = np.maximum(target_half - depth, 0.0)
        share = np.minimum(deficit / np.maximum(slip_part, 1e-12), 1.0)
        load_at = np.where(excavating, static - share * slip_part, depth)
        forces_at = np.where(excavating, depth - 2.0 * share * slip_part, depth)
        return load_at, forces_at

    held_load = np.clip(model(held_sinkages(depth_m)[0], slip, k, c)[0], 0.0, axle_load_N)
    load = np.where(
        held, held_load, np.where(held[PARTNER], axle_load_N - held_load[PARTNER], half)
    )
    target = model.equilibrium_sinkage(load, load_slip, k, c) * (1.0 + factor)
    axle_target = np.where(
        held, target[PARTNER], np.where(held[PARTNER], target, np.minimum(target, target[PARTNER]))
    )
    depth, speed = rate_limited(depth_m, speed_m_s, axle_target, dt_s)
    force_sinkage = held_sinkages(depth)[1]
    return Contact(depth, speed, load, force_sinkage, held)
