"""Firn density as a function of depth below the surface: measured or parametric.

Every profile maps depth ``z`` (m, >= 0) to density (kg/m^3) and names the depths where its
slope changes (:attr:`nodes_m`), so that the depth integration of :mod:`alps_app.depth.models`
places grid points there.

* :class:`MeasuredDensity`: a firn core or snow pit, read from a CSV with the columns
  ``depth_m,density_kg_m3`` (:func:`read_density_csv`), linearly interpolated. Two rows with
  the same depth make a step (a layer boundary). Below the last row the profile is extended with
  the last density or with a Herron-Langway curve fitted to the rows (``extend``), and
  :attr:`MeasuredDensity.description` states which.
* :class:`ExponentialDensity`: ``rho(z) = rho_deep - (rho_deep - rho_s) exp(-z / L)``.
* :class:`HerronLangwayDensity`: the empirical densification model of Herron and Langway
  (1980), *J. Glaciol.* 25(93), eqs. 7-11, from surface density, mean annual temperature and
  accumulation rate.
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from alps_app.depth.permittivity import ICE_DENSITY_KG_M3, MIN_DENSITY_KG_M3
from alps_app.errors import ALPSFormatError, ALPSParameterError

GAS_CONSTANT_J_PER_MOL_K = 8.314
"""Gas constant used by Herron and Langway (1980), J/(mol K)."""

CRITICAL_DENSITY_KG_M3 = 550.0
"""Density separating the two densification stages of Herron and Langway (1980), kg/m^3."""

EXTENSIONS = ("herron-langway", "last")
"""How a measured profile continues below its last row."""

_RHO_ICE = ICE_DENSITY_KG_M3 / 1000.0  # Mg/m^3, the unit of Herron and Langway
_MIN_FIT_SPAN_M = 1e-3
"""Shortest depth span of profile rows that a densification slope is fitted to, m (rows closer
than a millimetre are one point: the fit would be ill-conditioned)."""


def check_density(value: float, what: str) -> float:
    """``value`` (kg/m^3) if it lies in the snow-to-ice range, else ALPSParameterError."""
    if not (MIN_DENSITY_KG_M3 <= value <= ICE_DENSITY_KG_M3):
        raise ALPSParameterError(
            f"{what} must be within {MIN_DENSITY_KG_M3:g}-{ICE_DENSITY_KG_M3:g} kg/m^3, "
            f"got {value:g}"
        )
    return float(value)


def _logit(rho_kg_m3: np.ndarray | float) -> np.ndarray:
    """Herron-Langway's ``ln(rho / (rho_ice - rho))`` (linear in depth within a stage)."""
    rho = np.minimum(np.asarray(rho_kg_m3, float) / 1000.0, _RHO_ICE - 1e-6)
    return np.log(rho / (_RHO_ICE - rho))


def _from_logit(value: np.ndarray) -> np.ndarray:
    """Density (kg/m^3) whose :func:`_logit` is ``value``."""
    e = np.exp(np.minimum(value, 700.0))
    return 1000.0 * _RHO_ICE * e / (1.0 + e)


