"""ALPS layer files (``*_layers.mat``) as written by the original MATLAB ALPS.

Variables (MATLAB v5):

``final_layers``
    layers x traces, 1-based sample index of each pick in the full recorded trace, 0 where a
    layer has no pick (convert with :meth:`Radargram.row_from_alps_index`).
``latlon``
    traces x 2, latitude and longitude of each trace (decimal degrees).
``vsp_p``
    3 x layers: search window N, shift window H and peak window P (samples) used to trace
    each layer (thesis eq. 2.1 and section 2.3.3).
``co_p``
    3 x layers: RGB colour of each layer, 0..1.
``filename_radargram``
    Path of the radargram the layers were picked on.

The original stores the matrices as MATLAB doubles; :func:`write_alps_layers` does the same.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from alps_app.atomic import atomic_target
from alps_app.errors import ALPSFormatError
from alps_app.io.matlab import load_mat_variables


@dataclass
class AlpsLayerFile:
    """The content of an ALPS layer file (see the module docstring for the conventions).

    Attributes
    ----------
    final_layers
        int64 ``[layers, traces]``, 1-based full-trace sample indices, 0 = no pick.
    latlon
        float ``[traces, 2]`` (lat, lon) in decimal degrees, NaN where unknown.
    vsp_p
        int64 ``[3, layers]``: N, H, P in samples.
    co_p
        float ``[3, layers]``: RGB in 0..1.
    filename_radargram
        Path of the radargram the layers belong to.
    """

    final_layers: np.ndarray
    latlon: np.ndarray
    vsp_p: np.ndarray
    co_p: np.ndarray
    filename_radargram: str = ""

    @property
    def n_layers(self) -> int:
        return int(self.final_layers.shape[0])

    @property
    def n_traces(self) -> int:
        return int(self.final_layers.shape[1])


def _integer_matrix(path: str | os.PathLike[str], name: str, value: np.ndarray) -> np.ndarray:
    v = np.asarray(value, dtype=float)
    if not np.isfinite(v).all() or np.any(v < 0) or np.any(v != np.round(v)):
        raise ALPSFormatError(path, f"{name} must hold non-negative integers")
    return v.astype(np.int64)


def _matrix(variables: dict, path: str | os.PathLike[str], name: str) -> np.ndarray:
    value = variables.get(name)
    if not isinstance(value, np.ndarray) or value.ndim != 2:
        raise ALPSFormatError(path, f"missing or non-matrix variable {name!r}")
    return value


def read_alps_layers(path: str | os.PathLike[str]) -> AlpsLayerFile:
    """Read an ALPS ``*_layers.mat`` file.

    Raises
    ------
    ALPSFormatError
        Unreadable file, missing variables, or shapes that do not agree
        (``latlon`` traces x 2, ``vsp_p`` and ``co_p`` 3 x layers).
    """
    variables = load_mat_variables(path)
    layers = _integer_matrix(path, "final_layers", _matrix(variables, path, "final_layers"))
    n_layers, n_traces = layers.shape
    vsp = _integer_matrix(path, "vsp_p", _matrix(variables, path, "vsp_p"))
    co = np.asarray(_matrix(variables, path, "co_p"), dtype=float)
    for name, m in (("vsp_p", vsp), ("co_p", co)):
        if m.shape != (3, n_layers):
            raise ALPSFormatError(path, f"{name} has shape {m.shape}, expected (3, {n_layers})")
    latlon = variables.get("latlon")
    if isinstance(latlon, np.ndarray) and latlon.size:
        latlon = np.asarray(latlon, dtype=float)
        if latlon.shape != (n_traces, 2):
            raise ALPSFormatError(
                path, f"latlon has shape {latlon.shape}, expected ({n_traces}, 2)"
            )
    else:
        latlon = np.full((n_traces, 2), np.nan)
    name = variables.get("filename_radargram", "")
    return AlpsLayerFile(layers, latlon, vsp, co, name if isinstance(name, str) else "")


def write_alps_layers(path: str | os.PathLike[str], layers: AlpsLayerFile) -> None:
    """Write ``layers`` as a MATLAB v5 ALPS layer file (doubles, the original's variable names)."""
    import scipy.io

    variables = {
        "final_layers": np.asarray(layers.final_layers, dtype=float),
        "co_p": np.asarray(layers.co_p, dtype=float),
        "vsp_p": np.asarray(layers.vsp_p, dtype=float),
        "filename_radargram": str(layers.filename_radargram),
        "latlon": np.asarray(layers.latlon, dtype=float),
    }
    with atomic_target(path) as tmp:
        scipy.io.savemat(tmp, variables, appendmat=False, format="5", do_compression=True)
