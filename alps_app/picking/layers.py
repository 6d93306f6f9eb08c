"""The layer model: :class:`Layer`, :class:`LayerSet` and what a layer set refers to.

A :class:`LayerSet` holds the ordered internal reflection horizons (IRHs) picked on one
radargram (thesis section 2.3.3). It is a plain model without Qt: the GUI listens to its psygnal
signals and changes it only through the command objects of :mod:`alps_app.picking.commands`,
so that undo/redo and scripts share one implementation.

Picks are 0-based rows of the radargram's ``data`` (``-1`` where a layer has no pick), see the
conventions of :mod:`alps_app.io.radargram`.
"""

from __future__ import annotations

import hashlib
import uuid
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from psygnal import Signal

from alps_app.depth import ConstantPermittivity, DepthModel
from alps_app.errors import ALPSParameterError
from alps_app.geodesy import along_track_distance_m
from alps_app.io.radargram import (
    ProcessingStep,
    Radargram,
    twtt_from_rows,
)
from alps_app.picking.tracer import DEFAULT_MODE, MODES, PreparedRadargram, validate_window_sizes
from alps_app.processing.surface import (
    detect_surface_rows,
    twtt_below_surface_ns,
)

DEFAULT_COLOURS: tuple[tuple[float, float, float], ...] = (
    (0.0, 0.447, 0.741),
    (0.85, 0.325, 0.098),
    (0.929, 0.694, 0.125),
    (0.494, 0.184, 0.556),
    (0.466, 0.674, 0.188),
    (0.301, 0.745, 0.933),
    (0.635, 0.078, 0.184),
)
"""Colour cycle of new layers (RGB in [0, 1]): MATLAB's default line colour order, as ALPS used."""

EDITABLE_ATTRIBUTES = ("name", "colour", "N", "H", "P", "mode", "polarity", "visible", "notes")
"""Layer attributes that :meth:`LayerSet.set_attributes` may change (besides ``seeds``)."""


def _as_colour(colour: Iterable[float]) -> tuple[float, float, float]:
    rgb = [float(c) for c in colour]
    if len(rgb) != 3 or not all(0.0 <= c <= 1.0 for c in rgb):
        raise ALPSParameterError(f"a colour is three RGB values in [0, 1], got {colour!r}")
    r, g, b = rgb
    return r, g, b


def _as_seeds(seeds: Iterable[Iterable[int]]) -> list[tuple[int, int]]:
    out = []
    for seed in seeds:
        trace, sample = (int(v) for v in seed)
        out.append((trace, sample))
    return out


