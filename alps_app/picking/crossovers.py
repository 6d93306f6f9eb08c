"""Crossovers: where the GPS tracks of two files (or two passes of one file) meet, and the misfit
of the layers they share there.

Tracks are polylines through the positioned traces, compared in a common projected frame
(:func:`alps_app.geodesy.resolve_crs` ``auto`` of all positions), so tracks of sparse
(stacked) traces that cross between two traces are found too. Segment pairs closer than
``max_distance_m`` form candidate regions; each region (a run of pairs whose segments stay
within a few trace spacings of each other) gives one crossover where the tracks come closest,
reported at the trace of each file nearest to that point, with the geodesic separation of those
two traces (at most half a trace spacing more than ``max_distance_m``). Within one file,
segments less than :data:`SAME_PASS_FACTOR` ``max_distance_m`` apart along the track are the
same pass, not a crossover.

For every layer name found in both files, the crossover reports each file's depth at its trace
(through that file's depth model, from the surface) and the misfit ``depth_a - depth_b``; a
layer without a pick at that trace gives empty cells.

For one file being picked, :func:`crossovers_with` lists its crossings with other files (what
the GUI marks on the view and the map), and :func:`seed_from_crossover` carries a layer of the
other file into it: a new layer seeded at the trace of the crossing, at the depth the other
file's layer has there (through each file's own depth model), snapped to the strongest
reflector within the layer's peak window.
"""

from __future__ import annotations

import csv
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from alps_app.atomic import atomic_write
from alps_app.errors import ALPSParameterError
from alps_app.geodesy import geodesic_distance_m, project, resolve_crs
from alps_app.picking.commands import AddLayer
from alps_app.picking.export import csv_cell
from alps_app.picking.layers import Layer, LayerSet
from alps_app.picking.seeding import typed_seed

CROSSOVER_COLUMNS = (
    "file_a",
    "trace_a",
    "file_b",
    "trace_b",
    "lat",
    "lon",
    "separation_m",
    "name",
    "depth_a_m",
    "depth_b_m",
    "misfit_m",
)
"""Columns of the crossover table, in order."""

DEFAULT_MAX_DISTANCE_M = 10.0
"""Tracks closer than this (m) cross."""

SAME_PASS_FACTOR = 3.0
"""Within one file, traces closer along the track than this many ``max_distance_m`` are one
pass."""

REGION_TRACES = 3
"""A candidate region continues while both trace numbers move by at most this many trace
spacings of the crossing window."""


@dataclass(frozen=True)
class Crossing:
    """The closest approach of two tracks: trace ``trace_a`` of A and ``trace_b`` of B."""

    trace_a: int
    trace_b: int
    lat: float
    lon: float
    separation_m: float


@dataclass(frozen=True)
class CrossoverRow:
    """One row of the crossover table (a layer name at a crossing; name "" when none shared)."""

    file_a: str
    trace_a: int
    file_b: str
    trace_b: int
    lat: float
    lon: float
    separation_m: float
    name: str
    depth_a_m: float
    depth_b_m: float

    @property
    def misfit_m(self) -> float:
        return self.depth_a_m - self.depth_b_m


