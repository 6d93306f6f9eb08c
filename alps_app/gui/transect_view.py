"""What the picking view shows of a transect: files laid end to end, layer curves, and the
read-out under the cursor. Functions of the model's state; the widgets draw what they return."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from alps_app.gui.radargram_view import LayerCurve, Section
from alps_app.io.radargram import haversine_m
from alps_app.picking.transect import FileState


def _gap_m(a: FileState, b: FileState) -> float:
    """Distance (m) from the last trace of ``a`` to the first trace of ``b``."""
    ra, rb = a.radargram, b.radargram
    if ra.has_gps and rb.has_gps:
        ia = np.flatnonzero(np.isfinite(ra.lat))[-1]
        ib = np.flatnonzero(np.isfinite(rb.lat))[0]
        gap = float(haversine_m(ra.lat[ia], ra.lon[ia], rb.lat[ib], rb.lon[ib]))
        if np.isfinite(gap):
            return gap
    d = a.distance[np.isfinite(a.distance)]
    return float(np.mean(np.diff(d))) if d.size > 1 else 0.0


def sections(files: Sequence[FileState]) -> dict[int, Section]:
    """Sections of the loaded files laid end to end (trace index and along-track distance),
    by file index."""
    out: dict[int, Section] = {}
    x, dist = 0, 0.0
    previous: FileState | None = None
    for index, f in enumerate(files):
        if not f.loaded:
            continue
        if previous is not None:
            d = previous.distance[np.isfinite(previous.distance)]
            dist += (float(d.max()) if d.size else 0.0) + _gap_m(previous, f)
        out[index] = Section(f.radargram, x, dist)
        x += f.radargram.n_traces
        previous = f
    return out


def _rgb(colour: tuple[float, float, float]) -> tuple[int, int, int]:
    r, g, b = (int(round(255 * c)) for c in colour)
    return r, g, b


def layer_curves(
    files: Sequence[FileState],
    shown: Sequence[Section],
    current: int,
    highlight: int | None,
) -> list[LayerCurve]:
    """Curves of the layers of the files of the ``shown`` sections; ``highlight`` is a layer id
    of the current file."""
    index_of = {id(f.radargram): i for i, f in enumerate(files) if f.loaded}
    curves = []
    for section in shown:
        index = index_of.get(id(section.radargram))
        if index is None:
            continue
        layerset = files[index].layerset
        x = np.arange(layerset.n_traces) + section.x_offset
        for layer in layerset:
            curves.append(
                LayerCurve(
                    key=(index, layer.id),
                    name=layer.name,
                    color=_rgb(layer.colour),
                    x=x,
                    picks=layer.picks,
                    low_confidence=layer.low_confidence,
                    visible=layer.visible,
                    highlighted=index == current and layer.id == highlight,
                )
            )
    return curves


def cursor_readout(
    files: Sequence[FileState], section: Section, x: float, y: float
) -> tuple[str, float, float]:
    """Status text at view point ``(x, y)`` of ``section`` (file, trace, km, sample, ns and m
    below the surface of that trace, position, amplitude), and the latitude and longitude
    there (NaN: unknown)."""
    rg = section.radargram
    state = next(f for f in files if f.radargram is rg)
    trace = int(np.clip(round(x) - section.x_offset, 0, rg.n_traces - 1))
    row = int(np.clip(round(y), 0, rg.n_samples - 1))
    parts = [state.path.name, f"trace {trace} (transect {int(round(x))})"]
    d = state.distance[trace]
    if np.isfinite(d):
        parts.append(f"{(d + section.distance_offset_m) / 1000:.3f} km")
    at, rows = np.array([trace]), np.array([row])
    parts += [
        f"sample {row}",
        f"{float(state.layerset.ref.twtt_below_surface_ns(rows, at)[0]):.1f} ns",
        f"{float(state.layerset.depth_m(rows, at)[0]):.2f} m below the surface",
    ]
    lat = float(rg.lat[trace]) if rg.lat is not None else np.nan
    lon = float(rg.lon[trace]) if rg.lon is not None else np.nan
    if np.isfinite(lat) and np.isfinite(lon):
        parts.append(f"{lat:.5f}, {lon:.5f}")
    parts.append(f"amplitude {rg.data[row, trace]:.4g}")
    return "   ".join(parts), lat, lon