@dataclass(eq=False)
class Layer:
    """One traced layer (IRH) of a radargram.

    Attributes
    ----------
    id
        Identifier, unique and stable within its :class:`LayerSet` (kept across propagation).
    picks
        int64 ``[n_traces]``: row of the layer in every trace, -1 where there is no pick.
    confidence
        float64 ``[n_traces]``: the tracer's per-trace confidence, NaN where none (no pick, an
        imported layer or a point placed by hand); all NaN when not given (or given empty).
    low_confidence
        bool ``[n_traces]``: traces the tracer flagged for review; none when not given.
    name, colour
        Display name and RGB colour in [0, 1].
    N, H, P
        Search, shift and peak window sizes in samples (thesis eq. 2.1).
    mode, polarity
        Tracing mode (``"alps"`` or ``"global"``) and +1 to follow maxima, -1 minima.
    seeds
        The clicked ``(trace, sample)`` points the layer was traced from, in order: the first
        seeds the layer, later ones come from region retraces (and pin ``global`` paths).
        Imported layers have none.
    edited
        True once the picks were changed by hand (points placed, the layer smoothed, a region
        retraced) since it was last traced from its seeds. A layer added beside an unedited
        layer may retrace it (:class:`~alps_app.picking.commands.AddLayer`); an edited one is
        never retraced but by the user.
    visible, notes
        Display flag and free text.
    """

    id: int
    picks: np.ndarray
    confidence: np.ndarray = field(default_factory=lambda: np.zeros(0))
    low_confidence: np.ndarray = field(default_factory=lambda: np.zeros(0, bool))
    name: str = ""
    colour: tuple[float, float, float] = DEFAULT_COLOURS[0]
    N: int = 200
    H: int = 20
    P: int = 4
    mode: str = DEFAULT_MODE
    polarity: int = 1
    seeds: list[tuple[int, int]] = field(default_factory=list)
    edited: bool = False
    visible: bool = True
    notes: str = ""

    def __post_init__(self) -> None:
        self.id = int(self.id)
        self.picks = np.array(self.picks, dtype=np.int64).reshape(-1)
        n = self.picks.size
        self.picks[self.picks < 0] = -1
        self.confidence = np.array(self.confidence, float)
        if self.confidence.size == 0:
            self.confidence = np.full(n, np.nan)
        self.low_confidence = np.array(self.low_confidence, bool)
        if self.low_confidence.size == 0:
            self.low_confidence = np.zeros(n, bool)
        if self.confidence.shape != (n,) or self.low_confidence.shape != (n,):
            raise ALPSParameterError(f"layer {self.id}: per-trace arrays must have {n} values")
        self.colour = _as_colour(self.colour)
        self.N, self.H, self.P = validate_window_sizes(self.N, self.H, self.P)
        if self.mode not in MODES:
            raise ALPSParameterError(f"unknown tracing mode {self.mode!r}; use one of {MODES}")
        if self.polarity not in (1, -1):
            raise ALPSParameterError(f"polarity must be +1 or -1, got {self.polarity}")
        self.seeds = _as_seeds(self.seeds)
        self.visible = bool(self.visible)
        self.edited = bool(self.edited)
        self.name = str(self.name)
        self.notes = str(self.notes)

    @property
    def n_traces(self) -> int:
        return int(self.picks.size)

    @property
    def valid(self) -> np.ndarray:
        """bool ``[n_traces]``: traces with a pick."""
        return self.picks >= 0

    def copy(self, **changes: Any) -> Layer:
        """Deep copy, with attribute ``changes`` applied."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values.update(changes)
        return Layer(**values)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Layer):
            return NotImplemented
        for f in fields(self):
            a, b = getattr(self, f.name), getattr(other, f.name)
            if isinstance(a, np.ndarray):
                if not np.array_equal(a, b, equal_nan=a.dtype.kind == "f"):
                    return False
            elif a != b:
                return False
        return True

    __hash__ = None  # type: ignore[assignment]


@dataclass(eq=False)
class RadargramRef:
    """What a layer set needs to know about its radargram, even when the data are not loaded.

    Attributes
    ----------
    source
        Path of the radargram file ("" for an in-memory profile).
    n_traces, n_samples
        Shape of the data (``n_samples`` is None when unknown, e.g. for an imported ALPS file).
    first_sample
        Index in the full recorded trace of row 0 (see :mod:`alps_app.io.radargram`).
    sample_interval_ns, time_zero_sample, permittivity
        Vertical axis (ns per sample, row of zero two-way time, relative permittivity);
        ``sample_interval_ns`` is None when unknown.
    lat, lon, elevation, distance
        Per-trace position (decimal degrees, m) and along-track distance (m), or None.
    history
        Processing steps applied to the data the layers were picked on.
    surface_row
        Row of the snow surface (the direct-wave pick) in every trace, from which two-way time
        and depth are measured (:mod:`alps_app.processing.surface`); None: ``time_zero_sample``.
    surface_edited
        True once the user edited the surface: processing then carries it over to the new
        traces instead of detecting it again.
    content_hash
        BLAKE2b digest of the picked-on data ("" until :meth:`LayerSet.content_hash` computes
        it).
    """

    source: str
    n_traces: int
    n_samples: int | None = None
    first_sample: int = 0
    sample_interval_ns: float | None = None
    time_zero_sample: float = 0.0
    permittivity: float = 2.0
    lat: np.ndarray | None = None
    lon: np.ndarray | None = None
    elevation: np.ndarray | None = None
    distance: np.ndarray | None = None
    history: tuple[ProcessingStep, ...] = ()
    surface_row: np.ndarray | None = None
    content_hash: str = ""
    surface_edited: bool = False

    @classmethod
    def from_radargram(cls, rg: Radargram, surface_row: np.ndarray | None = None) -> RadargramRef:
        """Reference to ``rg``, including its geolocation (the data hash is computed lazily)
        and its surface (``surface_row``; detected when None, ``time_zero_sample`` for data
        without a direct wave)."""
        if surface_row is None:
            try:
                surface_row = detect_surface_rows(rg)
            except ALPSParameterError:
                surface_row = None
        return cls(
            source=rg.sources[0] if rg.sources else "",
            n_traces=rg.n_traces,
            n_samples=rg.n_samples,
            first_sample=rg.first_sample,
            sample_interval_ns=rg.sample_interval_ns,
            time_zero_sample=rg.time_zero_sample,
            permittivity=rg.permittivity,
            lat=rg.lat,
            lon=rg.lon,
            elevation=rg.elevation,
            distance=rg.distance,
            history=rg.history,
            surface_row=surface_row,
        )

    def _per_trace(self, values: np.ndarray | None) -> np.ndarray:
        return np.full(self.n_traces, np.nan) if values is None else np.asarray(values, float)

    def twtt_ns(self, rows: np.ndarray) -> np.ndarray:
        """Two-way travel time (ns) of ``rows``; NaN when the sample interval is unknown."""
        rows = np.asarray(rows, float)
        if self.sample_interval_ns is None:
            return np.full(rows.shape, np.nan)
        return twtt_from_rows(rows, self.sample_interval_ns, self.time_zero_sample)

    def surface_rows(self) -> np.ndarray:
        """Row of the surface in every trace (``time_zero_sample`` where none was picked)."""
        if self.surface_row is None:
            return np.full(self.n_traces, float(self.time_zero_sample))
        return np.asarray(self.surface_row, dtype=float)

    def twtt_below_surface_ns(self, rows: np.ndarray, traces: np.ndarray) -> np.ndarray:
        """Two-way time (ns) of ``rows`` of ``traces`` below the surface of their trace."""
        rows = np.asarray(rows, float)
        if self.sample_interval_ns is None:
            return np.full(rows.shape, np.nan)
        return twtt_below_surface_ns(rows, self.surface_rows(), self.sample_interval_ns, traces)

    def latitudes(self) -> np.ndarray:
        """Per-trace latitude (decimal degrees), NaN where unknown."""
        return self._per_trace(self.lat)

    def longitudes(self) -> np.ndarray:
        """Per-trace longitude (decimal degrees), NaN where unknown."""
        return self._per_trace(self.lon)

    def elevations(self) -> np.ndarray:
        """Per-trace elevation (m), NaN where unknown."""
        return self._per_trace(self.elevation)

    def distance_m(self) -> np.ndarray:
        """Per-trace along-track distance (m): stored, else geodesic from lat/lon, else NaN."""
        if self.distance is not None:
            return np.asarray(self.distance, float)
        return along_track_distance_m(self.latitudes(), self.longitudes())


def data_hash(data: np.ndarray) -> str:
    """Hex BLAKE2b-128 digest of an array's shape, dtype and bytes."""
    arr = np.ascontiguousarray(data)
    h = hashlib.blake2b(digest_size=16)
    h.update(f"{arr.dtype.str}{arr.shape}".encode())
    h.update(arr.data.cast("B"))
    return h.hexdigest()


