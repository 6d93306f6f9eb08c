"""Depth models from the command line or a file: a number, a density CSV or a TOML description.

``--depth-model VALUE`` accepts:

* a number: :class:`~alps_app.depth.models.ConstantPermittivity` with that permittivity;
* ``FILE.csv``: a measured density profile (``depth_m,density_kg_m3``) with the defaults
  (Kovacs relation, Herron-Langway extension below the last row);
* ``FILE.toml``: any model, for example::

      model = "herron-langway"            # constant | profile | exponential | herron-langway
      relation = "kovacs"                 # or "looyenga"
      density_sigma_kg_m3 = 20.0          # optional: depth uncertainty from density
      surface_density_kg_m3 = 350.0
      temperature_K = 244.0
      accumulation_m_we_per_yr = 0.25

  ``constant`` takes ``permittivity``; ``profile`` takes ``file`` (a density CSV, relative to
  the TOML file) and ``extend`` (``herron-langway`` or ``last``); ``exponential`` takes
  ``surface_density_kg_m3``, ``scale_depth_m`` and optionally ``deep_density_kg_m3``.
"""

from __future__ import annotations

import os
import tomllib
from pathlib import Path
from typing import Any

from alps_app.depth.density import (
    DensityProfile,
    ExponentialDensity,
    HerronLangwayDensity,
    read_density_csv,
)
from alps_app.depth.models import ConstantPermittivity, DensityDepthModel
from alps_app.errors import ALPSError, ALPSFormatError, ALPSParameterError

DepthModelType = ConstantPermittivity | DensityDepthModel

_COMMON = {"model", "relation", "density_sigma_kg_m3"}
_KEYS = {
    "constant": {"permittivity"},
    "profile": {"file", "extend"},
    "exponential": {"surface_density_kg_m3", "scale_depth_m", "deep_density_kg_m3"},
    "herron-langway": {"surface_density_kg_m3", "temperature_K", "accumulation_m_we_per_yr"},
}


def _model_from_mapping(d: dict[str, Any], base: Path) -> DepthModelType:
    kind = d.get("model")
    if kind not in _KEYS:
        raise ALPSParameterError(f"model must be one of {', '.join(_KEYS)}, got {kind!r}")
    unknown = set(d) - _COMMON - _KEYS[kind]
    if unknown:
        raise ALPSParameterError(f"unknown key(s) for model {kind!r}: {', '.join(sorted(unknown))}")
    params = {k: v for k, v in d.items() if k in _KEYS[kind]}
    if kind == "constant":
        if set(d) & {"relation", "density_sigma_kg_m3"}:
            raise ALPSParameterError("a constant model takes only permittivity")
        return ConstantPermittivity(float(params.get("permittivity", 2.0)))
    profile: DensityProfile
    try:
        if kind == "profile":
            if "file" not in params:
                raise ALPSParameterError("a profile model needs file = DENSITY.csv")
            profile = read_density_csv(
                base / str(params["file"]), str(params.get("extend", "herron-langway"))
            )
        elif kind == "exponential":
            profile = ExponentialDensity(**{k: float(v) for k, v in params.items()})
        else:
            profile = HerronLangwayDensity(**{k: float(v) for k, v in params.items()})
    except TypeError as exc:
        raise ALPSParameterError(f"model {kind!r}: {exc}") from exc
    return DensityDepthModel(
        profile, str(d.get("relation", "kovacs")), float(d.get("density_sigma_kg_m3", 0.0))
    )


def read_depth_model_toml(path: str | os.PathLike[str]) -> DepthModelType:
    """The depth model described by a TOML file (see the module docstring)."""
    path = Path(path)
    try:
        mapping = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise ALPSFormatError(path, f"cannot read the depth model ({exc})") from exc
    try:
        return _model_from_mapping(mapping, path.parent)
    except (ALPSError, ValueError, OverflowError) as exc:  # OverflowError: a 400-digit integer
        raise ALPSFormatError(path, str(exc)) from exc


def parse_depth_model(value: str) -> DepthModelType:
    """The depth model named by ``--depth-model VALUE`` (a number, FILE.csv or FILE.toml)."""
    try:
        return ConstantPermittivity(float(value))
    except ValueError:
        pass
    suffix = Path(value).suffix.lower()
    if suffix == ".csv":
        return DensityDepthModel(read_density_csv(value))
    if suffix == ".toml":
        return read_depth_model_toml(value)
    raise ALPSParameterError(
        f"--depth-model takes a permittivity, a density FILE.csv or a FILE.toml, got {value!r}"
    )
