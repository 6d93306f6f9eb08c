"""The Crossovers panel of the picking tab: where the current file crosses the other opened files
and the sessions saved in its folder, marked on the radargram and the map, with the misfit of
every layer there and "Seed from crossover" to carry a layer of the crossing file into this one.

A thin view: the crossings are found by :func:`alps_app.picking.transect_crossovers.
current_crossings` (again when another file is shown, loaded or saved, or the distance changes;
about 0.7 s for two 20,000-trace files, ``benchmarks/bench_depth.py``),
the table rows are :meth:`~alps_app.picking.crossovers.FileCrossing.rows` (again after every
edit and change of depth model), and the seed is the core command
:func:`~alps_app.picking.crossovers.seed_from_crossover`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import (
    QAbstractItemView,
    QDoubleSpinBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from alps_app.errors import ALPSError
from alps_app.picking.crossovers import (
    DEFAULT_MAX_DISTANCE_M,
    CrossoverRow,
    FileCrossing,
    seed_from_crossover,
)
from alps_app.picking.transect_crossovers import SavedSessions, current_crossings

if TYPE_CHECKING:
    from alps_app.gui.tabs.picking import PickingTab

COLUMNS = ("File", "Layer", "trace a", "trace b", "depth a", "depth b", "misfit")
"""Table columns: the crossing file, the layer name, the trace of this file (a) and of the
crossing file (b) at the crossing, each file's depth there (m) and ``depth_a - depth_b`` (m)."""

MARKER_PEN = pg.mkPen((255, 0, 200), width=1.5, style=Qt.PenStyle.DashLine)


def _cell(value: float) -> str:
    return f"{value:.2f}" if np.isfinite(value) else ""