def _xy(layerset: LayerSet, crs) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the positioned traces and their projected ``[k, 2]`` coordinates."""
    lat, lon = layerset.ref.latitudes(), layerset.ref.longitudes()
    ok = np.flatnonzero(np.isfinite(lat) & np.isfinite(lon))
    x, y = project(crs, lat[ok], lon[ok])
    return ok, np.column_stack([x, y])


def _segments(xy: np.ndarray) -> np.ndarray:
    """Shapely line segments between consecutive points (a single point: a degenerate one)."""
    import shapely

    if len(xy) == 1:
        return shapely.points(xy)
    return shapely.linestrings(np.stack([xy[:-1], xy[1:]], axis=1))


def _regions(pairs: np.ndarray, window: int) -> list[np.ndarray]:
    """Split ``pairs`` ``[k, 2]`` (segment of A, segment of B) into runs of neighbours."""
    if len(pairs) == 0:
        return []
    pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
    regions, start = [], 0
    for i in range(1, len(pairs)):
        da = pairs[i, 0] - pairs[i - 1, 0]
        db = abs(pairs[i, 1] - pairs[i - 1, 1])
        if da > window or db > window:
            regions.append(pairs[start:i])
            start = i
    regions.append(pairs[start:])
    return regions


def _nearest_trace(xy: np.ndarray, segment: int, point: np.ndarray) -> int:
    """The end of ``segment`` (an index into ``xy``) nearest to ``point``."""
    ends = [segment, min(segment + 1, len(xy) - 1)]
    return min(ends, key=lambda k: float(np.hypot(*(xy[k] - point))))


def find_crossings(
    a: LayerSet, b: LayerSet | None = None, max_distance_m: float = DEFAULT_MAX_DISTANCE_M
) -> list[Crossing]:
    """Crossings of the tracks of ``a`` and ``b`` (``b`` None: of ``a`` with itself).

    Both files need positions (see :func:`crossovers`, which skips those without).
    """
    import shapely

    same = b is None
    b = a if b is None else b
    lat = np.concatenate([a.ref.latitudes(), b.ref.latitudes()])
    lon = np.concatenate([a.ref.longitudes(), b.ref.longitudes()])
    crs = resolve_crs("auto", lat, lon)
    ia, xya = _xy(a, crs)
    ib, xyb = _xy(b, crs)
    seg_a, seg_b = _segments(xya), _segments(xyb)
    found = shapely.STRtree(seg_b).query(seg_a, predicate="dwithin", distance=max_distance_m)
    pairs = found.T.astype(np.int64).reshape(-1, 2)
    if same and len(pairs):
        dist = a.ref.distance_m()[ia]
        apart = np.abs(dist[pairs[:, 0]] - dist[pairs[:, 1]])
        keep = (pairs[:, 1] - pairs[:, 0] >= 2) & (apart > SAME_PASS_FACTOR * max_distance_m)
        pairs = pairs[keep]
    steps = np.hypot(*np.diff(xya, axis=0).T) if len(xya) > 1 else np.zeros(0)
    spacing = float(np.median(steps[steps > 0])) if np.any(steps > 0) else max_distance_m
    window = REGION_TRACES * max(1, int(np.ceil(2 * max_distance_m / spacing)))
    out = []
    for region in _regions(pairs, window):
        gap = shapely.distance(seg_a[region[:, 0]], seg_b[region[:, 1]])
        i, j = region[int(np.argmin(gap))]
        near = shapely.get_coordinates(shapely.shortest_line(seg_a[i], seg_b[j]))
        ta = int(ia[_nearest_trace(xya, int(i), near[0])])
        tb = int(ib[_nearest_trace(xyb, int(j), near[1])])
        la, lo = a.ref.latitudes()[ta], a.ref.longitudes()[ta]
        lb, lob = b.ref.latitudes()[tb], b.ref.longitudes()[tb]
        separation = float(geodesic_distance_m(la, lo, lb, lob))
        out.append(Crossing(ta, tb, (la + lb) / 2, (lo + lob) / 2, separation))
    return out


def _depths_at(layerset: LayerSet, names: Sequence[str], trace: int) -> np.ndarray:
    """Depth (m) of each layer of ``names`` at ``trace`` (one call of the depth model); NaN
    without such a layer or pick."""
    layers: dict[str, Layer] = {}
    for layer in layerset:
        layers.setdefault(layer.name, layer)
    rows = np.array([layers[n].picks[trace] if n in layers else -1 for n in names], np.int64)
    out = np.full(len(names), np.nan)
    ok = rows >= 0
    if ok.any():
        out[ok] = layerset.depth_m(rows[ok], np.full(int(ok.sum()), trace))
    return out


def crossover_rows(
    a: LayerSet, b: LayerSet, crossing: Crossing, file_a: str, file_b: str
) -> list[CrossoverRow]:
    """The rows of one crossing: one per layer name in both files (a single row with name ""
    when they share none)."""
    names_b = {l.name for l in b}
    shared = [l.name for l in a if l.name in names_b]
    base = (
        file_a,
        crossing.trace_a,
        file_b,
        crossing.trace_b,
        crossing.lat,
        crossing.lon,
        crossing.separation_m,
    )
    if not shared:
        return [CrossoverRow(*base, "", float("nan"), float("nan"))]
    depth_a, depth_b = (
        _depths_at(a, shared, crossing.trace_a),
        _depths_at(b, shared, crossing.trace_b),
    )
    return [CrossoverRow(*base, n, da, db) for n, da, db in zip(shared, depth_a, depth_b)]


def crossovers(
    sessions: Sequence[tuple[str, LayerSet]], max_distance_m: float = DEFAULT_MAX_DISTANCE_M
) -> tuple[list[CrossoverRow], list[str]]:
    """Crossovers between every pair of ``(file name, layer set)`` and of each with itself.

    Returns the rows and notes (one per file skipped for lack of GPS positions).
    """
    usable, notes = [], []
    for name, layerset in sessions:
        if not has_positions(layerset):
            notes.append(f"{name}: no GPS positions, skipped")
        else:
            usable.append((name, layerset))
    rows: list[CrossoverRow] = []
    for i, (name_a, a) in enumerate(usable):
        for name_b, b in usable[i:]:
            other = None if b is a else b
            for crossing in find_crossings(a, other, max_distance_m):
                rows.extend(crossover_rows(a, b, crossing, name_a, name_b))
    return rows, notes


@dataclass(frozen=True)
class FileCrossing:
    """A crossing of file A (the one being picked) with file ``other`` (B, possibly A itself).

    Attributes
    ----------
    other
        File name of B.
    layerset
        B's layers (with its positions and depth model).
    crossing
        Where the tracks cross (``trace_a`` of A, ``trace_b`` of B).
    """

    other: str
    layerset: LayerSet
    crossing: Crossing

    def rows(self, a: LayerSet, name_a: str) -> list[CrossoverRow]:
        """One row per layer name of A or B (A's first), depths as they are now: a layer only
        one file has gives NaN on the other side (a layer B can carry into A)."""
        b, c = self.layerset, self.crossing
        names = list(dict.fromkeys([l.name for l in a] + [l.name for l in b]))
        base = (name_a, c.trace_a, self.other, c.trace_b, c.lat, c.lon, c.separation_m)
        depth_a, depth_b = _depths_at(a, names, c.trace_a), _depths_at(b, names, c.trace_b)
        return [CrossoverRow(*base, n, da, db) for n, da, db in zip(names, depth_a, depth_b)]


def has_positions(layerset: LayerSet) -> bool:
    """True when at least two traces have a position (what a crossing needs)."""
    lat, lon = layerset.ref.latitudes(), layerset.ref.longitudes()
    return int(np.count_nonzero(np.isfinite(lat) & np.isfinite(lon))) >= 2


def _may_cross(a: LayerSet, b: LayerSet, max_distance_m: float) -> bool:
    """False when the boxes of the two tracks are farther apart than ``max_distance_m`` (a
    cheap test before comparing the tracks segment by segment). Conservative: a degree of
    latitude is more than 110 km everywhere, the longitude margin is taken at the box's highest
    latitude, both doubled; boxes apart in longitude but spanning 180 degrees are compared."""
    boxes = []
    for ls in (a, b):
        lat, lon = ls.ref.latitudes(), ls.ref.longitudes()
        ok = np.isfinite(lat) & np.isfinite(lon)
        boxes.append((lat[ok].min(), lat[ok].max(), lon[ok].min(), lon[ok].max()))
    (s1, n1, w1, e1), (s2, n2, w2, e2) = boxes
    margin_lat = 2 * max_distance_m / 110_000.0
    coslat = np.cos(np.radians(min(max(abs(s1), abs(n1), abs(s2), abs(n2)), 89.9)))
    margin_lon = 2 * max_distance_m / (110_000.0 * coslat)
    apart_lat = s2 > n1 + margin_lat or s1 > n2 + margin_lat
    apart_lon = w2 > e1 + margin_lon or w1 > e2 + margin_lon
    return not (apart_lat or (apart_lon and max(e1, e2) - min(w1, w2) < 180.0))


def crossovers_with(
    a: LayerSet,
    others: Sequence[tuple[str, LayerSet]],
    max_distance_m: float = DEFAULT_MAX_DISTANCE_M,
) -> list[FileCrossing]:
    """Crossings of ``a`` with each ``(file name, layer set)`` of ``others`` (``a`` itself among
    them: its own second passes), in the order of ``others`` and along ``a``. Files without
    positions give none."""
    if not has_positions(a):
        return []
    out = []
    for name, b in others:
        if has_positions(b) and (b is a or _may_cross(a, b, max_distance_m)):
            found = find_crossings(a, None if b is a else b, max_distance_m)
            out += [FileCrossing(name, b, c) for c in sorted(found, key=lambda c: c.trace_a)]
    return out


def seed_from_crossover(
    a: LayerSet, crossing: FileCrossing, name: str, snap_radius: int | None = None
) -> AddLayer:
    """The command adding to ``a`` the layer ``name`` of the other file, seeded at the crossing.

    The seed is at ``trace_a`` of the crossing, at the row whose depth (``a``'s depth model)
    is the other file's depth of that layer at ``trace_b`` (its own depth model), snapped to the
    strongest reflector of the layer's polarity within ``snap_radius`` rows (default: the
    layer's peak window P, thesis eq. 2.1: the depth is known, only the peak is looked for).
    The new layer has the other layer's name, colour, N/H/P, mode and polarity, so later
    crossovers pair them.

    Raises
    ------
    ALPSParameterError
        The other file has no such layer, or no pick at ``trace_b``, or the depth is outside
        the trace of ``a``.
    """
    b, c = crossing.layerset, crossing.crossing
    layer = next((l for l in b if l.name == name), None)
    if layer is None:
        raise ALPSParameterError(f"{crossing.other} has no layer {name!r}")
    depth = float(_depths_at(b, [name], c.trace_b)[0])
    if not np.isfinite(depth):
        raise ALPSParameterError(f"{name} of {crossing.other} has no pick at trace {c.trace_b}")
    radius = layer.P if snap_radius is None else snap_radius
    seed = typed_seed(a, c.trace_a, depth, "depth", radius, layer.polarity)
    return AddLayer(
        a,
        seed,
        layer.N,
        layer.H,
        layer.P,
        layer.mode,
        polarity=layer.polarity,
        name=layer.name,
        colour=layer.colour,
    )


def write_crossovers(path: str | os.PathLike[str], rows: Sequence[CrossoverRow]) -> Path:
    """Write ``rows`` as CSV with the header :data:`CROSSOVER_COLUMNS` (atomically)."""

    def write(tmp: Path) -> None:
        with open(tmp, "w", newline="", encoding="utf-8") as fh:
            out = csv.writer(fh)
            out.writerow(CROSSOVER_COLUMNS)
            for row in rows:
                out.writerow([csv_cell(getattr(row, c)) for c in CROSSOVER_COLUMNS])

    return atomic_write(path, write)
