"""Validation of the calculator against rover logs: model vs logged torque, slip and speed.

The logged operating points are the cruise samples of the logs: before each event's ``start``
(the whole log when it has none) with the rover faster than :data:`CRUISE_MIN_SPEED_M_S`, every
wheel's slip and torque pooled. They are grouped by logged slip into :data:`N_BINS` bins of equal
count; each bin's operating point is its median slip, torque and speed.

At each operating point and for each bulldozing model (thesis eq. 3.14,
:data:`~rover_tools.terramechanics.terrain.BULLDOZING_MODELS`) the calculator gives, for one
wheel carrying its share of the rover's weight on the chosen snow:

* the resistive torque at the logged slip (eq. 3.13; the bulldozing model does not enter it),
* the drawbar pull at the logged slip. A rover cruising without a tow (the logs' ``drawbar``
  channel reads below 1.2 in every event) has a drawbar pull of about zero: this is the
  residual that separates the bulldozing models,
* the slip at which the model needs the logged torque (eq. 3.13 inverted along slip),
* the ground speed ``r (1 - i) omega`` where the wheel speed ``omega`` sits on the rover's
  open-loop torque-speed line at the model torque (``T = k (omega_nl - omega)``, thesis section
  6.3.2, with the no-load speed of :data:`DRIVE_FRACTION` of the rated voltage).

Residuals are logged minus model. Slopes are not corrected for (the median pitch of the cruise
samples is within 2.5 deg of level in eight of the nine site-1 events).
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import dataclass
from os import PathLike
from pathlib import Path

import numpy as np

from alps_app.atomic import atomic_write
from rover_tools.errors import ParameterError
from rover_tools.logs import RoverLog
from rover_tools.terramechanics import Terrain, solve_wheel
from rover_tools.terramechanics.terrain import BULLDOZING_MODELS
from rover_tools.wheel_design.calculator import wheel_load_N
from rover_tools.wheel_design.rovers import Rover

CRUISE_MIN_SPEED_M_S = 1.0
"""Ground speed above which a logged sample counts as cruising, m/s."""

N_BINS = 6
"""Number of logged-slip bins (operating points)."""

DRIVE_FRACTION = 0.375
"""Fraction of the rated voltage of the logged drive (37.5 % of 48 V, thesis section 6.3.2)."""

INVERSION_SLIPS = np.linspace(-0.2, 1.0, 241)
"""Slips at which the model torque is tabulated to find the slip of a logged torque."""

VALIDATION_COLUMNS = (
    "bulldozing_model",
    "snow",
    "rover",
    "n_samples",
    "logged_slip",
    "logged_torque_Nm",
    "logged_torque_q25_Nm",
    "logged_torque_q75_Nm",
    "logged_speed_m_s",
    "model_torque_Nm",
    "model_drawbar_pull_N",
    "model_slip",
    "model_speed_m_s",
    "torque_residual_Nm",
    "drawbar_pull_residual_N",
    "slip_residual",
    "speed_residual_m_s",
    "status",
)


@dataclass(frozen=True)
class LoggedPoints:
    """The logged operating points: per slip bin, medians (and torque quartiles) of the samples.

    Every array has one entry per bin; ``all_slip``/``all_torque`` are the pooled samples (one
    per wheel and sample) and ``cruise_*`` their overall medians and torque quartiles.
    """

    slip: np.ndarray
    torque_Nm: np.ndarray
    torque_q25_Nm: np.ndarray
    torque_q75_Nm: np.ndarray
    speed_m_s: np.ndarray
    n_samples: np.ndarray
    all_slip: np.ndarray
    all_torque_Nm: np.ndarray
    cruise_slip: float
    cruise_torque_Nm: float
    cruise_torque_iqr_Nm: tuple[float, float]
    cruise_speed_m_s: float
    n_logs: int


def logged_points(logs: Sequence[RoverLog], n_bins: int = N_BINS) -> LoggedPoints:
    """Pool the cruise samples of ``logs`` and group them into ``n_bins`` slip bins.

    Raises
    ------
    ParameterError
        When no log holds a cruise sample with a recorded slip.
    """
    slips, torques, speeds = [], [], []
    for log in logs:
        end = log.events.get("start", log.n_samples)
        moving = log.v_x[:end] >= CRUISE_MIN_SPEED_M_S
        slip = log.slip[:end][moving]
        torque = log.torque[:end][moving]
        speed = np.broadcast_to(log.v_x[:end][moving, None], slip.shape)
        keep = np.isfinite(slip) & np.isfinite(torque)
        slips.append(slip[keep])
        torques.append(torque[keep])
        speeds.append(speed[keep])
    slip, torque, speed = (
        np.concatenate(a) if a else np.empty(0) for a in (slips, torques, speeds)
    )
    if slip.size < n_bins:
        raise ParameterError(
            f"the logs hold {slip.size} cruise samples with a slip (faster than "
            f"{CRUISE_MIN_SPEED_M_S} m/s before 'start'); {n_bins} are needed"
        )
    order = np.argsort(slip, kind="stable")
    groups = np.array_split(order, n_bins)
    q25, q75 = np.percentile(torque, [25, 75])
    return LoggedPoints(
        slip=np.array([np.median(slip[g]) for g in groups]),
        torque_Nm=np.array([np.median(torque[g]) for g in groups]),
        torque_q25_Nm=np.array([np.percentile(torque[g], 25) for g in groups]),
        torque_q75_Nm=np.array([np.percentile(torque[g], 75) for g in groups]),
        speed_m_s=np.array([np.median(speed[g]) for g in groups]),
        n_samples=np.array([g.size for g in groups]),
        all_slip=slip,
        all_torque_Nm=torque,
        cruise_slip=float(np.median(slip)),
        cruise_torque_Nm=float(np.median(torque)),
        cruise_torque_iqr_Nm=(float(q25), float(q75)),
        cruise_speed_m_s=float(np.median(speed)),
        n_logs=len(logs),
    )


@dataclass(frozen=True)
class ModelPoints:
    """One bulldozing model at the logged operating points (arrays per bin, see the module),
    and its torque and drawbar pull along :data:`INVERSION_SLIPS` (``curve_*``)."""

    bulldozing_model: str
    torque_Nm: np.ndarray
    drawbar_pull_N: np.ndarray
    slip: np.ndarray
    speed_m_s: np.ndarray
    status: np.ndarray
    cruise_drawbar_pull_N: float
    cruise_torque_Nm: float
    curve_torque_Nm: np.ndarray
    curve_drawbar_pull_N: np.ndarray


@dataclass(frozen=True)
class Validation:
    """Model vs logs for every bulldozing model; residuals are logged minus model."""

    snow: str
    rover: str
    logged: LoggedPoints
    models: tuple[ModelPoints, ...]

    def model(self, name: str) -> ModelPoints:
        """The results of one bulldozing model."""
        return next(m for m in self.models if m.bulldozing_model == name)

    def rms(self, name: str) -> dict[str, float]:
        """Root-mean-square residuals of one model over the bins (torque, pull, slip, speed)."""
        m, log = self.model(name), self.logged
        residuals = {
            "torque_Nm": log.torque_Nm - m.torque_Nm,
            "drawbar_pull_N": -m.drawbar_pull_N,
            "slip": log.slip - m.slip,
            "speed_m_s": log.speed_m_s - m.speed_m_s,
        }
        return {k: float(np.sqrt(np.nanmean(v**2))) for k, v in residuals.items()}

    @property
    def supported_model(self) -> str:
        """The bulldozing model with the smallest drawbar-pull residual (the torque, slip and
        speed do not depend on it)."""
        return min(
            self.models, key=lambda m: self.rms(m.bulldozing_model)["drawbar_pull_N"]
        ).bulldozing_model

    def to_csv(self, path: str | PathLike[str]) -> Path:
        """One row per model and bin with the columns of :data:`VALIDATION_COLUMNS`."""
        log = self.logged

        def write(tmp: Path) -> None:
            with tmp.open("w", newline="", encoding="utf-8") as handle:
                writer = csv.writer(handle)
                writer.writerow(VALIDATION_COLUMNS)
                for m in self.models:
                    for n in range(log.slip.size):
                        numbers = (
                            log.slip[n],
                            log.torque_Nm[n],
                            log.torque_q25_Nm[n],
                            log.torque_q75_Nm[n],
                            log.speed_m_s[n],
                            m.torque_Nm[n],
                            m.drawbar_pull_N[n],
                            m.slip[n],
                            m.speed_m_s[n],
                            log.torque_Nm[n] - m.torque_Nm[n],
                            -m.drawbar_pull_N[n],
                            log.slip[n] - m.slip[n],
                            log.speed_m_s[n] - m.speed_m_s[n],
                        )
                        text = ["" if not np.isfinite(v) else f"{v:.6g}" for v in numbers]
                        writer.writerow(
                            [m.bulldozing_model, self.snow, self.rover, int(log.n_samples[n])]
                            + text
                            + [str(m.status[n])]
                        )

        return atomic_write(path, write)


def drive_line(rover: Rover) -> tuple[float, float]:
    """No-load wheel speed (rad/s) at :data:`DRIVE_FRACTION` of the rated voltage and slope of
    the torque-speed line (Nm/(rad/s)) of a rover preset's drivetrain."""
    drive = rover.drivetrain
    omega, slope = drive.no_load_speed_rad_s, drive.torque_speed_slope_Nm_per_rad_s
    if omega is None or slope is None:
        raise ParameterError(
            f"rover {rover.name} has no torque-speed line (its [drivetrain] needs "
            "rated_voltage_V, no_load_wheel_speed_rad_s_per_V, torque_constant_Nm_per_A and "
            "winding_resistance_ohm)"
        )
    return DRIVE_FRACTION * omega, slope


