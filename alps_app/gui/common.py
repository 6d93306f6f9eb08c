"""Building blocks shared by every tab of the ALPS window.

* :class:`TaskPanel` runs long work off the GUI thread and shows its progress with a Cancel
  button, so the window never freezes.
* :func:`show_error` turns any exception (or message) into an error dialog; the app keeps running.
* :func:`export_plot_png` and :func:`export_curves_csv` save what a plot shows.
* :class:`FloatLineEdit` is a line edit for a bounded float that turns red on invalid input.
* :func:`make_plot_widget` creates a plot with the project's look (white background, labelled axes)
  and :func:`add_legend` gives it a legend that stays readable over the curves;
  :func:`colour_key` is one legend, outside the plots, for curves that share colours across plots.
"""

from __future__ import annotations

import csv
import logging
import os
import tempfile
import traceback
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pyqtgraph as pg
import pyqtgraph.exporters
from PySide6.QtCore import QObject, QRunnable, QThreadPool, Signal
from PySide6.QtGui import QDoubleValidator, QValidator
from PySide6.QtWidgets import (
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QMessageBox,
    QProgressBar,
    QPushButton,
    QWidget,
)

from alps_app.errors import ALPSError, ALPSFormatError
from alps_app.progress import Cancelled, Task
from rover_tools.errors import LogFormatError, RoverToolsError

log = logging.getLogger(__name__)


class _TaskSignals(QObject):
    progress = Signal(float, str)
    succeeded = Signal(object)
    failed = Signal(object)


class _Worker(QRunnable):
    """One call of ``fn(task)`` on a pool thread; ``task`` reports through Qt signals."""

    def __init__(self, fn: Callable[[Task], Any], keep_result_on_cancel: bool = False) -> None:
        super().__init__()
        self.fn = fn
        self.keep_result_on_cancel = keep_result_on_cancel
        self.signals = _TaskSignals()
        self.task = Task(self._progress)

    def _emit(self, signal_name: str, *args: Any) -> None:
        """Emit one of the worker's signals; a receiver already destroyed (the window was closed
        while the task ran) cancels the task instead of raising on the pool thread."""
        try:
            getattr(self.signals, signal_name).emit(*args)
        except RuntimeError:
            self.task.cancel()

    def _progress(self, fraction: float, message: str) -> None:
        self._emit("progress", fraction, message)

    def run(self) -> None:
        try:
            result = self.fn(self.task)
        except Exception as exc:  # any failure is shown to the user instead of killing the thread
            if self.task.cancelled or isinstance(exc, Cancelled):
                self._emit("failed", Cancelled("cancelled"))
            else:
                exc.__alps_traceback__ = traceback.format_exc()
                self._emit("failed", exc)
        else:
            if self.task.cancelled and not self.keep_result_on_cancel:
                self._emit("failed", Cancelled("cancelled"))
            else:
                self._emit("succeeded", result)


class TaskPanel(QWidget):
    """A progress bar, a status text and a Cancel button for work running in a worker thread.

    The panel hides itself while idle. One task runs at a time: :meth:`run` refuses a second one
    until the first has finished (``busy`` tells). The task function receives the
    :class:`alps_app.progress.Task` of the run (the one progress/cancel protocol of the core, so
    it can be handed on to any long core function): its ``progress(fraction, message)`` moves
    the bar, the Cancel button calls its ``cancel()``. The return value goes to ``on_success``
    on the GUI thread, errors to ``on_error`` (by default :func:`show_error`); a cancelled task
    (or one that raised :class:`~alps_app.progress.Cancelled`) calls neither, unless
    ``keep_result_on_cancel``: then a task that stops early and returns what it did (such as
    the files propagated so far) hands that to ``on_success``. ``on_cancel`` is called (on the
    GUI thread) when a cancelled task has ended.

    Signals
    -------
    busyChanged(bool)
        Emitted when a task starts (True) and when it ends (False).
    """

    busyChanged = Signal(bool)

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._label = QLabel(self)
        self._bar = QProgressBar(self)
        self._bar.setRange(0, 1000)
        self._bar.setTextVisible(False)
        self._bar.setMaximumWidth(220)
        self._cancel = QPushButton("Cancel", self)
        self._cancel.clicked.connect(self.cancel)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self._label)
        layout.addWidget(self._bar)
        layout.addWidget(self._cancel)
        self._task: _Worker | None = None
        self.setVisible(False)

    @property
    def busy(self) -> bool:
        """True while a task is running."""
        return self._task is not None

    def run(
        self,
        fn: Callable[[Task], Any],
        on_success: Callable[[Any], None],
        *,
        label: str = "Working",
        on_error: Callable[[BaseException], None] | None = None,
        cancellable: bool = True,
        keep_result_on_cancel: bool = False,
        on_cancel: Callable[[], None] | None = None,
    ) -> bool:
        """Start ``fn(task)`` on a worker thread; return False if already busy."""
        if self._task is not None:
            return False
        task = _Worker(fn, keep_result_on_cancel)
        task.setAutoDelete(False)
        task.signals.progress.connect(self._on_progress)
        error_handler = on_error or (lambda exc: show_error(self.window(), exc))

        def succeeded(result: Any) -> None:
            self._on_finished()
            on_success(result)

        def failed(exc: BaseException) -> None:
            self._on_finished()
            if not isinstance(exc, Cancelled):
                error_handler(exc)
            elif on_cancel is not None:
                on_cancel()

        # The panel is idle again before the handlers run, so they may start the next task.
        task.signals.succeeded.connect(succeeded)
        task.signals.failed.connect(failed)
        self._task = task
        self._label.setText(label)
        self._bar.setRange(0, 0)
        self._cancel.setEnabled(cancellable)
        self._cancel.setVisible(cancellable)
        self.setVisible(True)
        self.busyChanged.emit(True)
        QThreadPool.globalInstance().start(task)
        return True

    def cancel(self) -> None:
        """Ask the running task to stop (it checks ``task.cancelled`` between steps)."""
        if self._task is not None:
            self._task.task.cancel()
            self._label.setText("Cancelling")

    def _on_progress(self, fraction: float, message: str) -> None:
        self._bar.setRange(0, 1000)
        self._bar.setValue(int(round(1000 * min(max(fraction, 0.0), 1.0))))
        if message:
            self._label.setText(message)

    def _on_finished(self) -> None:
        self._task = None
        self.setVisible(False)
        self.busyChanged.emit(False)


