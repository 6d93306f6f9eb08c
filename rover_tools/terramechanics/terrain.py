"""Terrain parameter types: pressure-sinkage, shear and wheel-terrain interaction models.

Every parameter name carries its unit (``k_kPa_per_m``, ``zm_m``, ``c_kPa``...), except the Bekker
moduli ``kc`` [kN/m^(n+1)] and ``kphi`` [kN/m^(n+2)] and the dimensionless ``n``, ``Kr``, ``c1``,
``c2``, ``S``. Models take arrays of sinkage or shear displacement and return stresses in Pa.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from rover_tools.errors import ParameterError

DENSE_LAYER_BLEND = 0.01
"""Fraction of ``zm`` below the dense layer where the Preston-Thomas log law is continued by its
tangent line: the law is used for ``z <= (1 - DENSE_LAYER_BLEND) zm`` and extended linearly with
the slope it has there (``k / DENSE_LAYER_BLEND``, a stiff but finite layer)."""

SLIP_SINKAGE_MODELS = ("none", "lyasko", "modified")

BULLDOZING_MODELS = ("thesis-code", "si", "none")
"""Evaluations of the bulldozing resistance of eq. 3.14 (:attr:`WheelTerrain.bulldozing_model`).

``"thesis-code"``: as the thesis' MATLAB code, which adds cohesion in kPa to a weight term in
N/m^3, so the cohesion term is 1000 times smaller than in SI; the terrain parameters of table 6.2
were tuned with it. ``"si"``: eq. 3.14 as printed, in SI. ``"none"``: no bulldozing."""

DEFAULT_BULLDOZING_MODEL = "thesis-code"
"""The bulldozing model the FrostyBoy logs support (``rover-tools validate``): at the logged
cruise of the nine site-1 events (1.44 m/s, slip 9 %, no tow) the drawbar pull on the table 6.2
snow is -4 N with ``"thesis-code"``, -266 N with ``"si"`` (the rover could not move) and +41 N
without bulldozing (it would accelerate)."""

BULLDOZING_COHESION_SCALE = {"thesis-code": 1e-3, "si": 1.0, "none": 0.0}
"""Factor on the cohesion term of eq. 3.14 for each bulldozing model (the weight term is the same
for ``"thesis-code"`` and ``"si"``)."""


def _require(condition: np.ndarray | np.bool_ | bool, message: str) -> None:
    if not np.all(condition):
        raise ParameterError(message)


def _finite(**values: object) -> None:
    for name, value in values.items():
        try:
            if isinstance(value, str | bytes):
                raise TypeError(name)
            number = np.asarray(value, dtype=float)
        except (TypeError, ValueError, OverflowError):
            raise ParameterError(f"{name} must be a number, got {value!r}") from None
        _require(np.isfinite(number), f"{name} must be a finite number, got {value!r}")


@dataclass(frozen=True)
class PressureModel:
    """Pressure-sinkage law of a terrain: ``pressure_Pa(sinkage_m, width_m)``.

    A frozen dataclass of the law's parameters; ``model`` is its name in terrain files.
    """

    model: ClassVar[str]

    def pressure_Pa(self, sinkage_m: np.ndarray, width_m: np.ndarray) -> np.ndarray:
        """Normal pressure, Pa, under a plate or wheel of width ``width_m`` sunk ``sinkage_m``."""
        raise NotImplementedError


@dataclass(frozen=True)
class Bekker(PressureModel):
    """Bekker pressure-sinkage law ``p = (kc / b + kphi) z^n`` (thesis eq. 3.2).

    Attributes
    ----------
    kc
        Cohesive modulus, kN/m^(n+1).
    kphi
        Frictional modulus, kN/m^(n+2).
    n
        Sinkage exponent, dimensionless (> 0).
    """

    kc: float
    kphi: float
    n: float

    model: ClassVar[str] = "bekker"

    def __post_init__(self) -> None:
        _finite(kc=self.kc, kphi=self.kphi, n=self.n)
        _require(np.asarray(self.kc) >= 0, f"Bekker kc must be >= 0 kN/m^(n+1), got {self.kc}")
        _require(np.asarray(self.kphi) >= 0, f"Bekker kphi must be >= 0 kN/m^(n+2): {self.kphi}")
        _require(np.asarray(self.n) > 0, f"Bekker exponent n must be > 0, got {self.n}")
        _require(
            np.asarray(self.kc) + np.asarray(self.kphi) > 0, "Bekker kc and kphi are both zero"
        )

    def pressure_Pa(self, sinkage_m: np.ndarray, width_m: np.ndarray) -> np.ndarray:
        z = np.maximum(sinkage_m, 0.0)
        return 1e3 * (self.kc / width_m + self.kphi) * z**self.n


@dataclass(frozen=True)
class PrestonThomas(PressureModel):
    """Preston-Thomas / Wong law for snow over a dense layer (thesis eq. 3.6).

    Written with ``k`` as the initial slope: ``p(z) = k zm (-ln(1 - z / zm))``, so that
    ``p ~ k z`` for ``z << zm``. Thesis eq. 3.6 omits the factor ``zm``; with it, ``k`` keeps the
    unit kPa/m of tables 3.2, 3.3, 5.1 and 6.2. Past ``(1 - DENSE_LAYER_BLEND) zm`` the law is
    continued by its tangent line, so there is no singularity at ``z = zm``.

    Attributes
    ----------
    k_kPa_per_m
        Stiffness (initial slope of the pressure-sinkage curve), kPa/m (> 0).
    zm_m
        Depth of the dense layer, m (> 0).
    """

    k_kPa_per_m: float
    zm_m: float

    model: ClassVar[str] = "preston-thomas"

    def __post_init__(self) -> None:
        _finite(k_kPa_per_m=self.k_kPa_per_m, zm_m=self.zm_m)
        _require(np.asarray(self.k_kPa_per_m) > 0, f"k must be > 0 kPa/m, got {self.k_kPa_per_m}")
        _require(np.asarray(self.zm_m) > 0, f"zm must be > 0 m, got {self.zm_m}")

    def pressure_Pa(self, sinkage_m: np.ndarray, width_m: np.ndarray) -> np.ndarray:
        k = 1e3 * np.asarray(self.k_kPa_per_m)
        zm = np.asarray(self.zm_m)
        z = np.maximum(sinkage_m, 0.0)
        z_join = (1.0 - DENSE_LAYER_BLEND) * zm
        log_law = -k * zm * np.log1p(-np.minimum(z, z_join) / zm)
        return log_law + (k / DENSE_LAYER_BLEND) * np.maximum(z - z_join, 0.0)


@dataclass(frozen=True)
class ShearModel:
    """Shear stress-shear displacement law: ``shear_stress_Pa(normal_Pa, displacement_m)``.

    Both laws are Mohr-Coulomb failure (thesis eq. 3.7) times a mobilisation factor of the shear
    displacement ``j``. The stress takes the sign of ``j`` and the factor is evaluated at ``|j|``
    (the printed laws are for ``j >= 0``; this extends them to the backward shear of braking).
    A frozen dataclass of the law's parameters; ``model`` is its name in terrain files.
    """

    c_kPa: float
    phi_deg: float

    model: ClassVar[str]

    def shear_strength_Pa(self, normal_Pa: np.ndarray) -> np.ndarray:
        """Mohr-Coulomb shear strength ``c + sigma tan(phi)``, Pa (thesis eq. 3.7)."""
        return 1e3 * np.asarray(self.c_kPa) + normal_Pa * np.tan(np.radians(self.phi_deg))

    def mobilisation(self, abs_displacement_m: np.ndarray) -> np.ndarray:
        """Fraction of the shear strength mobilised at shear displacement ``|j|`` (m)."""
        raise NotImplementedError

    def shear_stress_Pa(self, normal_Pa: np.ndarray, displacement_m: np.ndarray) -> np.ndarray:
        """Shear stress, Pa, at normal stress ``normal_Pa`` and shear displacement (m)."""
        j = np.asarray(displacement_m)
        return np.sign(j) * self.shear_strength_Pa(normal_Pa) * self.mobilisation(np.abs(j))

    def _check_mohr_coulomb(self) -> None:
        _finite(c_kPa=self.c_kPa, phi_deg=self.phi_deg)
        _require(np.asarray(self.c_kPa) >= 0, f"cohesion c must be >= 0 kPa, got {self.c_kPa}")
        _require(
            (np.asarray(self.phi_deg) >= 0) & (np.asarray(self.phi_deg) < 90),
            f"friction angle phi must be in [0, 90) deg, got {self.phi_deg}",
        )


@dataclass(frozen=True)
class PoorlyBonded(ShearModel):
    """Poorly bonded snow: ``tau = (c + sigma tan phi)(1 - exp(-j / Ks))`` (thesis eq. 3.9).

    Attributes
    ----------
    c_kPa
        Cohesion, kPa (>= 0).
    phi_deg
        Angle of internal friction, degrees, in [0, 90).
    Ks_m
        Shear deformation modulus, m (> 0).
    """

    c_kPa: float
    phi_deg: float
    Ks_m: float

    model: ClassVar[str] = "poorly-bonded"

    def __post_init__(self) -> None:
        self._check_mohr_coulomb()
        _finite(Ks_m=self.Ks_m)
        _require(np.asarray(self.Ks_m) > 0, f"Ks must be > 0 m, got {self.Ks_m}")

    def mobilisation(self, abs_displacement_m: np.ndarray) -> np.ndarray:
        return -np.expm1(-abs_displacement_m / self.Ks_m)


@dataclass(frozen=True)
class WellBonded(ShearModel):
    """Well bonded snow with a shear-stress hump (thesis eq. 3.8).

    The stress peaks at ``j = Kw`` and decays to the residual ``Kr`` times the peak.

    Attributes
    ----------
    c_kPa
        Cohesion, kPa (>= 0).
    phi_deg
        Angle of internal friction, degrees, in [0, 90).
    Kw_m
        Shear displacement at the peak shear stress, m (> 0).
    Kr
        Ratio of residual to peak shear stress, dimensionless, in (0, 1].
    """

    c_kPa: float
    phi_deg: float
    Kw_m: float
    Kr: float

    model: ClassVar[str] = "well-bonded"

    def __post_init__(self) -> None:
        self._check_mohr_coulomb()
        _finite(Kw_m=self.Kw_m, Kr=self.Kr)
        _require(np.asarray(self.Kw_m) > 0, f"Kw must be > 0 m, got {self.Kw_m}")
        _require(
            (np.asarray(self.Kr) > 0) & (np.asarray(self.Kr) <= 1),
            f"Kr must be in (0, 1], got {self.Kr}",
        )

    def mobilisation(self, abs_displacement_m: np.ndarray) -> np.ndarray:
        j = abs_displacement_m / self.Kw_m
        hump = 1.0 / (self.Kr * (1.0 - np.exp(-1.0))) - 1.0
        return self.Kr * (1.0 + hump * np.exp(1.0 - j)) * (-np.expm1(-j))


@dataclass(frozen=True)
class WheelTerrain:
    """Parameters of the wheel-terrain interaction that are not properties of the snow alone.

    Attributes
    ----------
    c1, c2
        Coefficients of the angle of maximum stress ``theta_m = (c1 + c2 i) theta_1``
        (thesis eq. 3.3); 0.18 and 0.32 in the thesis.
    theta2_deg
        Fixed rear exit angle, degrees, <= 0 (behind bottom dead centre): -15 in chapter 3,
        -12 in table 6.2. Exactly one of ``theta2_deg`` and ``sinkage_ratio`` is given.
    sinkage_ratio
        Wheel sinkage ratio lambda of thesis eq. 6.14, ``theta_2 = -acos(1 - lambda z / r)``,
        dimensionless, in [0, 1] (0.07 in the thesis).
    slip_sinkage
        Slip-sinkage model added to the static sinkage by :func:`solve_wheel`: ``"none"``,
        ``"lyasko"`` (eq. 3.15) or ``"modified"`` (eq. 6.13).
    S
        Slip-sinkage coefficient, dimensionless (1.82 in table 6.2).
    gamma_kN_per_m3
        Specific weight of the snow for bulldozing, kN/m^3 (1.96 in section 3.6).
    bulldozing_model
        How the bulldozing resistance of eq. 3.14 enters the drawbar pull, one of
        :data:`BULLDOZING_MODELS` (default :data:`DEFAULT_BULLDOZING_MODEL`); the one setting
        shared by the calculator, its sweeps and slip curves, and the simulator.
    """

    c1: float = 0.18
    c2: float = 0.32
    theta2_deg: float | None = -15.0
    sinkage_ratio: float | None = None
    slip_sinkage: str = "none"
    S: float = 1.82
    gamma_kN_per_m3: float = 1.96
    bulldozing_model: str = DEFAULT_BULLDOZING_MODEL

    def __post_init__(self) -> None:
        _finite(c1=self.c1, c2=self.c2, S=self.S, gamma_kN_per_m3=self.gamma_kN_per_m3)
        if (self.theta2_deg is None) == (self.sinkage_ratio is None):
            raise ParameterError("give exactly one of theta2_deg and sinkage_ratio (lambda)")
        if self.theta2_deg is not None:
            _finite(theta2_deg=self.theta2_deg)
            _require(
                (np.asarray(self.theta2_deg) <= 0) & (np.asarray(self.theta2_deg) > -90),
                f"theta2 must be in (-90, 0] deg (behind bottom dead centre): {self.theta2_deg}",
            )
        if self.sinkage_ratio is not None:
            _finite(sinkage_ratio=self.sinkage_ratio)
            _require(
                (np.asarray(self.sinkage_ratio) >= 0) & (np.asarray(self.sinkage_ratio) <= 1),
                f"wheel sinkage ratio lambda must be in [0, 1], got {self.sinkage_ratio}",
            )
        if self.slip_sinkage not in SLIP_SINKAGE_MODELS:
            raise ParameterError(
                f"slip_sinkage must be one of {', '.join(SLIP_SINKAGE_MODELS)}, "
                f"got {self.slip_sinkage!r}"
            )
        if self.bulldozing_model not in BULLDOZING_MODELS:
            raise ParameterError(
                f"bulldozing_model must be one of {', '.join(BULLDOZING_MODELS)}, "
                f"got {self.bulldozing_model!r}"
            )
        _require(np.asarray(self.S) >= 0, f"slip-sinkage coefficient S must be >= 0, got {self.S}")
        _require(
            np.asarray(self.gamma_kN_per_m3) >= 0,
            f"specific weight gamma must be >= 0 kN/m^3, got {self.gamma_kN_per_m3}",
        )

    @property
    def bulldozing_cohesion_scale(self) -> float:
        """Factor on the cohesion term of eq. 3.14 (:data:`BULLDOZING_COHESION_SCALE`)."""
        return BULLDOZING_COHESION_SCALE[self.bulldozing_model]

    @property
    def bulldozing(self) -> bool:
        """Whether bulldozing resists the wheel at all (every model but ``"none"``)."""
        return self.bulldozing_model != "none"

    def theta2_rad(self, sinkage_m: np.ndarray, radius_m: np.ndarray) -> np.ndarray:
        """Rear exit angle, rad (<= 0), fixed or from the sinkage ratio (thesis eq. 6.14)."""
        if self.theta2_deg is not None:
            return np.broadcast_to(np.radians(self.theta2_deg), np.shape(sinkage_m)).astype(float)
        ratio = np.clip(1.0 - self.sinkage_ratio * sinkage_m / radius_m, -1.0, 1.0)
        return -np.arccos(ratio)


@dataclass(frozen=True)
class Terrain:
    """The one terrain type shared by the wheel-design calculator and the rover simulator.

    Attributes
    ----------
    pressure
        Pressure-sinkage law (:class:`Bekker` or :class:`PrestonThomas`).
    shear
        Shear law (:class:`PoorlyBonded` or :class:`WellBonded`).
    wheel_terrain
        Interaction parameters (:class:`WheelTerrain`).
    name
        Preset name or a short label.
    source
        Where the values come from (e.g. ``"thesis table 3.3"``).
    """

    pressure: PressureModel
    shear: ShearModel
    wheel_terrain: WheelTerrain = dataclasses.field(default_factory=WheelTerrain)
    name: str = ""
    source: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.pressure, PressureModel):
            raise ParameterError(f"pressure must be a PressureModel, got {self.pressure!r}")
        if not isinstance(self.shear, ShearModel):
            raise ParameterError(f"shear must be a ShearModel, got {self.shear!r}")
        if not isinstance(self.wheel_terrain, WheelTerrain):
            raise ParameterError(f"wheel_terrain must be a WheelTerrain: {self.wheel_terrain!r}")

    def with_values(self, **values: Any) -> Terrain:
        """Copy with some parameters replaced, by field name of any of the three parts.

        Example: ``terrain.with_values(k_kPa_per_m=40.0, c_kPa=1.2, theta2_deg=-12.0)``.
        Names that no part has raise :class:`~rover_tools.errors.ParameterError`.
        """
        parts: dict[str, PressureModel | ShearModel | WheelTerrain] = {
            "pressure": self.pressure,
            "shear": self.shear,
            "wheel_terrain": self.wheel_terrain,
        }
        changes: dict[str, dict[str, Any]] = {part: {} for part in parts}
        own = {"name", "source"}
        for key, value in values.items():
            if key in own:
                continue
            owners = [p for p, obj in parts.items() if key in _field_names(obj)]
            if not owners:
                raise ParameterError(
                    f"no terrain parameter named {key!r} for a {self.pressure.model} / "
                    f"{self.shear.model} terrain"
                )
            changes[owners[0]][key] = value
        if "theta2_deg" in changes["wheel_terrain"] and "sinkage_ratio" not in values:
            changes["wheel_terrain"]["sinkage_ratio"] = None
        if "sinkage_ratio" in changes["wheel_terrain"] and "theta2_deg" not in values:
            changes["wheel_terrain"]["theta2_deg"] = None
        return dataclasses.replace(
            self,
            pressure=dataclasses.replace(self.pressure, **changes["pressure"]),
            shear=dataclasses.replace(self.shear, **changes["shear"]),
            wheel_terrain=dataclasses.replace(self.wheel_terrain, **changes["wheel_terrain"]),
            **{k: v for k, v in values.items() if k in own},
        )


def _field_names(obj: PressureModel | ShearModel | WheelTerrain) -> set[str]:
    return {f.name for f in dataclasses.fields(obj)}