# --- measured profiles ---------------------------------------------------------------------------
@dataclass(frozen=True)
class MeasuredDensity:
    """A measured density profile, linearly interpolated between its rows.

    Attributes
    ----------
    depth_m, density_kg_m3
        Rows of the profile, depth non-decreasing from >= 0 (equal depths make a step).
    extend
        ``"herron-langway"``: below the last row, ``ln(rho / (rho_ice - rho))`` continues
        linearly with the slope fitted to all rows (Herron and Langway 1980 eq. 7; the last
        density is kept when the fitted slope is not positive); ``"last"``: the last density.
    source
        The file the rows were read from ("" when built in memory).
    """

    depth_m: np.ndarray
    density_kg_m3: np.ndarray
    extend: str = "herron-langway"
    source: str = ""
    slope_per_m: float = field(init=False)

    def __post_init__(self) -> None:
        z = np.asarray(self.depth_m, float).reshape(-1)
        rho = np.asarray(self.density_kg_m3, float).reshape(-1)
        if z.size == 0 or z.shape != rho.shape:
            raise ALPSParameterError("a density profile needs matching depth and density rows")
        if z[0] < 0 or np.any(np.diff(z) < 0):
            raise ALPSParameterError("profile depths must be >= 0 and non-decreasing")
        for value in rho:
            check_density(value, "profile density")
        if self.extend not in EXTENSIONS:
            raise ALPSParameterError(
                f"unknown extension {self.extend!r}; use one of {', '.join(EXTENSIONS)}"
            )
        object.__setattr__(self, "depth_m", z)
        object.__setattr__(self, "density_kg_m3", rho)
        slope = 0.0
        if self.extend == "herron-langway" and np.ptp(z) > _MIN_FIT_SPAN_M:
            slope = float(np.polyfit(z, _logit(rho), 1)[0])
        # a flat profile fits a slope of rounding noise: that is no densification
        object.__setattr__(self, "slope_per_m", slope if slope > 1e-9 else 0.0)

    @property
    def nodes_m(self) -> np.ndarray:
        return np.unique(self.depth_m)

    @property
    def description(self) -> str:
        z_last, rho_last = self.depth_m[-1], self.density_kg_m3[-1]
        where = f"measured density profile{f' {Path(self.source).name}' if self.source else ''}"
        head = f"{where} ({self.depth_m.size} rows to {z_last:g} m)"
        if self.slope_per_m > 0:
            return (
                f"{head}, extended below {z_last:g} m by a Herron-Langway curve fitted to the "
                f"rows (d ln(rho/(rho_i-rho))/dz = {self.slope_per_m:.4g} /m)"
            )
        return f"{head}, extended below {z_last:g} m with the last density {rho_last:g} kg/m^3"

    def density(self, z_m: np.ndarray) -> np.ndarray:
        """Density (kg/m^3) at depths ``z_m`` (m); above the first row, the first density."""
        z = np.asarray(z_m, float)
        depth, rho = self.depth_m, self.density_kg_m3
        # the last row at or above z (so a step takes its lower value at the step depth)
        i = np.clip(np.searchsorted(depth, z, side="right") - 1, 0, depth.size - 1)
        j = np.minimum(i + 1, depth.size - 1)
        span = depth[j] - depth[i]
        frac = np.where(span > 0, (z - depth[i]) / np.where(span > 0, span, 1.0), 0.0)
        inside = rho[i] + np.clip(frac, 0.0, 1.0) * (rho[j] - rho[i])
        below = _from_logit(_logit(rho[-1]) + self.slope_per_m * (z - depth[-1]))
        if self.slope_per_m == 0:
            below = np.full(z.shape, rho[-1])
        return np.where(z > depth[-1], below, np.where(z < depth[0], rho[0], inside))

    def to_dict(self) -> dict[str, Any]:
        return {
            "profile": "measured",
            "depth_m": self.depth_m.tolist(),
            "density_kg_m3": self.density_kg_m3.tolist(),
            "extend": self.extend,
            "source": self.source,
        }