class CrossoverPanel(QWidget):
    """Table of the crossings of the current file, with its markers on the view and the map."""

    def __init__(self, tab: PickingTab) -> None:
        super().__init__(tab)
        self.tab = tab
        self.sessions = SavedSessions()
        self.crossings: list[FileCrossing] = []
        self.rows: list[tuple[FileCrossing, CrossoverRow]] = []
        self._lines: list[pg.InfiniteLine] = []
        self._stars = pg.ScatterPlotItem(symbol="star", size=14, pen="k")
        self._stars.setZValue(16)
        tab.view.addItem(self._stars)
        self._star_key: list[Any] = []
        self._bound: Any = None
        self.spin_distance = QDoubleSpinBox(self)
        self.spin_distance.setRange(0.1, 10_000.0)
        self.spin_distance.setDecimals(1)
        self.spin_distance.setValue(DEFAULT_MAX_DISTANCE_M)
        self.spin_distance.setSuffix(" m")
        self.spin_distance.setToolTip("Tracks closer than this cross")
        self.button_seed = QPushButton("Seed from crossover", self)
        self.button_seed.setToolTip(
            "Add the selected layer of the crossing file to this file, seeded at the crossing "
            "at the depth it has there (snapped to the reflector within its peak window P)"
        )
        self.note = QLabel(self)
        self.note.setWordWrap(True)
        self.table = QTableWidget(0, len(COLUMNS), self)
        self.table.setHorizontalHeaderLabels(COLUMNS)
        self.table.verticalHeader().setVisible(False)
        for j, tip in ((4, "m below the surface, this file"), (5, "m, the crossing file")):
            self.table.horizontalHeaderItem(j).setToolTip(tip)
        self.table.horizontalHeaderItem(6).setToolTip("depth a - depth b (m)")
        self.table.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.table.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.table.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        top = QHBoxLayout()
        top.addWidget(QLabel("Crossovers within", self))
        top.addWidget(self.spin_distance)
        top.addStretch(1)
        top.addWidget(self.button_seed)
        box = QVBoxLayout(self)
        box.setContentsMargins(0, 0, 0, 0)
        box.addLayout(top)
        box.addWidget(self.table, 1)
        box.addWidget(self.note)
        self._due = QTimer(self)
        self._due.setSingleShot(True)
        self._due.setInterval(0)
        self._due.timeout.connect(self.refresh)
        self.spin_distance.valueChanged.connect(self.schedule_refresh)
        self.button_seed.clicked.connect(self.seed_selected)
        self.table.itemSelectionChanged.connect(self._update_enabled)
        transect = tab.transect
        transect.current_changed.connect(self.schedule_refresh)
        transect.file_loaded.connect(self.schedule_refresh)
        transect.file_state_changed.connect(self.schedule_refresh)
        transect.depth_model_changed.connect(self.update_rows)
        self._update_enabled()

    # --- finding ------------------------------------------------------------------------------
    def schedule_refresh(self, *_args: Any) -> None:
        """Find the crossings again once the events of this turn are handled (files loaded
        together, e.g. by Propagate All, are compared once)."""
        self._due.start()

    def refresh(self, *_args: Any) -> None:
        """Find the crossings of the current file again and show them."""
        try:
            self.crossings, notes = current_crossings(
                self.tab.transect, self.spin_distance.value(), self.sessions
            )
        except ALPSError as exc:
            self.crossings, notes = [], [str(exc)]
        self.note.setText("\n".join(notes))
        self._bind_stack()
        self._draw_crossings()
        self.update_rows()

    def _bind_stack(self) -> None:
        """Redraw the rows after every edit (and undo) of the current file."""
        state = self.tab.state
        stack = None if state is None else state.stack
        if stack is self._bound:
            return
        if self._bound is not None:
            self._bound.index_changed.disconnect(self.update_rows)
        self._bound = stack
        if stack is not None:
            stack.index_changed.connect(self.update_rows)

    def update_rows(self, *_args: Any) -> None:
        """Table rows and stars from the crossings and the layers as they are now (after every
        edit: the table is filled with its updates off and sized once)."""
        state = self.tab.state
        self.rows = []
        if state is not None and state.loaded:
            for crossing in self.crossings:
                self.rows += [(crossing, r) for r in crossing.rows(state.layers, state.path.name)]
        self.table.setUpdatesEnabled(False)
        self.table.setRowCount(len(self.rows))
        for i, (_crossing, r) in enumerate(self.rows):
            values = (r.file_b, r.name, str(r.trace_a), str(r.trace_b), _cell(r.depth_a_m))
            values += (_cell(r.depth_b_m), _cell(r.misfit_m))
            for j, text in enumerate(values):
                self.table.setItem(i, j, QTableWidgetItem(text))
        self.table.resizeColumnsToContents()
        self.table.setUpdatesEnabled(True)
        spots = [] if state is None or not state.loaded else self._other_depth_spots(state.layers)
        key = [(spot["pos"], spot["data"]) for spot in spots]
        if key != self._star_key:  # an edit of this file's picks moves no star: no redraw
            self._star_key = key
            self._stars.setData(spots=spots)
        self._update_enabled()

    # --- markers ------------------------------------------------------------------------------
    def _draw_crossings(self) -> None:
        """A dashed line at each crossing on the radargram, a mark on the map (and the tracks
        of crossing files that are not opened)."""
        view = self.tab.view
        for item in self._lines:
            view.removeItem(item)
        self._lines = []
        state = self.tab.state
        if state is None or not state.loaded:
            self.tab.map.set_crossings([], [])
            return
        offset = self.tab.current_offset()
        for crossing in self.crossings:
            line = pg.InfiniteLine(
                crossing.crossing.trace_a + offset,
                angle=90,
                pen=MARKER_PEN,
                label=f"× {crossing.other}",
                labelOpts={"position": 0.04, "color": (255, 0, 200), "movable": False},
            )
            line.setZValue(15)
            view.addItem(line)
            self._lines.append(line)
        lat = [c.crossing.lat for c in self.crossings]
        lon = [c.crossing.lon for c in self.crossings]
        opened = {id(f.layerset) for f in self.tab.transect.files if f.loaded}
        others = {id(c.layerset): c.layerset.ref for c in self.crossings}
        tracks = [(r.latitudes(), r.longitudes()) for k, r in others.items() if k not in opened]
        self.tab.map.set_crossings(lat, lon, tracks)

    def _other_depth_spots(self, layerset) -> list[dict[str, Any]]:
        """A star where each crossing file's layer lies in this file (at its depth there): the
        depth of every row of the crossing trace once (the depth model is monotone), inverted
        by interpolation for each layer."""
        offset = self.tab.current_offset()
        n = layerset.ref.n_samples or layerset.require_radargram().n_samples
        rows = np.arange(n, dtype=float)
        depth_of: dict[int, np.ndarray] = {}
        spots = []
        for crossing, r in self.rows:
            if not np.isfinite(r.depth_b_m):
                continue
            if r.trace_a not in depth_of:
                depth_of[r.trace_a] = layerset.depth_m(rows, np.full(n, r.trace_a))
            depth = depth_of[r.trace_a]
            if not depth[0] <= r.depth_b_m <= depth[-1]:
                continue
            row = float(np.interp(r.depth_b_m, depth, rows))
            colour = next(l.colour for l in crossing.layerset if l.name == r.name)
            brush = tuple(int(round(255 * c)) for c in colour)
            spots.append({"pos": (r.trace_a + offset, row), "brush": brush, "data": r.name})
        return spots

    # --- seeding ------------------------------------------------------------------------------
    def selected(self) -> tuple[FileCrossing, CrossoverRow] | None:
        """The crossing and layer of the selected table row, or None."""
        rows = self.table.selectionModel().selectedRows()
        return self.rows[rows[0].row()] if rows else None

    def _update_enabled(self) -> None:
        chosen = self.selected()
        self.button_seed.setEnabled(
            chosen is not None and np.isfinite(chosen[1].depth_b_m) and not self.tab.task_panel.busy
        )

    def seed_selected(self) -> bool:
        """Seed from crossover: add the selected row's layer of the crossing file to this one,
        seeded at the crossing, as one undoable step; False when nothing was added."""
        chosen, state = self.selected(), self.tab.state
        if chosen is None or state is None:
            return False
        crossing, row = chosen
        if any(l.name == row.name for l in state.layers):
            self.tab.say(f"{state.path.name} already has a layer {row.name!r}")
            return False
        try:
            command = seed_from_crossover(state.layers, crossing, row.name)
        except ALPSError as exc:
            self.tab.say(str(exc))
            return False
        if not self.tab.push(command):
            return False
        self.tab.say(
            f"Seeded {row.name} from {crossing.other} at trace {command.seed[0]}, "
            f"sample {command.seed[1]} ({row.depth_b_m:.2f} m there)"
        )
        return True
