"""Files layers can be imported from: ALPS sessions, ALPS ``*_layers.mat`` and ImpDAR picks.

:func:`read_layer_source` is the one entry point of Import Layers and of ``alps-cli export``.
ImpDAR picks (the ``picks`` struct of an ImpDAR ``.mat``, see :mod:`alps_app.io.impdar`)
become one layer per pick, named ``ImpDAR pick N``, at the pick centres (``samp2``, 0-based
rows of the ImpDAR data), with no seeds and no confidence (imported layers).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.impdar import is_impdar, read_impdar_picks
from alps_app.io.matlab import load_mat_variables
from alps_app.io.radargram import Radargram
from alps_app.picking.export import read_alps_mat
from alps_app.picking.layers import Layer, LayerSet
from alps_app.picking.session import load_session

SESSION_SUFFIXES = (".h5", ".hdf5")


def read_impdar_layers(
    path: str | os.PathLike[str], radargram: Radargram | None = None
) -> LayerSet:
    """The picks of an ImpDAR ``.mat`` file as a LayerSet.

    The layers are placed on the radargram of the same file, then attached to ``radargram``
    when given (which must have as many traces; picks are re-based to its ``first_sample``).

    Raises
    ------
    ALPSFormatError
        Not an ImpDAR file, no picks in it, picks below the last sample, or a trace count that
        differs from ``radargram``'s.
    """
    from alps_app.io.formats import read_radargram_and_format

    own, fmt = read_radargram_and_format(path)
    if fmt.name != "ImpDAR":
        raise ALPSFormatError(path, f"not an ImpDAR file (a {fmt.name} file)")
    picks = read_impdar_picks(path, own.n_traces)
    if not picks.numbers:
        raise ALPSFormatError(path, "the ImpDAR file holds no picks")
    try:
        layerset = LayerSet(radargram=own)
        for i, (number, rows) in enumerate(zip(picks.numbers, picks.rows)):
            layer_rows = np.where(np.isfinite(rows), np.rint(rows), -1).astype(np.int64)
            layer = Layer(
                id=i + 1,
                picks=layer_rows,
                name=f"ImpDAR pick {number}",
                colour=layerset.next_colour(),
            )
            if layer.picks.max() >= own.n_samples:
                raise ALPSParameterError(
                    f"pick {number} reaches row {layer.picks.max()}, the data have {own.n_samples}"
                )
            layerset.insert(layer)
        if radargram is not None:
            layerset.attach(radargram)
    except ALPSParameterError as exc:
        raise ALPSFormatError(path, str(exc)) from exc
    return layerset


def read_layer_source(path: str | os.PathLike[str], radargram: Radargram | None = None) -> LayerSet:
    """Layers of a session (``.h5``), an ALPS layer file or an ImpDAR file (``.mat``).

    Parameters
    ----------
    path
        The file.
    radargram
        The radargram the layers are for (gives the sample-index convention); an ImpDAR file
        or a session brings its own otherwise.

    Raises
    ------
    ALPSFormatError
        An unreadable file, or a file that holds no layers.
    """
    suffix = Path(path).suffix.lower()
    if suffix in SESSION_SUFFIXES:
        return load_session(path)
    if suffix != ".mat":
        raise ALPSFormatError(path, "layers come from a session (.h5) or a .mat file")
    if is_impdar(load_mat_variables(path)):
        return read_impdar_layers(path, radargram)
    return read_alps_mat(path, radargram)