def read_density_csv(
    path: str | os.PathLike[str], extend: str = "herron-langway"
) -> MeasuredDensity:
    """Read a measured density profile from a CSV with the header ``depth_m,density_kg_m3``.

    Raises
    ------
    ALPSFormatError
        Naming the file and line: a missing header column, a missing or non-numeric value, a
        negative depth, a depth above the previous row, or a density outside 50-917 kg/m^3.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise ALPSFormatError(path, f"cannot read the density profile ({exc})") from exc
    rows = [
        (n, r) for n, r in enumerate(csv.reader(text.splitlines()), 1) if any(c.strip() for c in r)
    ]
    if not rows:
        raise ALPSFormatError(path, "empty density profile")
    header = [c.strip() for c in rows[0][1]]
    try:
        iz, irho = header.index("depth_m"), header.index("density_kg_m3")
    except ValueError:
        raise ALPSFormatError(
            path, f"line {rows[0][0]}: header must name depth_m and density_kg_m3, got {header}"
        ) from None
    depths: list[float] = []
    densities: list[float] = []
    for line, row in rows[1:]:
        values = []
        for col, name in ((iz, "depth_m"), (irho, "density_kg_m3")):
            cell = row[col].strip() if col < len(row) else ""
            try:
                value = float(cell)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                reason = "missing" if not cell else f"not a number ({cell!r})"
                raise ALPSFormatError(path, f"line {line}: {name} {reason}")
            values.append(value)
        z, rho = values
        if z < 0:
            raise ALPSFormatError(path, f"line {line}: negative depth {z:g} m")
        if depths and z < depths[-1]:
            raise ALPSFormatError(
                path, f"line {line}: depth {z:g} m is above the previous row ({depths[-1]:g} m)"
            )
        if not (MIN_DENSITY_KG_M3 <= rho <= ICE_DENSITY_KG_M3):
            raise ALPSFormatError(
                path,
                f"line {line}: density {rho:g} kg/m^3 outside "
                f"{MIN_DENSITY_KG_M3:g}-{ICE_DENSITY_KG_M3:g} kg/m^3",
            )
        depths.append(z)
        densities.append(rho)
    if not depths:
        raise ALPSFormatError(path, "no density rows below the header")
    try:
        return MeasuredDensity(np.array(depths), np.array(densities), extend, str(path))
    except ALPSParameterError as exc:
        raise ALPSFormatError(path, str(exc)) from exc


# --- parametric profiles -------------------------------------------------------------------------
@dataclass(frozen=True)
class ExponentialDensity:
    """``rho(z) = rho_deep - (rho_deep - rho_surface) exp(-z / scale_depth)`` (kg/m^3, m)."""

    surface_density_kg_m3: float
    scale_depth_m: float
    deep_density_kg_m3: float = ICE_DENSITY_KG_M3

    def __post_init__(self) -> None:
        check_density(self.surface_density_kg_m3, "surface_density_kg_m3")
        check_density(self.deep_density_kg_m3, "deep_density_kg_m3")
        if not (self.scale_depth_m > 0):
            raise ALPSParameterError(f"scale_depth_m must be > 0, got {self.scale_depth_m}")

    @property
    def nodes_m(self) -> np.ndarray:
        return np.zeros(1)

    @property
    def description(self) -> str:
        return (
            f"exponential densification from {self.surface_density_kg_m3:g} to "
            f"{self.deep_density_kg_m3:g} kg/m^3, scale depth {self.scale_depth_m:g} m"
        )

    def density(self, z_m: np.ndarray) -> np.ndarray:
        z = np.maximum(np.asarray(z_m, float), 0.0)
        rho_s, rho_d = self.surface_density_kg_m3, self.deep_density_kg_m3
        return rho_d - (rho_d - rho_s) * np.exp(-z / self.scale_depth_m)

    def to_dict(self) -> dict[str, Any]:
        return {
            "profile": "exponential",
            "surface_density_kg_m3": self.surface_density_kg_m3,
            "scale_depth_m": self.scale_depth_m,
            "deep_density_kg_m3": self.deep_density_kg_m3,
        }


@dataclass(frozen=True)
class HerronLangwayDensity:
    """Herron and Langway (1980) steady-state density-depth profile.

    Stage 1 (``rho < 550`` kg/m^3): ``ln(rho/(rho_i - rho))`` grows by ``rho_i k0`` per metre,
    ``k0 = 11 exp(-10160 / (R T))`` (eqs. 7, 9); stage 2: by ``rho_i k1 / sqrt(A)``,
    ``k1 = 575 exp(-21400 / (R T))`` (eqs. 8, 10), densities in Mg/m^3 inside the formulas.

    Attributes
    ----------
    surface_density_kg_m3
        Density at the surface, kg/m^3.
    temperature_K
        Mean annual temperature, K.
    accumulation_m_we_per_yr
        Accumulation rate, m water equivalent per year.
    """

    surface_density_kg_m3: float
    temperature_K: float
    accumulation_m_we_per_yr: float

    def __post_init__(self) -> None:
        check_density(self.surface_density_kg_m3, "surface_density_kg_m3")
        if not (150.0 <= self.temperature_K <= 273.15):
            raise ALPSParameterError(
                f"temperature_K must be within 150-273.15 K, got {self.temperature_K}"
            )
        if not (self.accumulation_m_we_per_yr > 0):
            raise ALPSParameterError(
                f"accumulation_m_we_per_yr must be > 0, got {self.accumulation_m_we_per_yr}"
            )

    @property
    def _rates_per_m(self) -> tuple[float, float]:
        rt = GAS_CONSTANT_J_PER_MOL_K * self.temperature_K
        k0 = 11.0 * math.exp(-10160.0 / rt)
        k1 = 575.0 * math.exp(-21400.0 / rt)
        return _RHO_ICE * k0, _RHO_ICE * k1 / math.sqrt(self.accumulation_m_we_per_yr)

    @property
    def critical_depth_m(self) -> float:
        """Depth (m) where the density reaches 550 kg/m^3 (eq. 9); 0 for a denser surface."""
        stage1, _ = self._rates_per_m
        gap = float(_logit(CRITICAL_DENSITY_KG_M3) - _logit(self.surface_density_kg_m3))
        return max(gap, 0.0) / stage1

    @property
    def nodes_m(self) -> np.ndarray:
        return np.array([0.0, self.critical_depth_m])

    @property
    def description(self) -> str:
        return (
            f"Herron-Langway densification from {self.surface_density_kg_m3:g} kg/m^3, "
            f"T = {self.temperature_K:g} K, A = {self.accumulation_m_we_per_yr:g} m w.e./yr "
            f"(550 kg/m^3 at {self.critical_depth_m:.1f} m)"
        )

    def density(self, z_m: np.ndarray) -> np.ndarray:
        z = np.maximum(np.asarray(z_m, float), 0.0)
        stage1, stage2 = self._rates_per_m
        h55 = self.critical_depth_m
        surface = _logit(self.surface_density_kg_m3)
        upper = surface + stage1 * z
        lower = np.maximum(surface, _logit(CRITICAL_DENSITY_KG_M3)) + stage2 * (z - h55)
        return _from_logit(np.where(z < h55, upper, lower))

    def to_dict(self) -> dict[str, Any]:
        return {
            "profile": "herron-langway",
            "surface_density_kg_m3": self.surface_density_kg_m3,
            "temperature_K": self.temperature_K,
            "accumulation_m_we_per_yr": self.accumulation_m_we_per_yr,
        }


DensityProfile = MeasuredDensity | ExponentialDensity | HerronLangwayDensity
"""Any density-depth profile."""


def profile_from_dict(d: dict[str, Any]) -> DensityProfile:
    """Inverse of the ``to_dict`` of the profile classes."""
    kind = d.get("profile")
    args = {k: v for k, v in d.items() if k != "profile"}
    try:
        if kind == "measured":
            return MeasuredDensity(
                np.asarray(args["depth_m"], float),
                np.asarray(args["density_kg_m3"], float),
                str(args.get("extend", "herron-langway")),
                str(args.get("source", "")),
            )
        if kind == "exponential":
            return ExponentialDensity(**{k: float(v) for k, v in args.items()})
        if kind == "herron-langway":
            return HerronLangwayDensity(**{k: float(v) for k, v in args.items()})
    except (KeyError, TypeError, ValueError, OverflowError) as exc:
        if isinstance(exc, ALPSParameterError):
            raise
        raise ALPSParameterError(f"bad {kind} density profile: {exc}") from exc
    raise ALPSParameterError(f"unknown density profile {kind!r}")
