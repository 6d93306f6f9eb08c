"""Wheel drive model: BLDC torque-speed line, PI speed control, current limit, torque noise.

All speeds and torques are at the wheel (after the 40:1 gearbox), thesis section 6.3.2.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rover_tools.errors import ParameterError
from rover_tools.wheel_design.rovers import Drivetrain


@dataclass(frozen=True)
class MotorModel:
    """Electrical and control parameters of the four identical wheel drives.

    The drive's values come from the rover preset (:meth:`from_drivetrain`); only the noise
    and the controller settings have defaults.

    The open-loop operating point moves along the straight torque-speed line of the applied
    voltage (thesis fig. 6.3a)::

        T = slope * (omega_nl(V) - omega),   omega_nl(V) = no_load_speed_rad_s * V / rated_voltage_V

    Attributes
    ----------
    rated_voltage_V
        Design voltage of the motors, V (FrostyBoy's preset: 48 V).
    no_load_speed_rad_s
        Wheel no-load speed at the rated voltage, rad/s. FrostyBoy's preset gives 11.5 / 0.375
        rad/s, the thesis' 11.5 rad/s no-load wheel speed at 37.5 % of 48 V (section 6.3.2).
    torque_speed_slope_Nm_per_rad_s
        Magnitude of the slope of the torque-speed line at the wheel, Nm/(rad/s). Not printed in
        the thesis (read off the manufacturer's curve, fig. 6.3). For a winding of resistance
        ``R`` it is ``torque_per_amp * (rated_voltage_V / no_load_speed_rad_s) / R``; FrostyBoy's
        7.46 is the median of ``T / (11.5 - omega)`` over the FrostyBoy events' samples before
        their immobilizations with the wheel turning at 3-11 rad/s (a 0.436 ohm winding). With it
        the 18 V line reaches the current limit near standstill, where the logs' stalled wheels
        sit (thesis section 5.3).
    current_limit_A
        Motor-controller current limit, A (40 A, thesis sections 3.7 and 5.3).
    torque_per_amp_Nm_per_A
        Wheel torque per ampere of motor current, Nm/A: the motor torque constant through the
        40:1 gearbox at 80 % efficiency, 2.079 Nm/A for FrostyBoy (thesis section 5.4). The
        FrostyBoy logs derive their wheel torques from the motor current with this factor, so
        the IDeA hypotheses identified on them (thesis section 7.2) are in these units; 40 A is
        then 83 Nm at the wheel (section 3.7 quotes about 40 Nm).
    torque_noise_Nm
        Standard deviation of the zero-mean Gaussian noise added to each wheel torque, Nm (2.26 Nm,
        the residual of the measured torque-speed points, thesis fig. 6.4).
    kp_V_per_rad_s, ki_V_per_rad_s
        Gains of the closed-loop PI speed controller acting on the applied voltage, V per rad/s of
        speed error; the integral term multiplies the running sum of the error over integration
        steps (thesis section 7.4.2, footnote 5: Kp = 1, Ki = 0.01).
    closed_loop_base_voltage_V
        Voltage the PI correction is added to, V. The thesis gives only the gains; the default
        is the open-loop command of its runs, 37.5 % of 48 V.
    """

    rated_voltage_V: float
    no_load_speed_rad_s: float
    torque_speed_slope_Nm_per_rad_s: float
    current_limit_A: float
    torque_per_amp_Nm_per_A: float
    torque_noise_Nm: float = 2.26
    kp_V_per_rad_s: float = 1.0
    ki_V_per_rad_s: float = 0.01
    closed_loop_base_voltage_V: float = 0.375 * 48.0

    def __post_init__(self) -> None:
        for name in (
            "rated_voltage_V",
            "no_load_speed_rad_s",
            "torque_speed_slope_Nm_per_rad_s",
            "current_limit_A",
            "torque_per_amp_Nm_per_A",
        ):
            if not getattr(self, name) > 0:
                raise ParameterError(f"MotorModel.{name} must be > 0, got {getattr(self, name)}")
        if not self.torque_noise_Nm >= 0:
            raise ParameterError(
                f"MotorModel.torque_noise_Nm must be >= 0, got {self.torque_noise_Nm}"
            )
        for name in ("kp_V_per_rad_s", "ki_V_per_rad_s", "closed_loop_base_voltage_V"):
            if not np.isfinite(getattr(self, name)):
                raise ParameterError(f"MotorModel.{name} must be finite, got {getattr(self, name)}")

    @classmethod
    def from_drivetrain(cls, drivetrain: Drivetrain, **changes: float) -> MotorModel:
        """The drive of a rover preset (:class:`~rover_tools.wheel_design.Drivetrain`: rated
        voltage, no-load line, current limit, torque per ampere through the gearbox and the
        slope of the torque-speed line), some replaced by ``changes``.

        Raises
        ------
        ParameterError
            The preset lacks a value of the drive that ``changes`` does not give either (the
            rover is described by its preset only: no other rover's value fills the gap).
        """
        values = {
            "rated_voltage_V": drivetrain.rated_voltage_V,
            "no_load_speed_rad_s": drivetrain.no_load_speed_rad_s,
            "torque_speed_slope_Nm_per_rad_s": drivetrain.torque_speed_slope_Nm_per_rad_s,
            "current_limit_A": drivetrain.current_limit_A,
            "torque_per_amp_Nm_per_A": drivetrain.wheel_torque_per_amp_Nm_per_A,
        }
        missing = [k for k, v in values.items() if v is None and k not in changes]
        if missing:
            raise ParameterError(
                "the rover's [drivetrain] does not give the motor's "
                + ", ".join(missing)
                + " (give them in the rover preset or the scenario's [motor] section)"
            )
        known = {k: float(v) for k, v in values.items() if v is not None}
        return cls(**(known | changes))

    @property
    def torque_limit_Nm(self) -> float:
        """Wheel torque at the controller current limit, Nm."""
        return self.current_limit_A * self.torque_per_amp_Nm_per_A

    def voltage_for_speed(self, omega_rad_s: np.ndarray | float) -> np.ndarray:
        """Voltage whose no-load speed is ``omega_rad_s``, V (the feed-forward of a setpoint)."""
        return (
            np.asarray(omega_rad_s, dtype=float) * self.rated_voltage_V / self.no_load_speed_rad_s
        )

    def line_torque(self, voltage_V: np.ndarray, omega_rad_s: np.ndarray) -> np.ndarray:
        """Torque on the torque-speed line of ``voltage_V`` at wheel speed ``omega_rad_s``, Nm.

        The torque is limited to +-:attr:`torque_limit_Nm` by the controller current limit.
        """
        no_load = (
            np.asarray(voltage_V, dtype=float) * self.no_load_speed_rad_s / self.rated_voltage_V
        )
        torque = self.torque_speed_slope_Nm_per_rad_s * (no_load - np.asarray(omega_rad_s))
        return np.clip(torque, -self.torque_limit_Nm, self.torque_limit_Nm)


class SpeedController:
    """Per-wheel PI speed controller on the applied voltage (thesis section 7.4.2).

    The voltage is :attr:`MotorModel.closed_loop_base_voltage_V` plus ``Kp e + Ki sum(e)``,
    with ``e`` the setpoint minus the (noise-free) wheel speed, clipped to +-rated voltage.
    """

    def __init__(self, motor: MotorModel, n_wheels: int = 4) -> None:
        self.motor = motor
        self.error_sum = np.zeros(n_wheels)

    def voltage(self, setpoint_rad_s: np.ndarray, omega_rad_s: np.ndarray) -> np.ndarray:
        """Applied voltage for this integration step, V (updates the integral state)."""
        error = np.asarray(setpoint_rad_s, dtype=float) - omega_rad_s
        self.error_sum += error
        m = self.motor
        volts = m.closed_loop_base_voltage_V + m.kp_V_per_rad_s * error
        volts = volts + m.ki_V_per_rad_s * self.error_sum
        return np.clip(volts, -m.rated_voltage_V, m.rated_voltage_V)