@dataclass(frozen=True)
class TransectLink:
    """Link of a layer set to the one of the previous file of a transect.

    Attributes
    ----------
    previous_source
        Radargram path of the previous file.
    previous_uid
        :attr:`LayerSet.uid` of the previous file's layer set.
    layer_map
        ``{this layer id: previous file's layer id}``.
    """

    previous_source: str
    previous_uid: str
    layer_map: dict[int, int] = field(default_factory=dict)


class LayerSet:
    """The ordered layers picked on one radargram, with change events.

    Parameters
    ----------
    ref
        The radargram reference (or pass ``radargram``, from which it is derived).
    radargram
        The loaded radargram, when available (needed to trace).
    layers
        Initial layers (their ids must be unique).
    link
        Link to the previous file's layer set of a transect.
    uid
        Unique identifier of this layer set (a new random one by default).
    depth_model
        The session's depth model (:mod:`alps_app.depth`); None: a constant permittivity of
        the radargram's ``permittivity`` (see :attr:`depth_model`).

    Signals
    -------
    layer_added(id, index)
        A layer was inserted at ``index``.
    layer_removed(id)
        A layer was removed.
    layer_changed(ids, first_trace, last_trace)
        Picks or attributes of the layers ``ids`` changed over traces ``first..last``
        (inclusive; the whole file for attribute changes).
    surface_changed()
        The surface rows were edited (:meth:`set_surface`).
    """

    layer_added = Signal(int, int)
    layer_removed = Signal(int)
    layer_changed = Signal(tuple, int, int)
    surface_changed = Signal()

    def __init__(
        self,
        ref: RadargramRef | None = None,
        *,
        radargram: Radargram | None = None,
        layers: Iterable[Layer] = (),
        link: TransectLink | None = None,
        uid: str | None = None,
        depth_model: DepthModel | None = None,
    ) -> None:
        if ref is None:
            if radargram is None:
                raise ALPSParameterError("a LayerSet needs a radargram or a radargram reference")
            ref = RadargramRef.from_radargram(radargram)
        self.ref = ref
        self.chosen_depth_model = depth_model
        self.radargram: Radargram | None = None
        self.link = link
        self.uid = uid or uuid.uuid4().hex
        self._layers: list[Layer] = []
        self._prepared: PreparedRadargram | None = None
        for layer in layers:
            self._check_new(layer)
            self._layers.append(layer)
        if radargram is not None:
            self.attach(radargram, ref=self.ref)

    # --- radargram --------------------------------------------------------------------------
    @property
    def n_traces(self) -> int:
        return self.ref.n_traces

    def attach(self, radargram: Radargram, ref: RadargramRef | None = None) -> None:
        """Attach the loaded radargram (same number of traces) and refresh the reference.

        Raises :class:`ALPSParameterError` when the trace counts differ or a pick lies below
        the last sample of the radargram.

        Positions already known (e.g. from an imported ALPS file) are kept when the radargram
        has none. When the radargram's ``first_sample`` convention differs from the one the
        picks were made in, picks and seeds are re-based so they keep pointing at the same
        samples of the full trace.
        """
        if radargram.n_traces != self.ref.n_traces:
            raise ALPSParameterError(
                f"radargram has {radargram.n_traces} traces, the layers {self.ref.n_traces}"
            )
        shift = self.ref.first_sample - radargram.first_sample
        kept = None if self.ref.surface_row is None else self.ref.surface_rows() + shift
        new = ref or RadargramRef.from_radargram(radargram, surface_row=kept)
        if ref is None:
            new.surface_edited = self.ref.surface_edited
        if not radargram.has_gps and self.ref.lat is not None:
            new.lat, new.lon = self.ref.lat, self.ref.lon
        if not new.source:
            new.source = self.ref.source
        shift = self.ref.first_sample - new.first_sample
        deepest = max((int(layer.picks.max()) for layer in self._layers), default=-1) + shift
        if deepest >= radargram.n_samples:
            raise ALPSParameterError(
                f"the layers reach sample {deepest}, the radargram has {radargram.n_samples}"
            )
        self.ref = new
        self.radargram = radargram
        self._prepared = None
        if shift and self._layers:
            for layer in self._layers:
                layer.picks[layer.valid] += shift
                layer.seeds = [(t, s + shift) for t, s in layer.seeds]
            self.layer_changed.emit(self.ids, 0, self.n_traces - 1)

    @property
    def depth_model(self) -> DepthModel:
        """The depth model of the session: the chosen one (:attr:`chosen_depth_model`), else a
        constant permittivity of the radargram's ``permittivity`` (the behaviour before depth
        models existed)."""
        if self.chosen_depth_model is not None:
            return self.chosen_depth_model
        return ConstantPermittivity(self.ref.permittivity)

    def depth_m(self, rows: np.ndarray, traces: np.ndarray) -> np.ndarray:
        """Depth (m) of ``rows`` of ``traces`` below the surface of their trace, through
        :attr:`depth_model`."""
        return self.depth_model.depth_m(self.ref.twtt_below_surface_ns(rows, traces))

    def depth_sigma_m(self, rows: np.ndarray, traces: np.ndarray) -> np.ndarray | None:
        """1-sigma depth uncertainty (m) of ``rows`` of ``traces``, None when the depth model
        has none."""
        return self.depth_model.depth_sigma_m(self.ref.twtt_below_surface_ns(rows, traces))

    def detach(self) -> None:
        """Drop the loaded radargram (and the tracer's cache); the reference stays."""
        self.radargram = None
        self._prepared = None

    def content_hash(self) -> str:
        """Digest of the loaded radargram's data (:func:`data_hash`), computed once and kept
        in :attr:`ref`; the stored digest when the data are not loaded."""
        if not self.ref.content_hash and self.radargram is not None:
            self.ref.content_hash = data_hash(self.radargram.data)
        return self.ref.content_hash

    def require_radargram(self) -> Radargram:
        """The loaded radargram; raises :class:`ALPSParameterError` when there is none."""
        if self.radargram is None:
            raise ALPSParameterError(f"the radargram {self.ref.source!r} is not loaded")
        return self.radargram

    def prepared(self) -> PreparedRadargram:
        """The tracer's cache of the loaded radargram, built on first use and kept until
        :meth:`detach` (a float64 copy of the data: eight bytes per sample)."""
        if self._prepared is None:
            self._prepared = PreparedRadargram(self.require_radargram().data)
        return self._prepared

    # --- access -----------------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self._layers)

    def __iter__(self) -> Iterator[Layer]:
        return iter(tuple(self._layers))

    def __getitem__(self, layer_id: int) -> Layer:
        for layer in self._layers:
            if layer.id == layer_id:
                return layer
        raise KeyError(f"no layer with id {layer_id}")

    def __contains__(self, layer_id: object) -> bool:
        return any(layer.id == layer_id for layer in self._layers)

    @property
    def ids(self) -> tuple[int, ...]:
        return tuple(layer.id for layer in self._layers)

    def index_of(self, layer_id: int) -> int:
        return self.ids.index(self[layer_id].id)

    def snapshot(self) -> tuple[Layer, ...]:
        """Deep copies of the layers, in order (to compare states exactly)."""
        return tuple(layer.copy() for layer in self._layers)

    def new_id(self) -> int:
        """An id not used by any layer of the set."""
        return max(self.ids, default=0) + 1

    def next_colour(self) -> tuple[float, float, float]:
        """Colour of the next new layer, cycling through :data:`DEFAULT_COLOURS`."""
        return DEFAULT_COLOURS[len(self._layers) % len(DEFAULT_COLOURS)]

    # --- mutation (used by the commands) ----------------------------------------------------
    def _check_new(self, layer: Layer) -> None:
        if layer.n_traces != self.n_traces:
            raise ALPSParameterError(
                f"layer {layer.id} has {layer.n_traces} traces, the radargram {self.n_traces}"
            )
        if layer.id in self:
            raise ALPSParameterError(f"layer id {layer.id} is already used")

    def insert(self, layer: Layer, index: int | None = None) -> int:
        """Insert ``layer`` (at the end by default); returns its index."""
        self._check_new(layer)
        index = len(self._layers) if index is None else index
        self._layers.insert(index, layer)
        self.layer_added.emit(layer.id, index)
        return index

    def remove(self, layer_id: int) -> tuple[Layer, int]:
        """Remove a layer; returns it and the index it had."""
        index = self.index_of(layer_id)
        layer = self._layers.pop(index)
        self.layer_removed.emit(layer_id)
        return layer, index

    def set_surface(self, traces: np.ndarray, rows: np.ndarray, edited: bool = True) -> None:
        """Set the surface row of ``traces`` (rows may be fractional) and whether the surface
        counts as edited by hand."""
        surface = self.ref.surface_rows().copy()
        surface[np.asarray(traces, np.int64)] = rows
        self.ref.surface_row = surface
        self.ref.surface_edited = bool(edited)
        self.surface_changed.emit()

    def write_traces(
        self,
        layer_id: int,
        traces: np.ndarray,
        picks: np.ndarray,
        confidence: np.ndarray,
        low_confidence: np.ndarray,
        edited: bool | None = None,
    ) -> None:
        """Set picks, confidence and flags of a layer at the given (sorted) ``traces``, and its
        :attr:`Layer.edited` mark unless ``edited`` is None."""
        layer = self[layer_id]
        traces = np.asarray(traces, np.int64)
        if edited is not None:
            layer.edited = bool(edited)
        if traces.size == 0:
            return
        layer.picks[traces] = picks
        layer.confidence[traces] = confidence
        layer.low_confidence[traces] = low_confidence
        self.layer_changed.emit((layer_id,), int(traces.min()), int(traces.max()))

    def set_attributes(self, layer_id: int, **changes: Any) -> dict[str, Any]:
        """Change attributes (:data:`EDITABLE_ATTRIBUTES` and ``seeds``); returns the old values.

        The new values are validated as in :class:`Layer`.
        """
        layer = self[layer_id]
        unknown = set(changes) - {*EDITABLE_ATTRIBUTES, "seeds"}
        if unknown:
            raise ALPSParameterError(f"cannot set layer attribute(s) {sorted(unknown)}")
        checked = layer.copy(**changes)
        old = {name: getattr(layer, name) for name in changes}
        for name in changes:
            setattr(layer, name, getattr(checked, name))
        self.layer_changed.emit((layer_id,), 0, self.n_traces - 1)
        return old

    def __repr__(self) -> str:
        return f"LayerSet({len(self)} layers, {self.n_traces} traces, source={self.ref.source!r})"
