"""Slip, pitch and axle normal loads of a skid-steer four-wheel rover (thesis eqs 5.3, 6.7-6.11).

Wheel order is ``fl, fr, rl, rr`` everywhere (:data:`rover_tools.logs.WHEELS`).
"""

from __future__ import annotations

import numpy as np

G = 9.80665
"""Standard gravity, m/s^2."""

LEFT = np.array([True, False, True, False])
"""Mask of the left-side wheels in ``fl, fr, rl, rr`` order."""


def side_speeds(v_x: float, yaw_rate: float, track_m: float) -> np.ndarray:
    """Ground speed of each wheel's side of the rover, m/s, shape ``(4,)``.

    The left side moves at ``v_x - yaw_rate * t_w / 2`` and the right side at
    ``v_x + yaw_rate * t_w / 2`` (positive yaw rate turns towards +y, thesis eq. 6.2).
    """
    half = 0.5 * track_m * yaw_rate
    return np.where(LEFT, v_x - half, v_x + half)


def slip_ratio(
    rim_speed: np.ndarray, ground_speed: np.ndarray, speed_floor_m_s: float = 0.0
) -> np.ndarray:
    """Wheel slip ratio of thesis eq. 5.3, driving and braking, in [-1, 1].

    Parameters
    ----------
    rim_speed
        ``r_w * omega`` of each wheel, m/s.
    ground_speed
        Ground speed of each wheel's side, m/s.
    speed_floor_m_s
        Smallest magnitude of the denominator, m/s. 0 gives eq. 5.3 exactly; a small floor
        keeps the slip continuous where both speeds vanish (a wheel starting from rest).

    Returns
    -------
    numpy.ndarray
        ``(r w - v) / (r w)`` where ``|r w| > |v|`` (driving), ``(r w - v) / v`` otherwise
        (braking); 0 where both speeds are 0.
    """
    rim = np.asarray(rim_speed, dtype=float)
    ground = np.asarray(ground_speed, dtype=float)
    driving = np.abs(rim) > np.abs(ground)
    denom = np.where(driving, rim, ground)
    magnitude = np.maximum(np.abs(denom), speed_floor_m_s)
    safe = np.where(magnitude == 0.0, 1.0, magnitude)
    slip = np.where(magnitude == 0.0, 0.0, (rim - ground) / safe * np.where(denom < 0, -1.0, 1.0))
    return np.clip(slip, -1.0, 1.0)


def pitch_angle(front_sinkage_m: float, rear_sinkage_m: float, wheelbase_m: float) -> float:
    """Chassis pitch from the axle sinkages, rad (thesis eq. 6.9; nose up is negative)."""
    ratio = (front_sinkage_m - rear_sinkage_m) / wheelbase_m
    return float(np.arcsin(np.clip(ratio, -1.0, 1.0)))


def axle_loads(
    mass_kg: float,
    d_front_m: float,
    d_rear_m: float,
    com_height_m: float,
    pitch_rad: float,
    accel_m_s2: float,
) -> tuple[float, float]:
    """Normal loads on the front and rear axles, N (thesis eqs 6.10 and 6.11).

    Parameters
    ----------
    mass_kg
        Rover mass, kg.
    d_front_m, d_rear_m
        Distances from the centre of mass to the front and rear axles, m.
    com_height_m
        Height of the centre of mass above the axles, m.
    pitch_rad
        Pitch angle beta, rad.
    accel_m_s2
        Longitudinal acceleration, m/s^2 (accelerating moves load to the rear axle).
    """
    wheelbase = d_front_m + d_rear_m
    weight = mass_kg * G
    transfer = com_height_m * (weight * np.sin(pitch_rad) + mass_kg * accel_m_s2)
    front = (-transfer + d_rear_m * weight * np.cos(pitch_rad)) / wheelbase
    rear = (transfer + d_front_m * weight * np.cos(pitch_rad)) / wheelbase
    return float(front), float(rear)
