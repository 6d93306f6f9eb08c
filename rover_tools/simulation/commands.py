"""Drive commands of a run: open-loop voltage or closed-loop speed setpoints per wheel.

A command is a schedule of wheel-speed setpoints (closed loop) or voltage fractions (open loop)
for the left and right sides, optionally changed at given times (a turn, thesis section 7.4.2),
and an optional reaction to the immobilization detector (all wheels to one low setpoint).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rover_tools.errors import ParameterError
from rover_tools.simulation.kinematics import LEFT

MOTOR_MODES = ("open-loop", "closed-loop")


@dataclass(frozen=True)
class SideCommand:
    """Command values for the left and right wheels from ``time_s`` on.

    In open loop the values are fractions of the rated voltage (0.375 = 37.5 %); in closed loop
    they are wheel-speed setpoints, rad/s. With ``ramp_s`` > 0 the command moves linearly from
    the previous command's values to these over ``ramp_s`` seconds from ``time_s`` (a commanded
    stop); otherwise it changes at once.
    """

    time_s: float
    left: float
    right: float
    ramp_s: float = 0.0

    def __post_init__(self) -> None:
        if not np.all(np.isfinite([self.time_s, self.left, self.right, self.ramp_s])):
            raise ParameterError(
                f"command time_s, left, right and ramp_s must be finite, got {self.time_s}, "
                f"{self.left}, {self.right}, {self.ramp_s}"
            )
        if self.ramp_s < 0:
            raise ParameterError(f"command ramp_s must be >= 0, got {self.ramp_s}")


@dataclass(frozen=True)
class DriveCommand:
    """The drive schedule of a run.

    Attributes
    ----------
    mode
        ``"open-loop"`` (fixed voltage, thesis section 6.3.2) or ``"closed-loop"`` (PI speed
        control, thesis section 7.4.2).
    schedule
        Command changes in time order; the first one must start at 0 s.
    detector_reaction_rad_s
        When set, the setpoint of all four wheels once the immobilization detector flags
        (closed-loop speed, rad/s; converted to the matching voltage in open loop). ``None``: no
        reaction.
    """

    mode: str = "open-loop"
    schedule: tuple[SideCommand, ...] = field(default=(SideCommand(0.0, 0.375, 0.375),))
    detector_reaction_rad_s: float | None = None

    def __post_init__(self) -> None:
        if self.mode not in MOTOR_MODES:
            raise ParameterError(f"motor mode must be one of {MOTOR_MODES}, got {self.mode!r}")
        if not self.schedule or self.schedule[0].time_s != 0.0:
            raise ParameterError("the command schedule must start at time 0 s")
        times = [c.time_s for c in self.schedule]
        if times != sorted(times):
            raise ParameterError("the command schedule must be in time order")
        if self.mode == "open-loop":
            for c in self.schedule:
                if not (-1.0 <= c.left <= 1.0 and -1.0 <= c.right <= 1.0):
                    raise ParameterError("open-loop voltage fractions must be in [-1, 1]")

    def drives_forward(self) -> bool:
        """Whether every command (and the detector reaction) is >= 0."""
        values = [v for c in self.schedule for v in (c.left, c.right)]
        if self.detector_reaction_rad_s is not None:
            values.append(self.detector_reaction_rad_s)
        return min(values) >= 0

    def _in_force(self, t_s: float) -> tuple[SideCommand, SideCommand]:
        """The command in force at ``t_s`` and the one before it."""
        previous = current = self.schedule[0]
        for c in self.schedule[1:]:
            if c.time_s <= t_s:
                previous, current = current, c
        return previous, current

    def target_values(self, t_s: float) -> np.ndarray:
        """Per-wheel command in force at ``t_s``, shape ``(4,)``: the end value of a ramp."""
        current = self._in_force(t_s)[1]
        return np.where(LEFT, current.left, current.right)

    def values(self, t_s: float) -> np.ndarray:
        """Per-wheel command at time ``t_s``, shape ``(4,)`` (fractions or rad/s)."""
        previous, current = self._in_force(t_s)
        left, right = current.left, current.right
        if current.ramp_s > 0 and t_s < current.time_s + current.ramp_s:
            w = (t_s - current.time_s) / current.ramp_s
            left = previous.left + w * (current.left - previous.left)
            right = previous.right + w * (current.right - previous.right)
        return np.where(LEFT, left, right)
