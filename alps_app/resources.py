"""Locate the data files shipped with the package (``resources/`` and ``sample_data/``).

In a source checkout or an editable install they are the top-level folders of the repository;
in a wheel they are copied into the package as ``alps_app/_resources`` and
``alps_app/_sample_data``.
"""

from __future__ import annotations

from pathlib import Path

_PKG = Path(__file__).resolve().parent


def _locate(installed: str, source: str) -> Path:
    inside = _PKG / installed
    if inside.is_dir():
        return inside
    return _PKG.parent / source


def resource_path(*parts: str) -> Path:
    """Path of a file under ``resources/`` (for example ``resource_path("snows", "x.toml")``)."""
    return _locate("_resources", "resources").joinpath(*parts)


def sample_data_path(*parts: str) -> Path:
    """Path of a file under ``sample_data/``."""
    return _locate("_sample_data", "sample_data").joinpath(*parts)


def recipe_presets() -> list[str]:
    """Names of the preset processing recipes shipped with ALPS (``resources/recipes``)."""
    return sorted(p.stem for p in resource_path("recipes").glob("*.toml"))
