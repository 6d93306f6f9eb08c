"""Bulldozing resistance of the soil pushed ahead of a wheel (thesis eq. 3.14)."""

from __future__ import annotations

import numpy as np


def terzaghi_factors(phi_deg: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
    """Terzaghi's bearing capacity factors ``N_c`` and ``N_gamma`` at friction angle phi.

    ``N_q = a^2 / (2 cos^2(45 deg + phi/2))`` with ``a = exp((3 pi/4 - phi/2) tan phi)`` and
    ``N_c = (N_q - 1) cot phi`` (limit ``3 pi / 2 + 1`` at phi = 0) are Terzaghi's closed forms.
    Terzaghi's ``N_gamma`` has no closed form; the usual fit ``N_gamma = 2 (N_q + 1) tan phi``
    is used.

    Parameters
    ----------
    phi_deg
        Angle of internal friction, degrees, in [0, 90).

    Returns
    -------
    N_c, N_gamma
        Dimensionless bearing capacity factors.
    """
    phi = np.radians(np.asarray(phi_deg, dtype=float))
    tan_phi = np.tan(phi)
    a = np.exp((0.75 * np.pi - phi / 2) * tan_phi)
    n_q = a**2 / (2.0 * np.cos(np.pi / 4 + phi / 2) ** 2)
    small = tan_phi < 1e-9
    n_c = np.where(small, 1.5 * np.pi + 1.0, (n_q - 1.0) / np.where(small, 1.0, tan_phi))
    n_gamma = 2.0 * (n_q + 1.0) * tan_phi
    return n_c, n_gamma


def bulldozing_coefficients(phi_deg: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
    """Bulldozing coefficients ``K_c`` and ``K_gamma`` of eq. 3.14 from Terzaghi's factors.

    ``K_c = (N_c - tan phi) cos^2 phi`` and ``K_gamma = (2 N_gamma / tan phi + 1) cos^2 phi``
    (Wong's bulldozing formulation; ``K_gamma`` tends to a finite limit as phi -> 0 and is
    evaluated there by continuity).

    Parameters
    ----------
    phi_deg
        Angle of internal friction, degrees, in [0, 90).
    """
    phi = np.radians(np.asarray(phi_deg, dtype=float))
    tan_phi = np.tan(phi)
    n_c, n_gamma = terzaghi_factors(phi_deg)
    cos2 = np.cos(phi) ** 2
    small = tan_phi < 1e-9
    limit = 4.0 * (np.exp(1.5 * np.pi) + 1.0)
    ratio = np.where(small, limit, n_gamma / np.where(small, 1.0, tan_phi))
    return (n_c - tan_phi) * cos2, (2.0 * ratio + 1.0) * cos2


def bulldozing_resistance_N(
    width_m: np.ndarray | float,
    depth_m: np.ndarray | float,
    c_kPa: np.ndarray | float,
    phi_deg: np.ndarray | float,
    gamma_kN_per_m3: np.ndarray | float,
    cohesion_scale: float = 1.0,
) -> np.ndarray:
    """Bulldozing resistance ``R_b = b (0.667 z_t c K_c + 0.5 z_t^2 gamma K_gamma)``, N.

    Thesis eq. 3.14, evaluated in SI (c in Pa, gamma in N/m^3) with the cohesion term multiplied
    by ``cohesion_scale``: 1 as printed, 0.001 as the thesis' code, which adds cohesion in kPa to
    a weight term in N/m^3 (see
    :data:`~rover_tools.terramechanics.terrain.BULLDOZING_COHESION_SCALE`).

    Parameters
    ----------
    width_m
        Wheel width, m.
    depth_m
        Depth ``z_t`` below the surface of the transition between the forward and backward flow
        regions, m.
    c_kPa
        Cohesion, kPa.
    phi_deg
        Angle of internal friction, degrees.
    gamma_kN_per_m3
        Specific weight of the snow, kN/m^3.
    cohesion_scale
        Factor on the cohesion term (1 in SI, 0.001 as the thesis' code).
    """
    k_c, k_gamma = bulldozing_coefficients(phi_deg)
    c = 1e3 * cohesion_scale * np.asarray(c_kPa)
    gamma = 1e3 * np.asarray(gamma_kN_per_m3)
    z = np.maximum(depth_m, 0.0)
    return width_m * (0.667 * z * c * k_c + 0.5 * z**2 * gamma * k_gamma)