def error_text(exc_or_message: BaseException | str) -> tuple[str, str]:
    """The one-paragraph message and the detail text (traceback) for an error dialog."""
    if isinstance(exc_or_message, str):
        return exc_or_message, ""
    exc = exc_or_message
    if isinstance(exc, (ALPSFormatError, LogFormatError)):
        return f"Cannot read {Path(exc.path).name}:\n{exc.reason}\n\n({exc.path})", ""
    if isinstance(exc, (ALPSError, RoverToolsError)):
        return str(exc), ""
    if isinstance(exc, OSError):
        name = f" {exc.filename}" if exc.filename else ""
        return f"File error{name}: {exc.strerror or exc}", ""
    detail = getattr(exc, "__alps_traceback__", "") or "".join(
        traceback.format_exception(type(exc), exc, exc.__traceback__)
    )
    return f"Unexpected error ({type(exc).__name__}): {exc}", detail


def show_error(
    parent: QWidget | None, exc_or_message: BaseException | str, title: str = "ALPS"
) -> None:
    """Show an error in a dialog (with the traceback under "Details" for unexpected errors).

    Errors raised on purpose by the core (:class:`~alps_app.errors.ALPSError`,
    :class:`~rover_tools.errors.RoverToolsError`) show only their message; a malformed file
    (:class:`~alps_app.errors.ALPSFormatError`, :class:`~rover_tools.errors.LogFormatError`)
    shows its name and what is wrong with it.
    """
    text, detail = error_text(exc_or_message)
    log.error("%s%s", text, f"\n{detail}" if detail else "")
    if detail:
        box = QMessageBox(QMessageBox.Icon.Critical, title, text, QMessageBox.StandardButton.Ok)
        box.setParent(parent, box.windowFlags())
        box.setDetailedText(detail)
        box.exec()
    else:
        QMessageBox.critical(parent, title, text)


def _plot_item(target: Any) -> Any:
    """The graphics item to export for a PlotWidget, GraphicsLayoutWidget, PlotItem or scene."""
    if isinstance(target, pg.PlotWidget):
        return target.getPlotItem()
    if isinstance(target, pg.GraphicsView):
        return target.scene()
    return target


def export_plot_png(plot_item_or_widget: Any, path: str | os.PathLike[str], width: int = 0) -> Path:
    """Save what a pyqtgraph plot shows as a PNG image.

    Parameters
    ----------
    plot_item_or_widget
        A ``PlotWidget``, ``GraphicsLayoutWidget``, ``PlotItem`` or graphics scene.
    path
        Output file (``.png``).
    width
        Image width in pixels; 0 keeps the on-screen size.

    Returns
    -------
    Path
        The written file.
    """
    exporter = pyqtgraph.exporters.ImageExporter(_plot_item(plot_item_or_widget))
    if width > 0:
        exporter.parameters()["width"] = int(width)
    out = Path(path)
    exporter.export(str(out))
    return out


def _curve_points(
    curves: Mapping[str, Any] | Iterable[Any],
) -> list[tuple[str, np.ndarray, np.ndarray]]:
    if isinstance(curves, Mapping):
        items = [(str(name), *xy) for name, xy in curves.items()]
    else:
        items = [(c.name() or f"curve{i}", *c.getData()) for i, c in enumerate(curves)]
    out = []
    for name, x, y in items:
        x = np.asarray([] if x is None else x, dtype=float)
        y = np.asarray([] if y is None else y, dtype=float)
        if x.shape != y.shape:
            raise ValueError(f"curve {name!r}: x has shape {x.shape} but y has {y.shape}")
        out.append((name, x, y))
    return out


