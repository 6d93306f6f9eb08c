"""New layers seeded by a click, or at a typed depth or time, traced off the GUI thread.

A click in Add Layer mode (and the seed row under the layer table) makes an
:class:`~alps_app.picking.commands.AddLayer`. Tracing it takes 0.1-4 s on a large file, more
with many layers (the new layer is traced with them as its stack, then the layers next to it
are retraced with it): too long for the GUI thread.
:class:`NewLayerQueue`

* traces the layer of a small file at once (at most :data:`SYNC_CELLS` samples x traces:
  7-22 ms with the layers it retraces and the stack review, measured on 1024 x 24 and
  512 x 48 synthetics with 10 layers; up to 47 ms on 1024 x 48, 126 ms on 1024 x 97);
* otherwise marks the seed as pending in the view (a hollow orange circle) and traces the
  command (:meth:`~alps_app.picking.commands.AddLayer.trace`) in the tab's
  :class:`~alps_app.gui.common.TaskPanel` worker, with Cancel: the click handler returns at once;
* pushes the traced command when the worker ends: one undoable step on the file's stack;
* queues a seed given while a layer is being traced; each queued command is made when its turn
  comes, so it is traced with the layers that landed before it;
* Cancel drops the running and the queued layers; an error is shown and the next queued layer
  is traced.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Any, Protocol

from PySide6.QtCore import QDeadlineTimer, QEventLoop
from PySide6.QtWidgets import QWidget

from alps_app.errors import ALPSError
from alps_app.gui.common import TaskPanel, show_error
from alps_app.gui.radargram_view import RadargramView
from alps_app.picking.commands import AddLayer
from alps_app.picking.layers import LayerSet

SYNC_CELLS = 25_000
"""Largest file (samples x traces) whose new layers are traced on the GUI thread."""

MakeLayer = Callable[[], AddLayer]
Describe = Callable[[AddLayer], str]


class LayerHost(Protocol):
    """What :class:`NewLayerQueue` needs of the picking tab."""

    task_panel: TaskPanel
    view: RadargramView

    def current_layerset(self) -> LayerSet | None: ...

    def push(self, command: Any) -> bool: ...

    def say(self, message: str) -> None: ...

    def widget(self) -> QWidget: ...


@dataclass
class _Seed:
    layerset: LayerSet
    point: tuple[float, float]
    make: MakeLayer
    describe: Describe


class NewLayerQueue:
    """The new layers of the picking tab, traced one after the other in a worker."""

    def __init__(self, host: LayerHost) -> None:
        self.host = host
        self._queue: deque[_Seed] = deque()
        self._running: _Seed | None = None

    @property
    def busy(self) -> bool:
        """True while a new layer is traced or waits to be."""
        return self._running is not None or bool(self._queue)

    @property
    def pending(self) -> int:
        """Number of new layers traced or waiting."""
        return len(self._queue) + (self._running is not None)

    def submit(
        self, layerset: LayerSet, point: tuple[float, float], make: MakeLayer, describe: Describe
    ) -> bool:
        """Add the layer ``make()`` makes, seeded at ``point`` (view coordinates); ``describe``
        words the outcome. False when it was refused (another task runs, or, traced at once,
        it failed with an error shown)."""
        if self._running is None and self.host.task_panel.busy:
            self.host.say(
                "Wait for the running task to finish (or cancel it) before adding a layer."
            )
            return False
        seed = _Seed(layerset, point, make, describe)
        if not self.busy and layerset.n_traces * layerset.ref.n_samples <= SYNC_CELLS:
            command = self._make(seed)
            return command is not None and self._land(seed, command)
        self._queue.append(seed)
        if self._running is None:
            self._next()
        else:
            self.host.say(f"{self.pending - 1} more new layer(s) queued.")
        self._show()
        return True

    def finish(self, timeout_s: float = 120.0) -> None:
        """Process events until every new layer has landed (or ``timeout_s`` passed)."""
        deadline = QDeadlineTimer(int(timeout_s * 1000))
        loop = QEventLoop()
        while self.busy and not deadline.hasExpired():
            loop.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 50)

    def _make(self, seed: _Seed) -> AddLayer | None:
        try:
            return seed.make()
        except ALPSError as exc:
            show_error(self.host.widget(), exc)
            return None

    def _land(self, seed: _Seed, command: AddLayer) -> bool:
        if self.host.current_layerset() is not seed.layerset:
            self.host.say(f"{command.layer.name} not added: its file is no longer shown.")
            return False
        if not self.host.push(command):
            return False
        self.host.say(seed.describe(command))
        return True

    def _next(self) -> None:
        """Start tracing the next queued layer, if any."""
        self._running = None
        while self._queue:
            seed = self._queue.popleft()
            command = self._make(seed)
            if command is None:
                continue
            self._running = seed
            started = self.host.task_panel.run(
                command.trace,
                partial(self._traced, seed, command),
                label=f"Tracing {command.layer.name}",
                on_error=self._failed,
                on_cancel=self._cancelled,
            )
            if started:
                break
            self._running = None
        self._show()

    def _traced(self, seed: _Seed, command: AddLayer, _result: object) -> None:
        self._running = None
        self._land(seed, command)
        self._next()

    def _failed(self, exc: BaseException) -> None:
        self._running = None
        show_error(self.host.widget(), exc)
        self._next()

    def _cancelled(self) -> None:
        dropped = self.pending
        self._running = None
        self._queue.clear()
        self._show()
        self.host.say(f"Cancelled: {dropped} new layer(s) not traced.")

    def _show(self) -> None:
        seeds = ([self._running] if self._running is not None else []) + list(self._queue)
        self.host.view.set_pending([seed.point for seed in seeds])
