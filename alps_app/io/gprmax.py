"""gprMax merged B-scans (HDF5 written by ``tools.outputfiles_merge``).

Layout (gprMax user guide, *Output*): root attributes ``gprMax`` (version), ``Title``,
``Iterations`` (time steps), ``dt`` (time step, s), ``nrx`` (receivers); one group per receiver
``rxs/rxN`` (N = 1, 2, ...) with the attribute ``Position`` (m) and one dataset per field
component (``Ex``, ``Ey``, ``Ez``, ``Hx``, ``Hy``, ``Hz``, ``Ix``, ``Iy``, ``Iz``) of shape
iterations x traces (a single A-scan is 1-D). Time zero is the start of the simulation
(row 0). A model has no GPS; the trace spacing is in the input file, not in the output.

Receivers are the "lines" of such a file: ``line=K`` reads ``rxs/rx{K+1}``.
"""

from __future__ import annotations

from typing import Any

import h5py
import numpy as np

from alps_app.errors import ALPSFormatError, ALPSParameterError
from alps_app.io.radargram import Radargram

COMPONENTS = ("Ex", "Ey", "Ez", "Hx", "Hy", "Hz", "Ix", "Iy", "Iz")
DEFAULT_COMPONENT = "Ez"


def is_gprmax(f: h5py.File) -> bool:
    return "gprMax" in f.attrs and isinstance(f.get("rxs"), h5py.Group)


def gprmax_receivers(f: h5py.File) -> list[str]:
    """Receiver group names ``rx1``, ``rx2``, ... of an open gprMax file, in order."""
    names = [k for k in f["rxs"] if k.startswith("rx") and k[2:].isdigit()]
    return sorted(names, key=lambda k: int(k[2:]))


def _json_attr(value: Any) -> Any:
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value.item() if isinstance(value, np.generic) else value


def read_gprmax_file(f: h5py.File, line: int = 0, component: str | None = None) -> Radargram:
    """Read receiver ``line`` (0-based) and field ``component`` (``Ez`` by default).

    Raises
    ------
    ALPSParameterError
        No such receiver or component in the file.
    ALPSFormatError
        ``dt`` missing or not positive, a component that is not a numeric 1-D/2-D dataset or
        holds non-finite values.
    """
    path = f.filename
    component = component or DEFAULT_COMPONENT
    receivers = gprmax_receivers(f)
    if not 0 <= line < len(receivers):
        raise ALPSParameterError(f"{path}: receiver {line} not in the file ({len(receivers)})")
    rx = f["rxs"][receivers[line]]
    available = [c for c in COMPONENTS if c in rx]
    if component not in available:
        raise ALPSParameterError(
            f"{path}: component {component!r} not recorded; choose one of {available}"
        )
    try:
        dt_s = float(np.asarray(f.attrs["dt"]).ravel()[0])
    except (KeyError, TypeError, ValueError, IndexError):
        raise ALPSFormatError(path, "gprMax file without a time step attribute 'dt'") from None
    if not 0 < dt_s < 1:
        raise ALPSFormatError(path, f"time step dt = {dt_s:g} s is out of range")
    dataset = rx[component]
    if not isinstance(dataset, h5py.Dataset) or dataset.ndim not in (1, 2):
        raise ALPSFormatError(f"{path}:{rx.name}/{component}", "not a 1-D or 2-D dataset")
    if dataset.dtype.kind not in "biuf":
        raise ALPSFormatError(f"{path}:{rx.name}/{component}", "not a numeric dataset")
    data = np.asarray(dataset[()], dtype=np.float32).reshape(dataset.shape[0], -1)
    if data.size == 0 or not np.isfinite(data).all():
        raise ALPSFormatError(f"{path}:{rx.name}/{component}", "empty or non-finite field")
    header = {
        "format": "gprMax B-scan",
        "component": component,
        "components": available,
        "receiver": receivers[line],
        "receivers": receivers,
        "attributes": {k: _json_attr(v) for k, v in f.attrs.items()},
    }
    if "Position" in rx.attrs:
        header["receiver_position_m"] = _json_attr(rx.attrs["Position"])
    return Radargram(data=data, sample_interval_ns=dt_s * 1e9, sources=(str(path),), header=header)
