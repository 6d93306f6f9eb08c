"""Undoable edits of a :class:`~alps_app.picking.layers.LayerSet` and the :class:`CommandStack`.

Every change a user makes to the layers is a command object with ``do()`` (which also redoes),
``undo()`` and a ``text`` for menus. A command computes its result (e.g. a trace) the first
time it is done and stores both states, so undo and redo restore *exactly* the earlier states
without re-running the tracer. Commands whose :attr:`Command.merge_id` is not -1 may absorb a
following command of the same kind (a drag of a point becomes one undo step). The GUI wraps
these objects in a ``QUndoStack``; scripts and tests use :class:`CommandStack`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
from psygnal import Signal

from alps_app.errors import ALPSParameterError
from alps_app.picking.editing import SMOOTH_WINDOW_TRACES, clip_rows, smooth_picks
from alps_app.picking.layers import DEFAULT_COLOURS, EDITABLE_ATTRIBUTES, Layer, LayerSet
from alps_app.picking.neighbour_retrace import (
    retrace_neighbours,
    review_stack,
    seed_traces,
)
from alps_app.picking.seeded_trace import distinct_seeds, trace_from_seeds
from alps_app.picking.tracer import (
    DEFAULT_MODE,
    TraceResult,
    retrace,
    trace_layer,
    trace_layer_in_stack,
    trace_layers,
)
from alps_app.progress import Task, ensure_task


class Command(ABC):
    """Base class of the undoable edits.

    Attributes
    ----------
    text
        Short description for undo/redo menus ("Add layer 3").
    merge_id
        Commands with equal ``merge_id`` (not -1) may merge; see :meth:`merge_with`.
    """

    merge_id = -1

    def __init__(self, layerset: LayerSet, text: str) -> None:
        self.layerset = layerset
        self.text = text

    @abstractmethod
    def do(self) -> None:
        """Apply (or re-apply) the edit."""

    @abstractmethod
    def undo(self) -> None:
        """Revert the edit."""

    def merge_with(self, other: Command) -> bool:
        """Absorb ``other`` (already done) into this command; False when not possible."""
        return False


def _trace_kwargs(layer: Layer) -> dict[str, Any]:
    return {"N": layer.N, "H": layer.H, "P": layer.P, "mode": layer.mode}


def _take_result(layer: Layer, result: TraceResult) -> None:
    """Give a new ``layer`` the picks, confidence and review flags the tracer found (copies)."""
    layer.picks = np.asarray(result.picks, np.int64).copy()
    layer.confidence = np.asarray(result.confidence, float).copy()
    layer.low_confidence = np.asarray(result.low_confidence, bool).copy()


class AddLayer(Command):
    """Seed and trace a new layer across the whole file.

    A ``global`` layer added to a file that already holds ``global`` layers of its polarity is
    traced with them as its stack (:func:`~alps_app.picking.tracer.trace_layer_in_stack`):
    steered by their slope and kept between its neighbours at its seed. The layers next to it
    are then retraced with it in their stack, as long as that moves them
    (:func:`~alps_app.picking.neighbour_retrace.retrace_neighbours`), and the others that
    left their place in the new stack are retraced in it or flagged there
    (:func:`~alps_app.picking.neighbour_retrace.review_stack`); layers edited by hand are
    kept as they are; undo restores them all exactly.

    Parameters
    ----------
    layerset
        Target; its radargram must be loaded.
    seed
        ``(trace, row)`` clicked by the user.
    N, H, P
        Search, shift and peak windows (samples), thesis eq. 2.1.
    mode, polarity
        Tracing mode (``"alps"`` or ``"global"``) and +1 (maxima) / -1 (minima).
    name, colour
        Defaults: "Layer <id>" and the next colour of the cycle.

    Attributes
    ----------
    result
        The tracer's :class:`~alps_app.picking.tracer.TraceResult` (status, warnings), after
        the first ``do()``.
    """

    def __init__(
        self,
        layerset: LayerSet,
        seed: tuple[int, int],
        N: int = 200,
        H: int = 20,
        P: int = 4,
        mode: str = DEFAULT_MODE,
        *,
        polarity: int = 1,
        name: str | None = None,
        colour: tuple[float, float, float] | None = None,
    ) -> None:
        super().__init__(layerset, "Add layer")
        self.seed = (int(seed[0]), int(seed[1]))
        self.layer = Layer(
            id=layerset.new_id(),
            picks=np.full(layerset.n_traces, -1),
            N=N,
            H=H,
            P=P,
            mode=mode,
            polarity=polarity,
            name=name or "",
            colour=colour or layerset.next_colour(),
            seeds=[self.seed],
        )
        if not self.layer.name:
            self.layer.name = f"Layer {self.layer.id}"
        self.text = f"Add {self.layer.name}"
        self.result: TraceResult | None = None
        self._stack = self._stack_of(layerset)
        self._updates: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        self._retraced_ids: set[int] = set()
        self._before: dict[int, Layer] = {}
        self._applied: list[Layer] = []
        self._traced = False

    def _stack_of(self, layerset: LayerSet) -> list[Layer]:
        """Copies of the ``global`` layers of the new layer's polarity, taken now: the layer is
        traced with the stack as it was clicked on, even if :meth:`trace` runs later on another
        thread."""
        if self.layer.mode != "global":
            return []
        return [
            other.copy()
            for other in layerset
            if other.mode == "global" and other.polarity == self.layer.polarity
        ]

    @property
    def retraced(self) -> list[Layer]:
        """The layers the last :meth:`do` changed by retracing them (beside the new one or
        where the new stack showed them off their place), as they were before."""
        return [old for old in self._applied if old.id in self._retraced_ids]

    @property
    def reflagged(self) -> list[Layer]:
        """The other layers the last :meth:`do` gave review flags where they left their place in
        the stack (:func:`~alps_app.picking.neighbour_retrace.review_stack`), as they were."""
        return [old for old in self._applied if old.id not in self._retraced_ids]

    def trace(self, task: Task | None = None) -> TraceResult:
        """Trace the new layer, then retrace its neighbours and review the others (once;
        later calls return the same result).

        Reads only the radargram's tracer cache and the stack copied when the command was
        made, changes nothing: any thread (the GUI's worker), while :meth:`do` applies the
        result. ``task`` is checked before each trace.
        """
        if self.result is None:
            task = ensure_task(task)
            task.check("tracing the new layer")
            prepared = self.layerset.prepared()
            layer = self.layer
            if self._stack:
                stack = self._stack
                result = trace_layer_in_stack(
                    prepared, self.seed[0], self.seed[1],
                    np.array([other.picks for other in stack]),
                    np.array([other.confidence for other in stack]),
                    seed_traces(stack, self.seed[0]),
                    layer.N, layer.H, layer.P, polarity=layer.polarity,
                )  # fmt: skip
                task.progress(0.3, f"Traced {layer.name}")
                traced = layer.copy()
                _take_result(traced, result)
                layers, new = [*stack, traced], len(stack)
                retraced = retrace_neighbours(prepared, layers, new, task.sub(0.3, 0.8))
                reviewed, flagged = review_stack(
                    prepared, layers, new, retraced, task.sub(0.8, 1.0)
                )
                retraced |= reviewed
                self._updates = {
                    stack[k].id: (r.picks, r.confidence, r.low_confidence)
                    for k, r in retraced.items()
                }
                self._retraced_ids = set(self._updates)
                for k, flags in flagged.items():
                    self._updates[stack[k].id] = (stack[k].picks, stack[k].confidence, flags)
                self._before = {other.id: other for other in stack if other.id in self._updates}
                self._stack = []  # only the layers changed are kept for undo
            else:
                result = trace_layer(
                    prepared, self.seed[0], self.seed[1], **_trace_kwargs(layer),
                    polarity=layer.polarity,
                )  # fmt: skip
            self.result = result
            task.progress(1.0, f"Traced {layer.name}")
        return self.result

    def do(self) -> None:
        if not self._traced:
            _take_result(self.layer, self.trace())
            self._traced = True
        self.layerset.insert(self.layer.copy())
        every = np.arange(self.layerset.n_traces)
        self._applied = []
        for layer_id, (picks, confidence, flags) in self._updates.items():
            old = self._before[layer_id]
            if layer_id not in self.layerset or self.layerset[layer_id] != old:
                continue  # changed since the click (or gone): the user's version stays
            changed = old.copy(picks=picks, confidence=confidence, low_confidence=flags)
            if changed == old:
                continue
            self.layerset.write_traces(
                layer_id, every, changed.picks, changed.confidence, changed.low_confidence
            )
            self._applied.append(old)

    def undo(self) -> None:
        every = np.arange(self.layerset.n_traces)
        for old in self._applied:
            self.layerset.write_traces(old.id, every, old.picks, old.confidence, old.low_confidence)
        self.layerset.remove(self.layer.id)


class AddLayers(Command):
    """Seed and trace several new layers together: one undo step.

    The layers are traced with :func:`~alps_app.picking.tracer.trace_layers`, so ``global``
    layers keep their order in the stack (:mod:`alps_app.picking.joint_tracing`), which
    :class:`AddLayer` one after the other cannot do.

    Parameters
    ----------
    layerset
        Target; its radargram must be loaded.
    seeds
        ``(trace, row)`` of every new layer.
    N, H, P, mode, polarity
        As for :class:`AddLayer`, the same for every layer.
    names
        One name per seed (default: "Layer <id>").

    Attributes
    ----------
    results
        The tracer's :class:`~alps_app.picking.tracer.TraceResult` of every layer, after the
        first ``do()``.
    """

    def __init__(
        self,
        layerset: LayerSet,
        seeds: Sequence[tuple[int, int]],
        N: int = 200,
        H: int = 20,
        P: int = 4,
        mode: str = DEFAULT_MODE,
        *,
        polarity: int = 1,
        names: Sequence[str] | None = None,
    ) -> None:
        super().__init__(layerset, "Add layers")
        self.seeds = [(int(t), int(r)) for t, r in seeds]
        if names is not None and len(names) != len(self.seeds):
            raise ALPSParameterError(f"{len(names)} names for {len(self.seeds)} seeds")
        first_id, count = layerset.new_id(), len(layerset)
        self.layers = [
            Layer(
                id=first_id + i,
                picks=np.full(layerset.n_traces, -1),
                N=N,
                H=H,
                P=P,
                mode=mode,
                polarity=polarity,
                name=names[i] if names is not None else f"Layer {first_id + i}",
                colour=DEFAULT_COLOURS[(count + i) % len(DEFAULT_COLOURS)],
                seeds=[seed],
            )
            for i, seed in enumerate(self.seeds)
        ]
        self.text = f"Add {len(self.layers)} layers"
        self.results: list[TraceResult] = []

    def do(self) -> None:
        if not self.results and self.layers:
            rg = self.layerset.require_radargram()
            first = self.layers[0]
            self.results = trace_layers(
                rg.data,
                self.seeds,
                **_trace_kwargs(first),
                polarity=first.polarity,
                prepared=self.layerset.prepared(),
            )
            for layer, result in zip(self.layers, self.results):
                _take_result(layer, result)
        for layer in self.layers:
            self.layerset.insert(layer.copy())

    def undo(self) -> None:
        for layer in reversed(self.layers):
            self.layerset.remove(layer.id)


class DeleteLayer(Command):
    """Remove a layer (undo puts it back at its place)."""

    def __init__(self, layerset: LayerSet, layer_id: int) -> None:
        layer = layerset[layer_id]
        super().__init__(layerset, f"Delete {layer.name}")
        self.layer_id = layer_id
        self._removed: tuple[Layer, int] | None = None

    def do(self) -> None:
        self._removed = self.layerset.remove(self.layer_id)

    def undo(self) -> None:
        assert self._removed is not None, "undo of a DeleteLayer that was not done"
        layer, index = self._removed
        self.layerset.insert(layer, index)


class _TraceEdit(Command):
    """A command replacing a layer's picks/confidence/flags at some traces.

    Edits that compute their new values when constructed (:class:`MovePoint`,
    :class:`SmoothLayer`) capture the layer's state then: push them right away. An edit by
    hand marks the layer :attr:`~alps_app.picking.layers.Layer.edited` (undo restores the mark).
    """

    by_hand = True
    """The edit marks the layer edited (False: it retraces the layer from its seeds)."""

    def __init__(self, layerset: LayerSet, layer_id: int, text: str) -> None:
        super().__init__(layerset, text)
        self.layer_id = layer_id
        self.traces = np.zeros(0, np.int64)
        self._old: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._new: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._was_edited = layerset[layer_id].edited

    def _remember(self, traces: np.ndarray, new: tuple[np.ndarray, ...]) -> None:
        layer = self.layerset[self.layer_id]
        self.traces = np.asarray(traces, np.int64)
        self._old = (
            layer.picks[self.traces].copy(),
            layer.confidence[self.traces].copy(),
            layer.low_confidence[self.traces].copy(),
        )
        picks, confidence, low_confidence = (np.asarray(a).copy() for a in new)
        self._new = (picks, confidence, low_confidence)

    def do(self) -> None:
        assert self._new is not None, "the edit's new values are set when it is made"
        self._was_edited = self.layerset[self.layer_id].edited
        self.layerset.write_traces(self.layer_id, self.traces, *self._new, edited=self.by_hand)

    def undo(self) -> None:
        assert self._old is not None, "the edit's old values are set when it is made"
        self.layerset.write_traces(self.layer_id, self.traces, *self._old, edited=self._was_edited)


class RetraceRegion(_TraceEdit):
    """Re-trace a layer over traces ``t0..t1`` (inclusive) from a point clicked inside.

    The seed is appended to the layer's seeds, so the layer stays reproducible.
    """

    def __init__(
        self, layerset: LayerSet, layer_id: int, region: tuple[int, int], seed: tuple[int, int]
    ) -> None:
        super().__init__(layerset, layer_id, f"Retrace {layerset[layer_id].name}")
        t0, t1 = sorted(int(t) for t in region)
        n = layerset.n_traces
        if not (0 <= t0 <= t1 < n) or not (t0 <= int(seed[0]) <= t1):
            raise ALPSParameterError(
                f"retrace region {t0}..{t1} must lie in 0..{n - 1} and contain seed {seed}"
            )
        self.region = (t0, t1)
        self.seed = (int(seed[0]), int(seed[1]))
        self._old_seeds: list[tuple[int, int]] = []
        self.result: TraceResult | None = None

    def do(self) -> None:
        layer = self.layerset[self.layer_id]
        if self._new is None:
            rg = self.layerset.require_radargram()
            self.result = retrace(
                rg.data,
                layer.picks,
                region=self.region,
                seed=self.seed,
                **_trace_kwargs(layer),
                polarity=layer.polarity,
                prepared=self.layerset.prepared(),
            )
            traces = np.arange(self.region[0], self.region[1] + 1)
            self._remember(
                traces,
                (
                    np.asarray(self.result.picks, np.int64)[traces],
                    np.asarray(self.result.confidence, float)[traces],
                    np.asarray(self.result.low_confidence, bool)[traces],
                ),
            )
        self._old_seeds = list(layer.seeds)
        self.layerset.set_attributes(self.layer_id, seeds=[*layer.seeds, self.seed])
        super().do()

    def undo(self) -> None:
        super().undo()
        self.layerset.set_attributes(self.layer_id, seeds=self._old_seeds)


class MovePoint(_TraceEdit):
    """Place one or several points of a layer by hand (a click, or a drag of several points).

    Moved points get no tracer confidence (NaN) and are not flagged. Consecutive moves of the
    same points of the same layer merge into one undo step (a drag).

    Parameters
    ----------
    traces, rows
        Traces to move and their new rows (clipped into the data).
    """

    merge_id = 1

    def __init__(
        self,
        layerset: LayerSet,
        layer_id: int,
        traces: int | Sequence[int] | np.ndarray,
        rows: int | Sequence[int] | np.ndarray,
    ) -> None:
        layer = layerset[layer_id]
        super().__init__(layerset, layer_id, f"Move points of {layer.name}")
        traces = np.atleast_1d(np.asarray(traces, np.int64))
        rows = np.broadcast_to(np.atleast_1d(np.asarray(rows, np.int64)), traces.shape)
        if traces.size == 0 or traces.min() < 0 or traces.max() >= layerset.n_traces:
            raise ALPSParameterError(f"traces to move must lie in 0..{layerset.n_traces - 1}")
        order = np.argsort(traces, kind="stable")
        traces, rows = traces[order], clip_rows(rows[order], layerset.ref.n_samples)
        if np.unique(traces).size != traces.size:
            raise ALPSParameterError("each trace may be moved only once per command")
        n = traces.size
        self._remember(traces, (rows, np.full(n, np.nan), np.zeros(n, bool)))

    def merge_with(self, other: Command) -> bool:
        if not (
            isinstance(other, MovePoint)
            and other.layerset is self.layerset
            and other.layer_id == self.layer_id
            and np.array_equal(other.traces, self.traces)
        ):
            return False
        self._new = other._new
        return True


class SmoothLayer(_TraceEdit):
    """Gaussian smoothing of a layer over ``window`` traces (ALPS' Smooth Layer)."""

    def __init__(
        self, layerset: LayerSet, layer_id: int, window: int = SMOOTH_WINDOW_TRACES
    ) -> None:
        layer = layerset[layer_id]
        super().__init__(layerset, layer_id, f"Smooth {layer.name}")
        self.window = window
        smoothed = smooth_picks(layer.picks, window)
        changed = np.flatnonzero(smoothed != layer.picks)
        self._remember(
            changed,
            (smoothed[changed], layer.confidence[changed], layer.low_confidence[changed]),
        )


class SetLayerParams(Command):
    """Change layer attributes: name, colour, visible, notes, N, H, P, mode, polarity."""

    def __init__(self, layerset: LayerSet, layer_id: int, **changes: Any) -> None:
        layer = layerset[layer_id]
        super().__init__(layerset, f"Change {', '.join(changes)} of {layer.name}")
        unknown = set(changes) - set(EDITABLE_ATTRIBUTES)
        if unknown:
            raise ALPSParameterError(f"cannot change layer attribute(s) {sorted(unknown)}")
        layer.copy(**changes)  # validates the new values
        self.layer_id = layer_id
        self.changes = changes
        self._old: dict[str, Any] = {}

    def do(self) -> None:
        self._old = self.layerset.set_attributes(self.layer_id, **self.changes)

    def undo(self) -> None:
        self.layerset.set_attributes(self.layer_id, **self._old)


TRACING_ATTRIBUTES = ("N", "H", "P", "mode", "polarity")
"""Layer attributes the tracer depends on (a change of one of them can retrace the layer)."""


class RetraceWithSettings(_TraceEdit):
    """Change a layer's tracing settings and retrace it from all its seeds: one undo step.

    The layer is traced again as it was, through its first seed and the seeds of its region
    retraces (:func:`~alps_app.picking.seeded_trace.trace_from_seeds`), so the fixes those
    made are kept, and the layer is no longer marked edited. The tracing may be done
    beforehand, on any thread, with :meth:`trace` (the GUI's worker); :meth:`do` then only
    applies it.

    Parameters
    ----------
    layerset, layer_id
        The layer.
    **changes
        New values of some of :data:`TRACING_ATTRIBUTES`.
    """

    def __init__(self, layerset: LayerSet, layer_id: int, **changes: Any) -> None:
        layer = layerset[layer_id]
        super().__init__(layerset, layer_id, f"Retrace {layer.name} with new settings")
        unknown = set(changes) - set(TRACING_ATTRIBUTES)
        if unknown:
            raise ALPSParameterError(f"{sorted(unknown)} are not tracing settings")
        if not layer.seeds:
            raise ALPSParameterError(f"{layer.name} has no seed to retrace from")
        self.by_hand = False
        self.settings = SetLayerParams(layerset, layer_id, **changes)
        self._retraced = layer.copy(**changes)
        self.result: TraceResult | None = None

    @property
    def traced(self) -> bool:
        """True once :meth:`trace` has run."""
        return self.result is not None

    def trace(self, task: Task | None = None) -> TraceResult:
        """Trace the layer with the new settings through all its seeds (once; later calls
        return the same result). Changes nothing: any thread, while the layers are not
        edited; ``task`` as for :func:`~alps_app.picking.seeded_trace.trace_from_seeds`."""
        if self.result is None:
            layer = self._retraced
            self.result = trace_from_seeds(
                self.layerset.prepared(),
                layer.seeds,
                **_trace_kwargs(layer),
                polarity=layer.polarity,
                task=task,
            )
        return self.result

    def do(self) -> None:
        if self._new is None:
            result = self.trace()
            new = (result.picks, result.confidence, result.low_confidence)
            self._remember(np.arange(self.layerset.n_traces), new)
        self.settings.do()
        super().do()

    def undo(self) -> None:
        super().undo()
        self.settings.undo()


class RetraceAllLayers(Command):
    """Retrace every ``global`` layer of the file together, through all its seeds: one undo step.

    Layers added one click at a time are each traced with the layers picked before them
    (:class:`AddLayer`): one may have jumped onto the crest of a reflector picked later. Here
    all the ``global`` layers with a seed are traced again jointly
    (:func:`~alps_app.picking.tracer.trace_layers`: steered by the stack's slope, kept in
    their depth order), each through its first seed with the seeds of its region retraces
    pinned (:func:`~alps_app.picking.seeded_trace.distinct_seeds`), with its own N, H, P
    (samples, thesis eq. 2.1) and polarity. ``alps`` layers and layers without a seed are
    left as they are. The retraced layers are no longer marked edited. The tracing may be
    done beforehand, on any thread, with :meth:`trace` (the GUI's worker); :meth:`do` then only
    applies it; undo restores every layer's picks, confidence, flags and mark exactly.

    Raises
    ------
    ALPSParameterError
        When the file has no ``global`` layer with a seed.
    """

    def __init__(self, layerset: LayerSet) -> None:
        layers = [layer for layer in layerset if layer.mode == "global" and layer.seeds]
        if not layers:
            raise ALPSParameterError("no global layer with a seed to retrace")
        super().__init__(layerset, f"Retrace {len(layers)} layers together")
        self.old = [layer.copy() for layer in layers]
        self.results: list[TraceResult] | None = None

    @property
    def traced(self) -> bool:
        """True once :meth:`trace` has run."""
        return self.results is not None

    @property
    def layer_ids(self) -> list[int]:
        """The layers retraced, in the file's order."""
        return [layer.id for layer in self.old]

    def trace(self, task: Task | None = None) -> list[TraceResult]:
        """Trace the layers together (once; later calls return the same results). Reads only
        the radargram's tracer cache and the layers as they were when the command was made:
        any thread; ``task`` as for :func:`~alps_app.picking.tracer.trace_layers`."""
        if self.results is None:
            seeds = [distinct_seeds(layer.seeds) for layer in self.old]
            self.results = trace_layers(
                self.layerset.prepared(),
                [points[0] for points in seeds],
                N=[layer.N for layer in self.old],
                H=[layer.H for layer in self.old],
                P=[layer.P for layer in self.old],
                mode="global",
                polarity=[layer.polarity for layer in self.old],
                extra_seeds=[points[1:] for points in seeds],
                task=task,
            )
        return self.results

    def do(self) -> None:
        every = np.arange(self.layerset.n_traces)
        for layer, result in zip(self.old, self.trace()):
            self.layerset.write_traces(
                layer.id,
                every,
                np.asarray(result.picks, np.int64),
                np.asarray(result.confidence, float),
                np.asarray(result.low_confidence, bool),
                edited=False,
            )

    def undo(self) -> None:
        every = np.arange(self.layerset.n_traces)
        for layer in self.old:
            self.layerset.write_traces(
                layer.id, every, layer.picks, layer.confidence, layer.low_confidence,
                edited=layer.edited,
            )  # fmt: skip


class ImportLayers(Command):
    """Add layers from elsewhere (an ALPS file, another session); ids are renumbered on clash."""

    def __init__(self, layerset: LayerSet, layers: Iterable[Layer]) -> None:
        super().__init__(layerset, "Import layers")
        self.layers: list[Layer] = []
        used = set(layerset.ids)
        for layer in layers:
            if layer.n_traces != layerset.n_traces:
                raise ALPSParameterError(
                    f"cannot import {layer.name or layer.id}: it has {layer.n_traces} traces, "
                    f"the radargram {layerset.n_traces}"
                )
            if layer.id in used:
                layer = layer.copy(id=max(used) + 1)
            used.add(layer.id)
            self.layers.append(layer.copy())
        self.text = f"Import {len(self.layers)} layer(s)"

    def do(self) -> None:
        for layer in self.layers:
            self.layerset.insert(layer.copy())

    def undo(self) -> None:
        for layer in reversed(self.layers):
            self.layerset.remove(layer.id)


class CommandStack:
    """A linear undo history of :class:`Command` objects (the model of ``QUndoStack``).

    Parameters
    ----------
    limit
        Maximum number of commands kept (0: unlimited). The oldest commands are dropped.

    Signals
    -------
    index_changed(index)
        After push, undo and redo.
    clean_changed(clean)
        When the stack enters or leaves its clean (saved) state.
    """

    index_changed = Signal(int)
    clean_changed = Signal(bool)

    def __init__(self, limit: int = 0) -> None:
        if limit < 0:
            raise ALPSParameterError(f"undo limit must be >= 0, got {limit}")
        self.limit = int(limit)
        self._commands: list[Command] = []
        self._index = 0
        self._clean_index: int | None = 0

    @property
    def index(self) -> int:
        """Number of commands currently applied."""
        return self._index

    @property
    def count(self) -> int:
        return len(self._commands)

    def command(self, i: int) -> Command:
        return self._commands[i]

    def is_clean(self) -> bool:
        return self._clean_index == self._index

    @property
    def modified(self) -> bool:
        """True when the state differs from the last :meth:`set_clean` (the last save)."""
        return not self.is_clean()

    def _changed(self, was_clean: bool) -> None:
        self.index_changed.emit(self._index)
        if was_clean != self.is_clean():
            self.clean_changed.emit(self.is_clean())

    def set_clean(self) -> None:
        """Mark the current state as saved."""
        was_clean = self.is_clean()
        self._clean_index = self._index
        if not was_clean:
            self.clean_changed.emit(True)

    def push(self, command: Command) -> None:
        """Do ``command`` and record it (merging it into the top command when possible).

        Commands after the current index (undone ones) are discarded. If ``do()`` raises,
        nothing is recorded.
        """
        was_clean = self.is_clean()
        command.do()
        del self._commands[self._index :]
        if self._clean_index is not None and self._clean_index > self._index:
            self._clean_index = None
        top = self._commands[-1] if self._commands else None
        if (
            top is not None
            and command.merge_id != -1
            and top.merge_id == command.merge_id
            and self._clean_index != self._index
            and top.merge_with(command)
        ):
            self._changed(was_clean)
            return
        self._commands.append(command)
        self._index += 1
        if self.limit and len(self._commands) > self.limit:
            drop = len(self._commands) - self.limit
            del self._commands[:drop]
            self._index -= drop
            if self._clean_index is not None:
                self._clean_index = self._clean_index - drop if self._clean_index >= drop else None
        self._changed(was_clean)

    def can_undo(self) -> bool:
        return self._index > 0

    def can_redo(self) -> bool:
        return self._index < len(self._commands)

    def undo_text(self) -> str:
        return self._commands[self._index - 1].text if self.can_undo() else ""

    def redo_text(self) -> str:
        return self._commands[self._index].text if self.can_redo() else ""

    def undo(self) -> None:
        """Undo the last applied command (no-op when there is none)."""
        if not self.can_undo():
            return
        was_clean = self.is_clean()
        self._index -= 1
        self._commands[self._index].undo()
        self._changed(was_clean)

    def redo(self) -> None:
        """Redo the next undone command (no-op when there is none)."""
        if not self.can_redo():
            return
        was_clean = self.is_clean()
        self._commands[self._index].do()
        self._index += 1
        self._changed(was_clean)

    def clear(self) -> None:
        """Forget all commands; the current state becomes clean."""
        was_clean = self.is_clean()
        self._commands.clear()
        self._index = 0
        self._clean_index = 0
        if not was_clean:
            self.clean_changed.emit(True)
