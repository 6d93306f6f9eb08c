"""Depth models: two-way travel time below the surface to depth, one per session.

A depth model answers :meth:`depth_m` for two-way travel times measured **from the surface**
(ns, the time-zero/surface pick): the depth ``z`` reached by a wave whose two-way time through
the firn above ``z`` is ``t``::

    t(z) = (2 / c) * integral_0^z sqrt(eps(rho(z'))) dz'

with ``c`` the speed of light in vacuum and ``eps`` the relative permittivity from density
(:mod:`alps_app.depth.permittivity`). :class:`ConstantPermittivity` is the closed form
``z = t c / (2 sqrt(eps))``. :class:`DensityDepthModel` integrates the profile on a grid of
:data:`GRID_STEP_M` that includes every node of the profile, with the refractive index taken at
the middle of each grid interval (exact for a piecewise-constant profile, and for the Kovacs
relation on a piecewise-linear one), and inverts ``t(z)`` by linear interpolation. Times above
the surface (negative) are continued with the surface velocity, so depth never decreases with
time.

A density uncertainty ``sigma`` gives :meth:`DensityDepthModel.depth_sigma_m`, half the spread
of the depths computed with the whole profile shifted by ``-sigma`` and ``+sigma``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Protocol

import numpy as np

from alps_app.depth.density import DensityProfile, profile_from_dict
from alps_app.depth.permittivity import (
    ICE_DENSITY_KG_M3,
    MIN_DENSITY_KG_M3,
)
from alps_app.depth.permittivity import relation as permittivity_relation
from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import SPEED_OF_LIGHT_M_PER_NS

GRID_STEP_M = 0.05
"""Spacing of the depth grid on which a density profile is integrated, m."""


class DepthModel(Protocol):
    """What every depth model provides."""

    @property
    def description(self) -> str:
        """One line stating the model (shown by the CLI and the GUI)."""

    def depth_m(self, twtt_from_surface_ns: np.ndarray | float) -> np.ndarray:
        """Depth (m) below the surface at two-way times from the surface (ns)."""

    def depth_sigma_m(self, twtt_from_surface_ns: np.ndarray | float) -> np.ndarray | None:
        """1-sigma depth uncertainty (m), or None when the model has none."""

    def to_dict(self) -> dict[str, Any]:
        """JSON-safe description, the inverse of :func:`depth_model_from_dict`."""


@dataclass(frozen=True)
class ConstantPermittivity:
    """One relative permittivity for the whole column: ``z = t c / (2 sqrt(eps))``."""

    permittivity: float = 2.0

    def __post_init__(self) -> None:
        if not (1.0 <= self.permittivity <= 100.0):
            raise ALPSParameterError(
                f"relative permittivity must be within 1-100, got {self.permittivity}"
            )

    @property
    def description(self) -> str:
        return f"constant relative permittivity {self.permittivity:g}"

    def depth_m(self, twtt_from_surface_ns: np.ndarray | float) -> np.ndarray:
        t = np.asarray(twtt_from_surface_ns, float)
        return t * SPEED_OF_LIGHT_M_PER_NS / np.sqrt(self.permittivity) / 2.0

    def depth_sigma_m(self, twtt_from_surface_ns: np.ndarray | float) -> None:
        return None

    def to_dict(self) -> dict[str, Any]:
        return {"model": "constant", "permittivity": self.permittivity}


@dataclass(frozen=True)
class DensityDepthModel:
    """Depth through a firn density profile.

    Attributes
    ----------
    profile
        Density (kg/m^3) against depth (m), see :mod:`alps_app.depth.density`.
    relation
        ``"kovacs"`` (default) or ``"looyenga"``, see :mod:`alps_app.depth.permittivity`.
    density_sigma_kg_m3
        1-sigma uncertainty of the densities (kg/m^3); 0 for none.
    density_shift_kg_m3
        Offset added to the whole profile (used to evaluate the uncertainty).
    """

    profile: DensityProfile
    relation: str = "kovacs"
    density_sigma_kg_m3: float = 0.0
    density_shift_kg_m3: float = 0.0

    def __post_init__(self) -> None:
        permittivity_relation(self.relation)
        if not (0.0 <= self.density_sigma_kg_m3 < ICE_DENSITY_KG_M3):
            raise ALPSParameterError(
                f"density_sigma_kg_m3 must be >= 0, got {self.density_sigma_kg_m3}"
            )

    @property
    def description(self) -> str:
        text = f"{self.profile.description}; permittivity by {self.relation.capitalize()}"
        if self.density_sigma_kg_m3 > 0:
            text += f"; density uncertainty {self.density_sigma_kg_m3:g} kg/m^3"
        return text

    def density_kg_m3(self, z_m: np.ndarray | float) -> np.ndarray:
        """Density (kg/m^3) used at depth ``z_m`` (m), shift applied, within 50-917."""
        rho = self.profile.density(np.asarray(z_m, float)) + self.density_shift_kg_m3
        return np.clip(rho, MIN_DENSITY_KG_M3, ICE_DENSITY_KG_M3)

    def refractive_index(self, z_m: np.ndarray | float) -> np.ndarray:
        """``sqrt(eps)`` at depth ``z_m`` (m): the ratio of vacuum to firn wave speed."""
        return np.sqrt(permittivity_relation(self.relation)(self.density_kg_m3(z_m)))

    def time_depth_grid(self, max_depth_m: float) -> tuple[np.ndarray, np.ndarray]:
        """``(twtt_ns, depth_m)`` at the grid nodes from the surface down to ``max_depth_m``."""
        nodes = self.profile.nodes_m
        depth = np.union1d(
            np.arange(0.0, max_depth_m + GRID_STEP_M, GRID_STEP_M),
            nodes[(nodes > 0) & (nodes < max_depth_m)],
        )
        index = self.refractive_index(0.5 * (depth[1:] + depth[:-1]))
        twtt = np.concatenate([[0.0], np.cumsum(np.diff(depth) * index)])
        return 2.0 * twtt / SPEED_OF_LIGHT_M_PER_NS, depth

    def depth_m(self, twtt_from_surface_ns: np.ndarray | float) -> np.ndarray:
        t = np.asarray(twtt_from_surface_ns, float)
        finite = t[np.isfinite(t)]
        t_max = float(finite.max()) if finite.size else 0.0
        # a wave never travels faster than in vacuum: this depth is always deep enough
        grid_t, grid_z = self.time_depth_grid(max(t_max, 0.0) * SPEED_OF_LIGHT_M_PER_NS / 2 + 1)
        surface_speed = SPEED_OF_LIGHT_M_PER_NS / float(self.refractive_index(0.0))
        out = np.interp(t, grid_t, grid_z)
        return np.where(t < 0, t * surface_speed / 2.0, out)

    def depth_sigma_m(self, twtt_from_surface_ns: np.ndarray | float) -> np.ndarray | None:
        if self.density_sigma_kg_m3 == 0:
            return None
        sigma = self.density_sigma_kg_m3
        lighter = replace(self, density_shift_kg_m3=self.density_shift_kg_m3 - sigma)
        denser = replace(self, density_shift_kg_m3=self.density_shift_kg_m3 + sigma)
        t = np.asarray(twtt_from_surface_ns, float)
        return 0.5 * np.abs(lighter.depth_m(t) - denser.depth_m(t))

    def to_dict(self) -> dict[str, Any]:
        return {
            "model": "density",
            "relation": self.relation,
            "density_sigma_kg_m3": self.density_sigma_kg_m3,
            **self.profile.to_dict(),
        }


def depth_model_from_dict(d: dict[str, Any]) -> ConstantPermittivity | DensityDepthModel:
    """The model described by ``d`` (the ``to_dict`` of a model)."""
    kind = d.get("model")
    if kind == "constant":
        return ConstantPermittivity(float(d["permittivity"]))
    if kind == "density":
        profile = profile_from_dict(
            {k: v for k, v in d.items() if k not in ("model", "relation", "density_sigma_kg_m3")}
        )
        return DensityDepthModel(
            profile, str(d.get("relation", "kovacs")), float(d.get("density_sigma_kg_m3", 0.0))
        )
    raise ALPSParameterError(f"unknown depth model {kind!r}")