def validate(
    logs: Sequence[RoverLog],
    terrain: Terrain,
    rover: Rover,
    models: Sequence[str] = BULLDOZING_MODELS,
) -> Validation:
    """The calculator's wheel at the logs' operating points, for each bulldozing model.

    Parameters
    ----------
    logs
        Rover logs (slips recorded), e.g. the FrostyBoy events.
    terrain
        The snow the rover drove on (its own ``bulldozing_model`` is replaced by each of
        ``models``).
    rover
        The rover preset of the logs (mass, wheel and drive).
    models
        Bulldozing models to compare.
    """
    logged = logged_points(logs)
    load = wheel_load_N(rover.mass_kg, rover.n_wheels)
    omega_nl, slope = drive_line(rover)
    radius = rover.wheel.radius_m
    results = []
    for name in models:
        snow = terrain.with_values(bulldozing_model=name)
        at_bins = solve_wheel(rover.wheel, snow, np.full(logged.slip.shape, load), logged.slip)
        cruise = solve_wheel(rover.wheel, snow, load, logged.cruise_slip)
        curve = solve_wheel(
            rover.wheel, snow, np.full(INVERSION_SLIPS.shape, load), INVERSION_SLIPS
        )
        model_slip = _slip_of_torque(curve.resistive_torque_Nm, logged.torque_Nm)
        torque = at_bins.resistive_torque_Nm
        omega = np.maximum(omega_nl - torque / slope, 0.0)
        results.append(
            ModelPoints(
                bulldozing_model=name,
                torque_Nm=torque,
                drawbar_pull_N=at_bins.drawbar_pull_N,
                slip=model_slip,
                speed_m_s=radius * (1.0 - logged.slip) * omega,
                status=np.asarray(at_bins.status),
                cruise_drawbar_pull_N=float(cruise.drawbar_pull_N),
                cruise_torque_Nm=float(cruise.resistive_torque_Nm),
                curve_torque_Nm=curve.resistive_torque_Nm,
                curve_drawbar_pull_N=np.where(
                    np.asarray(curve.status) == "ok", curve.drawbar_pull_N, np.nan
                ),
            )
        )
    return Validation(terrain.name, rover.name, logged, tuple(results))


def _slip_of_torque(curve_torque: np.ndarray, torque: np.ndarray) -> np.ndarray:
    """Slip at which the tabulated model torque first reaches ``torque`` (NaN outside)."""
    rising = np.maximum.accumulate(curve_torque)
    inside = (torque >= rising[0]) & (torque <= rising[-1])
    slip = np.interp(torque, rising, INVERSION_SLIPS)
    return np.where(inside, slip, np.nan)