def export_curves_csv(
    curves: Mapping[str, tuple[np.ndarray, np.ndarray]] | Iterable[pg.PlotDataItem],
    path: str | os.PathLike[str],
    x_label: str = "x",
    y_label: str = "y",
) -> Path:
    """Write plotted curves to a long-format CSV with columns ``curve,<x_label>,<y_label>``.

    Parameters
    ----------
    curves
        ``{name: (x, y)}`` or an iterable of ``PlotDataItem`` (named by ``item.name()``).
    path
        Output file; written atomically (temporary file, then rename).
    x_label, y_label
        Column headers, preferably with units (``"slip"``, ``"drawbar_pull_N"``).

    Returns
    -------
    Path
        The written file.
    """
    rows = _curve_points(curves)
    out = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", dir=out.parent or ".")
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(["curve", x_label, y_label])
            for name, x, y in rows:
                writer.writerows((name, repr(float(a)), repr(float(b))) for a, b in zip(x, y))
        os.replace(tmp, out)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return out


class FloatLineEdit(QLineEdit):
    """A line edit for a float in ``[minimum, maximum]`` that turns red while the text is invalid.

    Signals
    -------
    valueChanged(float)
        Emitted with the new value whenever the text becomes a valid number in range.
    """

    valueChanged = Signal(float)

    _INVALID_STYLE = "QLineEdit { background: #ffd6d6; }"

    def __init__(
        self,
        value: float = 0.0,
        minimum: float = -np.inf,
        maximum: float = np.inf,
        decimals: int = 6,
        parent: QWidget | None = None,
    ) -> None:
        super().__init__(parent)
        validator = QDoubleValidator(float(minimum), float(maximum), decimals, self)
        validator.setNotation(QDoubleValidator.Notation.ScientificNotation)
        validator.setLocale(self.locale().c())
        self.setValidator(validator)
        self._minimum, self._maximum = float(minimum), float(maximum)
        self._decimals = decimals
        self.textChanged.connect(self._on_text)
        self.setValue(value)

    def is_valid(self) -> bool:
        """True when the text is a number within the bounds."""
        state, _, _ = self.validator().validate(self.text(), 0)
        return state == QValidator.State.Acceptable and self._parse() is not None

    def value(self) -> float | None:
        """The current value, or None while the text is invalid."""
        return self._parse() if self.is_valid() else None

    def setValue(self, value: float) -> None:
        """Set the text to ``value`` (repr formatting, so it round-trips exactly; an integer
        without decimals when the edit takes none)."""
        self.setText(str(round(value)) if self._decimals == 0 else repr(float(value)))

    def _parse(self) -> float | None:
        try:
            v = float(self.text())
        except ValueError:
            return None
        return v if self._minimum <= v <= self._maximum else None

    def _on_text(self, _text: str) -> None:
        valid = self.is_valid()
        self.setStyleSheet("" if valid else self._INVALID_STYLE)
        if valid:
            self.valueChanged.emit(self._parse())


def make_plot_widget(
    title: str = "",
    x_label: str = "",
    x_unit: str = "",
    y_label: str = "",
    y_unit: str = "",
    parent: QWidget | None = None,
) -> pg.PlotWidget:
    """A ``PlotWidget`` with a white background, black axes, a grid and labelled axes."""
    plot = pg.PlotWidget(parent=parent, background="w")
    item = plot.getPlotItem()
    if title:
        item.setTitle(title, color="k")
    for side, label, unit in (("bottom", x_label, x_unit), ("left", y_label, y_unit)):
        axis = item.getAxis(side)
        axis.setPen("k")
        axis.setTextPen("k")
        if label:
            item.setLabel(side, label, units=unit or None, color="k")
    item.showGrid(x=True, y=True, alpha=0.2)
    return plot


def add_legend(
    plot: pg.PlotWidget | pg.PlotItem,
    columns: int = 1,
    offset: tuple[float, float] = (-10, 10),
) -> pg.LegendItem:
    """A legend with black text on a translucent white box, so it stays readable over curves.

    Parameters
    ----------
    plot
        The plot to add the legend to; curves plotted afterwards with a ``name`` are listed.
    columns
        Number of columns of entries (a single row for the four wheels takes ``columns=4``).
    offset
        Position in pixels from the plot's top-left (positive) or bottom-right (negative) corner.
    """
    item = plot.getPlotItem() if isinstance(plot, pg.PlotWidget) else plot
    return item.addLegend(
        offset=offset,
        colCount=columns,
        labelTextColor="k",
        brush=pg.mkBrush(255, 255, 255, 210),
        pen=pg.mkPen("#b0b0b0"),
    )


def colour_key(
    entries: Iterable[tuple[str, str]], title: str = "", parent: QWidget | None = None
) -> QLabel:
    """A one-line colour key: a coloured line and the name of each ``(name, colour)`` entry.

    Used instead of one legend per plot when several plots draw the same curves (one per wheel)
    in the same colours, so no legend box hides data.
    """
    parts = [f"<b>{title}</b>"] if title else []
    parts += [
        f'<span style="color:{colour}; font-weight:bold">&#9473;&#9473;</span>&nbsp;{name}'
        for name, colour in entries
    ]
    return QLabel("&nbsp;&nbsp;&nbsp;".join(parts), parent)
