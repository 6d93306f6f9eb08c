"""Snow presets and terrain files (TOML).

A terrain file has three tables; every key carries its unit::

    name = "poorly-bonded-low-stiffness"
    source = "thesis table 3.3"

    [pressure]
    model = "preston-thomas"        # or "bekker" with kc [kN/m^(n+1)], kphi [kN/m^(n+2)], n
    k_kPa_per_m = 19.2
    zm_m = 0.54

    [shear]
    model = "poorly-bonded"         # or "well-bonded" with c_kPa, phi_deg, Kw_m, Kr
    c_kPa = 0.6
    phi_deg = 9.0
    Ks_m = 0.05

    [wheel_terrain]                 # optional, defaults of WheelTerrain
    c1 = 0.18
    c2 = 0.32
    theta2_deg = -15.0              # or lambda = 0.07 (wheel sinkage ratio, thesis eq. 6.14)
    slip_sinkage = "none"           # "none" | "lyasko" | "modified"
    S = 1.82
    gamma_kN_per_m3 = 1.96
    bulldozing_model = "thesis-code"  # "thesis-code" | "si" | "none" (eq. 3.14, see below)

``bulldozing_model`` selects how eq. 3.14 is evaluated (``WheelTerrain.bulldozing_model``): the
thesis' code (cohesion term 1000 times smaller, the default the FrostyBoy logs support), SI as
printed, or none. Older files with ``bulldozing = true | false`` read as the default | ``"none"``.

The presets shipped in ``resources/snows`` are the snows of thesis tables 3.1, 3.2, 3.3, 5.1
and 6.2.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from dataclasses import asdict, fields
from os import PathLike
from pathlib import Path
from typing import Any, TypeVar

import tomli_w

from alps_app.atomic import atomic_write
from alps_app.resources import resource_path
from rover_tools.errors import LogFormatError, ParameterError
from rover_tools.terramechanics.terrain import (
    Bekker,
    PoorlyBonded,
    PressureModel,
    PrestonThomas,
    ShearModel,
    Terrain,
    WellBonded,
    WheelTerrain,
)

PRESSURE_MODELS: dict[str, type[PressureModel]] = {
    "bekker": Bekker,
    "preston-thomas": PrestonThomas,
}
"""Pressure-sinkage laws by their ``[pressure] model`` name."""
SHEAR_MODELS: dict[str, type[ShearModel]] = {
    "poorly-bonded": PoorlyBonded,
    "well-bonded": WellBonded,
}
"""Shear laws by their ``[shear] model`` name."""

_Model = TypeVar("_Model", PressureModel, ShearModel)


def model_parameters(
    models: Mapping[str, type[PressureModel] | type[ShearModel]],
) -> dict[str, tuple[str, ...]]:
    """The parameter names of each model of :data:`PRESSURE_MODELS` or :data:`SHEAR_MODELS`."""
    return {name: tuple(f.name for f in fields(cls)) for name, cls in models.items()}


_TOML_ALIASES = {"lambda": "sinkage_ratio"}


def snows_dir() -> Path:
    """Folder of the snow presets (``resources/snows``)."""
    return resource_path("snows")


def list_presets() -> list[str]:
    """Names of the snow presets, sorted."""
    return sorted(path.stem for path in snows_dir().glob("*.toml"))


def load_terrain(name_or_path: str | PathLike[str]) -> Terrain:
    """A terrain from a preset name (see :func:`list_presets`) or a TOML file.

    Raises
    ------
    rover_tools.errors.LogFormatError
        The file is unreadable, not TOML, or misses a required key.
    rover_tools.errors.ParameterError
        The name is neither a file nor a preset, or a value is out of range.
    """
    path = Path(name_or_path)
    if not path.is_file():
        preset = snows_dir() / f"{name_or_path}.toml"
        if not preset.is_file():
            raise ParameterError(
                f"{name_or_path!s} is neither a terrain file nor a snow preset "
                f"(presets: {', '.join(list_presets())})"
            )
        path = preset
    try:
        with path.open("rb") as handle:
            document = tomllib.load(handle)
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise LogFormatError(path, f"cannot read terrain file: {exc}") from exc
    try:
        terrain = terrain_from_mapping(document)
    except ParameterError as exc:
        raise ParameterError(f"{path}: {exc}") from exc
    except (KeyError, TypeError) as exc:
        raise LogFormatError(path, f"malformed terrain file: {exc}") from exc
    if not terrain.name:
        terrain = terrain.with_values(name=path.stem)
    return terrain


def _table(document: Mapping[str, Any], key: str) -> dict[str, Any]:
    table = document.get(key, {})
    if not isinstance(table, Mapping):
        raise TypeError(f"[{key}] must be a table")
    entries: Mapping[str, Any] = table
    return {_TOML_ALIASES.get(k, k): v for k, v in entries.items()}


def _model(table: dict[str, Any], key: str, models: Mapping[str, type[_Model]]) -> _Model:
    kind = table.pop("model", None)
    if kind not in models:
        raise TypeError(f"[{key}] model must be one of {', '.join(models)}, got {kind!r}")
    try:
        return models[kind](**table)
    except TypeError as exc:
        raise TypeError(f"[{key}] {exc}") from None


def terrain_from_mapping(document: Mapping[str, Any]) -> Terrain:
    """A terrain from the parsed TOML document (schema in the module docstring)."""
    for key in ("pressure", "shear"):
        if key not in document:
            raise KeyError(f"missing [{key}] table")
    wheel_terrain = _table(document, "wheel_terrain")
    if "bulldozing" in wheel_terrain:
        if "bulldozing_model" in wheel_terrain:
            raise TypeError("[wheel_terrain] give bulldozing_model, not also bulldozing")
        if wheel_terrain.pop("bulldozing") is False:
            wheel_terrain["bulldozing_model"] = "none"
    if "sinkage_ratio" in wheel_terrain and "theta2_deg" not in wheel_terrain:
        wheel_terrain["theta2_deg"] = None
    try:
        interaction = WheelTerrain(**wheel_terrain)
    except TypeError as exc:
        raise TypeError(f"[wheel_terrain] {exc}") from None
    return Terrain(
        pressure=_model(_table(document, "pressure"), "pressure", PRESSURE_MODELS),
        shear=_model(_table(document, "shear"), "shear", SHEAR_MODELS),
        wheel_terrain=interaction,
        name=str(document.get("name", "")),
        source=str(document.get("source", "")),
    )


def terrain_to_mapping(terrain: Terrain) -> dict[str, Any]:
    """The TOML document of a terrain (inverse of :func:`terrain_from_mapping`)."""
    wheel_terrain = {
        ("lambda" if k == "sinkage_ratio" else k): v
        for k, v in asdict(terrain.wheel_terrain).items()
        if v is not None
    }
    return {
        "name": terrain.name,
        "source": terrain.source,
        "pressure": {"model": terrain.pressure.model, **asdict(terrain.pressure)},
        "shear": {"model": terrain.shear.model, **asdict(terrain.shear)},
        "wheel_terrain": wheel_terrain,
    }


def save_terrain(terrain: Terrain, path: str | PathLike[str]) -> Path:
    """Write a terrain as a TOML file that :func:`load_terrain` reads back (atomically)."""
    text = tomli_w.dumps(terrain_to_mapping(terrain))
    return atomic_write(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))
