"""Additional sinkage caused by a slipping wheel digging itself in."""

from __future__ import annotations

import numpy as np

from rover_tools.errors import ParameterError

LYASKO_SLIP_LIMIT = 0.33
"""Largest slip for which Lyasko's linear law (thesis eq. 3.15) was validated."""


def slip_sinkage(
    static_sinkage_m: np.ndarray | float,
    slip: np.ndarray | float,
    S: float = 1.82,
    model: str = "lyasko",
) -> np.ndarray:
    """Extra sinkage ``dz`` due to slip, m, added to the static sinkage ``z0``.

    * ``"lyasko"``: ``dz = i S z0`` (thesis eq. 3.15, ``z = z0 + i S z0``);
    * ``"modified"``: thesis eq. 6.13, the same line up to ``i = 0.33`` and then
      ``dz = S z0 / (2 (1 + exp(-8 (i - 0.25))))``, which limits ``dz`` to about 0.9 ``z0`` at
      full slip;
    * ``"none"``: ``dz = 0``.

    Only a driving wheel (``i > 0``) excavates; braking slip (``i <= 0``) adds nothing.

    Parameters
    ----------
    static_sinkage_m
        Static sinkage ``z0`` from the vertical force balance, m.
    slip
        Slip ratio (thesis eq. 5.3), in [-1, 1].
    S
        Slip-sinkage coefficient, dimensionless (1.82 in table 6.2).
    model
        ``"lyasko"``, ``"modified"`` or ``"none"``.
    """
    i = np.clip(np.asarray(slip, dtype=float), 0.0, None)
    z0 = np.asarray(static_sinkage_m, dtype=float)
    if model == "none":
        return np.zeros(np.broadcast(z0, i).shape)
    linear = i * S * z0
    if model == "lyasko":
        return linear
    if model == "modified":
        capped = 0.5 * S / (1.0 + np.exp(-8.0 * (i - 0.25))) * z0
        return np.where(i <= LYASKO_SLIP_LIMIT, linear, capped)
    raise ParameterError(f"unknown slip-sinkage model {model!r} (none, lyasko or modified)")
