"""Relative permittivity of dry firn from its density.

Two mixing relations are offered, both reaching the permittivity of ice at the density of ice:

* Kovacs, Gow and Morey (1995), *Cold Reg. Sci. Technol.* 23: ``eps = (1 + 0.845 rho)^2``
  with ``rho`` in g/cm^3 (the default);
* Looyenga (1965), *Physica* 31: ``eps^(1/3) = 1 + (rho / rho_ice) (eps_ice^(1/3) - 1)`` with
  :data:`ICE_PERMITTIVITY` and :data:`ICE_DENSITY_KG_M3`.

Densities are in kg/m^3 throughout the package.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from alps_app.errors import ALPSParameterError

ICE_DENSITY_KG_M3 = 917.0
"""Density of glacier ice, kg/m^3."""

ICE_PERMITTIVITY = 3.15
"""Relative permittivity of ice at radar frequencies (Kovacs et al. 1995 at 917 kg/m^3)."""

MIN_DENSITY_KG_M3 = 50.0
"""Lowest density accepted for snow (fresh powder), kg/m^3."""


def kovacs(density_kg_m3: np.ndarray | float) -> np.ndarray:
    """Kovacs et al. (1995) permittivity ``(1 + 0.845 rho)^2``, ``rho`` given in kg/m^3."""
    return (1.0 + 0.845 * np.asarray(density_kg_m3, float) / 1000.0) ** 2


def looyenga(density_kg_m3: np.ndarray | float) -> np.ndarray:
    """Looyenga (1965) permittivity of an ice-air mixture of density ``rho`` (kg/m^3)."""
    fraction = np.asarray(density_kg_m3, float) / ICE_DENSITY_KG_M3
    return (1.0 + fraction * (ICE_PERMITTIVITY ** (1.0 / 3.0) - 1.0)) ** 3


RELATIONS: dict[str, Callable[[np.ndarray | float], np.ndarray]] = {
    "kovacs": kovacs,
    "looyenga": looyenga,
}
"""Density-to-permittivity relations by name (``"kovacs"`` is the default)."""


def relation(name: str) -> Callable[[np.ndarray | float], np.ndarray]:
    """The relation called ``name`` (see :data:`RELATIONS`)."""
    try:
        return RELATIONS[name]
    except KeyError:
        raise ALPSParameterError(
            f"unknown permittivity relation {name!r}; use one of {', '.join(RELATIONS)}"
        ) from None
