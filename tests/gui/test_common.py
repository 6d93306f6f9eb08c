"""Tests of the shared GUI helpers: worker panel, error dialog, exports, tab loading."""

from __future__ import annotations

import csv
import sys
import threading
import types

import numpy as np
import pytest
from PySide6.QtGui import QImage
from PySide6.QtWidgets import QLabel, QMessageBox

from alps_app.errors import ALPSFormatError
from alps_app.gui import common, tabs
from alps_app.gui.common import (
    FloatLineEdit,
    TaskPanel,
    add_legend,
    colour_key,
    export_curves_csv,
    export_plot_png,
    make_plot_widget,
    show_error,
)
from rover_tools.errors import LogFormatError, ParameterError


def test_task_runs_off_the_gui_thread_and_reports_progress(qtbot):
    panel = TaskPanel()
    qtbot.addWidget(panel)
    seen = {}

    def work(task):
        seen["thread"] = threading.current_thread()
        for i in range(5):
            task.progress(i / 4, f"step {i}")
        return 42

    with qtbot.waitSignal(panel.busyChanged, timeout=5000, check_params_cb=lambda b: not b):
        assert panel.run(work, lambda r: seen.setdefault("result", r))
    qtbot.waitUntil(lambda: "result" in seen)
    assert seen["result"] == 42
    assert seen["thread"] is not threading.main_thread()
    assert not panel.busy and not panel.isVisible()


def test_task_cancel_stops_work_and_skips_success(qtbot):
    panel = TaskPanel()
    qtbot.addWidget(panel)
    started = threading.Event()
    results, errors = [], []

    def work(task):
        started.set()
        while not task.cancelled:
            threading.Event().wait(0.005)
        return "finished anyway"

    panel.run(work, results.append, on_error=errors.append)
    assert panel.busy
    assert not panel.run(work, results.append), "a second task must be refused while busy"
    started.wait(5)
    panel.cancel()
    qtbot.waitUntil(lambda: not panel.busy, timeout=5000)
    assert results == [] and errors == []


def test_task_error_goes_to_handler(qtbot):
    panel = TaskPanel()
    qtbot.addWidget(panel)
    errors = []

    def work(task):
        raise ALPSFormatError("x.DZT", "truncated")

    panel.run(work, lambda r: None, on_error=errors.append)
    qtbot.waitUntil(lambda: not panel.busy, timeout=5000)
    assert len(errors) == 1 and isinstance(errors[0], ALPSFormatError)


def test_show_error_names_file_and_reason(qtbot, monkeypatch):
    shown = []
    monkeypatch.setattr(QMessageBox, "critical", lambda parent, title, text: shown.append(text))
    show_error(None, ALPSFormatError("/data/line7.DZT", "header is 12 bytes, expected 1024"))
    assert len(shown) == 1
    assert "line7.DZT" in shown[0] and "header is 12 bytes" in shown[0]


def test_rover_tools_errors_are_clean_messages(qtbot, monkeypatch):
    shown = []
    monkeypatch.setattr(QMessageBox, "critical", lambda parent, title, text: shown.append(text))
    show_error(None, LogFormatError("/logs/run3.csv", "missing column 'v_x'"))
    show_error(None, ParameterError("wheel width must be positive, got -0.1 m"))
    assert len(shown) == 2
    assert "run3.csv" in shown[0] and "missing column 'v_x'" in shown[0]
    assert shown[1] == "wheel width must be positive, got -0.1 m"
    for exc in (LogFormatError("a.h5", "truncated"), ParameterError("k < 0")):
        text, detail = common.error_text(exc)
        assert detail == "" and "Unexpected" not in text


def test_unexpected_error_text_has_traceback_detail():
    try:
        np.zeros(3)[5]
    except IndexError as exc:
        text, detail = common.error_text(exc)
    assert "IndexError" in text and "Traceback" in detail


def test_export_curves_csv_round_trips(tmp_path):
    x = np.linspace(0, 1, 7)
    curves = {"a": (x, x**2), "b": (x[:3], -x[:3])}
    out = export_curves_csv(curves, tmp_path / "c.csv", x_label="slip", y_label="pull_N")
    with out.open() as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["curve", "slip", "pull_N"]
    for name, (cx, cy) in curves.items():
        got = [(float(r["slip"]), float(r["pull_N"])) for r in rows if r["curve"] == name]
        assert got == list(zip(cx.tolist(), cy.tolist()))


def test_export_curves_csv_from_plot_items(qtbot, tmp_path):
    plot = make_plot_widget("t", "x", "m", "y", "N")
    qtbot.addWidget(plot)
    plot.plot([0.0, 1.0, 2.0], [3.0, 4.0, 5.0], name="line")
    items = plot.getPlotItem().listDataItems()
    out = export_curves_csv(items, tmp_path / "p.csv")
    with out.open() as fh:
        rows = list(csv.reader(fh))
    assert rows[1:] == [["line", "0.0", "3.0"], ["line", "1.0", "4.0"], ["line", "2.0", "5.0"]]


def test_export_plot_png_writes_an_image_of_requested_width(qtbot, tmp_path):
    plot = make_plot_widget("t", "x", "", "y", "")
    qtbot.addWidget(plot)
    plot.resize(400, 300)
    plot.plot(np.arange(10.0), np.arange(10.0) ** 2)
    out = export_plot_png(plot, tmp_path / "p.png", width=321)
    image = QImage(str(out))
    assert not image.isNull() and image.width() == 321


def test_float_line_edit_validates(qtbot):
    edit = FloatLineEdit(1.5, minimum=0.0, maximum=10.0)
    qtbot.addWidget(edit)
    assert edit.value() == 1.5 and edit.is_valid()
    with qtbot.waitSignal(edit.valueChanged) as blocker:
        edit.setText("2.25")
    assert blocker.args == [2.25]
    edit.setText("12")
    assert edit.value() is None and "background" in edit.styleSheet()
    edit.setText("abc")
    assert edit.value() is None
    edit.setText("3e-1")
    assert edit.value() == pytest.approx(0.3) and edit.styleSheet() == ""


def test_missing_or_broken_tab_is_skipped(qtbot, monkeypatch):
    good = types.ModuleType("alps_app.gui.tabs._good")
    good.TITLE = "Good"
    good.create_tab = lambda parent=None: QLabel("ok", parent)
    broken = types.ModuleType("alps_app.gui.tabs._broken")
    broken.TITLE = "Broken"

    def fail(parent=None):
        raise RuntimeError("boom")

    broken.create_tab = fail
    monkeypatch.setitem(sys.modules, good.__name__, good)
    monkeypatch.setitem(sys.modules, broken.__name__, broken)
    loaded = tabs.load_tabs(None, ("_absent", "_broken", "_good"))
    assert [(t.name, t.title) for t in loaded] == [("_good", "Good")]
    qtbot.addWidget(loaded[0].widget)


def test_colour_key_and_legend_name_each_curve(qtbot):
    key = colour_key([("fl", "#1f77b4"), ("rr", "#d62728")], "Wheels:")
    qtbot.addWidget(key)
    text = key.text()
    assert text.index("Wheels:") < text.index("#1f77b4") < text.index("fl") < text.index("#d62728")
    plot = make_plot_widget("t", "x", "", "y", "")
    qtbot.addWidget(plot)
    legend = add_legend(plot, columns=2)
    plot.plot([0.0, 1.0], [1.0, 2.0], name="front")
    assert [label.text for _, label in legend.items] == ["front"]
