"""Depth below the surface from two-way travel time: constant permittivity or firn density.

* :mod:`.permittivity`: permittivity from density (Kovacs et al. 1995, Looyenga 1965);
* :mod:`.density`: measured (CSV) and parametric (exponential, Herron-Langway) density profiles;
* :mod:`.models`: :class:`ConstantPermittivity` and :class:`DensityDepthModel`, both answering
  ``depth_m(twtt_from_surface_ns)``;
* :mod:`.loading`: ``--depth-model VALUE|FILE.csv|FILE.toml``.
"""

from alps_app.depth.loading import DepthModelType, parse_depth_model, read_depth_model_toml
from alps_app.depth.models import (
    ConstantPermittivity,
    DensityDepthModel,
    DepthModel,
    depth_model_from_dict,
)

__all__ = [
    "ConstantPermittivity",
    "DensityDepthModel",
    "DepthModel",
    "DepthModelType",
    "depth_model_from_dict",
    "parse_depth_model",
    "read_depth_model_toml",
]
