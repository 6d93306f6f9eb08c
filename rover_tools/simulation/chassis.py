"""Normal loads and sinkages of the four wheels: rigid or roll-compliant chassis.

Thesis section 6.3.1 (eqs 6.7-6.12) and section 6.4. Wheel order ``fl, fr, rl, rr``; the wheels
of an axle are partners (``fl``-``fr``, ``rl``-``rr``).

Rigid chassis
    Both wheels of an axle sit at the same depth. Each wheel's *target* sinkage is its static
    sinkage under half the axle load plus its slip-sinkage (modified eq. 6.13). A wheel whose
    target is deeper than its partner's by more than the chassis' *hold margin* is *held*
    above it by its partner (the *supporting* wheel): the held wheel carries what the snow
    gives at the axle depth (eq. 6.12), the supporting wheel the rest of the axle load, and the
    axle sinks towards the supporting wheel's target. Within the margin (frame, wheel and snow
    compliance absorb the difference) both wheels carry half the axle load and the axle sinks
    towards the shallower target.
Rigid chassis with excavation
    A held wheel digs out the snow that would carry it (section 6.4): it bears on the snow at
    its *excavation sinkage* ``z0 - dz`` instead of ``z0 + dz``, with ``z0`` its static
    sinkage under the load it carried in the previous step (at most the static part of the
    axle depth) and ``dz = f z0`` its slip-sinkage term (``f`` from eq. 6.13). Its load, drawbar
    pull and resistive torque are evaluated there. As it slips, its load falls, so does its
    ``z0``, and the load moves onto its partner: the positive feedback between slip and weight
    transfer the thesis describes, which lifts the wheel clear of the snow.
Roll-compliant chassis
    Each wheel carries half its axle load and sinks towards its own target.

In both, the depth (the part of the sinkage that includes slip-sinkage) changes by at most what
gravity allows in one step: each wheel's sinking speed changes by at most ``g dt`` per step.
A rover at rest keeps its wheels in their ruts: no fresh snow comes under them and compacted
snow does not spring back, so their depth can grow but not shrink until the rover moves again
(without this a stalled wheel rises and sinks by a centimetre as its slip flips between 0 and
1, and its speed chatters).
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
    hold_margin_m
        How much deeper than its partner's a wheel's target sinkage must be for the rigid
        chassis to hold it up, m. Not in the thesis, whose chassis holds a wheel up at any
        difference: with excavation and a margin of 3 mm or less the torque noise alone
        immobilizes FrostyBoy on uniform snow within about 1 s of the start (fig6_12.toml
        without its step, seeds 0-3). 1 cm: on uniform snow the noise moves the targets of an
        axle's wheels apart by at most 4 mm (99 % of the steps under 2.6 mm), the k step of
        fig. 6.12 (40 to 65 kPa/m) by 5-8 cm.
    """

    chassis: str = "rigid"
    excavation: bool = True
    slip_sinkage: str = "modified"
    S: float = 1.82
    load_slip: str = "own"
    hold_margin_m: float = 0.01

    def __post_init__(self) -> None:
        if self.chassis not in CHASSIS_MODELS:
            raise ParameterError(f"chassis must be one of {CHASSIS_MODELS}, got {self.chassis!r}")
        if self.load_slip not in LOAD_SLIP_CHOICES:
            raise ParameterError(f"load_slip must be one of {LOAD_SLIP_CHOICES}")
        if not self.hold_margin_m >= 0:
            raise ParameterError(f"hold_margin_m must be >= 0, got {self.hold_margin_m}")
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
    previous_load_N: np.ndarray | None = None,
    at_rest: bool = False,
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
    previous_load_N
        Load of each wheel in the previous step, N (half the axle load when ``None``); the
        static sinkage of an excavating wheel follows it.
    at_rest
        Whether the rover stands still: the wheels then stay in their ruts (depth cannot
        shrink).
    """
    factor = sinkage.factor(slip)
    load_slip = slip if sinkage.load_slip == "own" else np.full(4, slip[0])
    half = 0.5 * axle_load_N
    target_half = model.equilibrium_sinkage(half, load_slip, k, c) * (1.0 + factor)
    floor = depth_m if at_rest else 0.0
    if sinkage.chassis == "roll-compliant":
        depth, speed = rate_limited(depth_m, speed_m_s, np.maximum(target_half, floor), dt_s)
        return Contact(depth, speed, half, depth, np.zeros(4, dtype=bool))

    held = target_half > target_half[PARTNER] + sinkage.hold_margin_m
    excavating = held & sinkage.excavation
    carried = half if previous_load_N is None else previous_load_N
    own_static = model.equilibrium_sinkage(carried, load_slip, k, c)

    def held_sinkage(depth: np.ndarray) -> np.ndarray:
        """Sinkage at which each wheel bears on the snow: the excavation sinkage of an
        excavating held wheel, the axle depth otherwise."""
        static = np.minimum(own_static, depth / (1.0 + factor))
        return np.where(excavating, np.maximum(static * (1.0 - factor), 0.0), depth)

    held_load = np.clip(model(held_sinkage(depth_m), slip, k, c)[0], 0.0, axle_load_N)
    load = np.where(
        held, held_load, np.where(held[PARTNER], axle_load_N - held_load[PARTNER], half)
    )
    target = model.equilibrium_sinkage(load, load_slip, k, c) * (1.0 + factor)
    axle_target = np.where(
        held, target[PARTNER], np.where(held[PARTNER], target, np.minimum(target, target[PARTNER]))
    )
    depth, speed = rate_limited(depth_m, speed_m_s, np.maximum(axle_target, floor), dt_s)
    force_sinkage = held_sinkage(depth)
    return Contact(depth, speed, load, force_sinkage, held)
