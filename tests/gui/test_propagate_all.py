"""Propagate All: every following radargram of the folder, opened or not, in a worker with a
progress bar and Cancel; the window keeps working; the files done keep their layers."""

from __future__ import annotations

import shutil
import threading

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from alps_app.io import read_radargram
from alps_app.picking.propagation import propagate_layerset
from alps_app.picking.session import load_session
from alps_app.picking.transect import session_path
from tests.gui.gui_driver import LAYER, open_first, seed_by_click, tab_of, truth_rows

LEFT = Qt.MouseButton.LeftButton


def test_propagate_all_over_unopened_files_with_progress_and_cancel(
    qtbot, make_window, transect, answers
):
    folder = transect[0].parent
    for src, dst in ((1, 4), (2, 5)):  # a longer folder: two more radargrams
        for suffix in (".DZT", ".DZG"):
            shutil.copy(transect[src].with_suffix(suffix), folder / f"transect_00{dst}{suffix}")
    files = sorted(folder.glob("transect_*.DZT"))
    tab = tab_of(make_window())
    open_first(qtbot, tab, files[:1])
    layer, _ = seed_by_click(qtbot, tab, files)
    first = tab.current_layerset()
    said = []
    tab.statusMessage.connect(said.append)
    # the real reader, held at the fourth file until the test has pressed Cancel
    gate, reader = threading.Event(), tab.transect.reader

    def held(path):
        if path.name == "transect_004.DZT":
            assert gate.wait(60)
        return reader(path)

    tab.transect.reader = held
    QTest.mouseClick(tab.btn["propagate_all"], LEFT)
    assert tab.task_panel.busy and tab.task_panel.isVisible()
    assert not tab.typed_seed.button.isEnabled(), "no edit while the worker reads the layers"
    assert not tab.table.isEnabled()
    assert [f.path for f in tab.files] == files, "the folder's later files joined the transect"
    qtbot.waitUntil(lambda: tab.task_panel._bar.value() == 500, timeout=60_000)  # 2 of 4
    assert "Propagated 2 of 4 files" in tab.task_panel._label.text()
    assert session_path(files[2]).is_file() and not session_path(files[3]).exists()

    # the window keeps working while the worker runs: Home fits the zoomed view again
    full = tab.view.getPlotItem().viewRange()
    tab.view.getPlotItem().setRange(xRange=(100, 200), yRange=(100, 200), padding=0)
    tab.view.setFocus()
    QTest.keyClick(tab.view, Qt.Key.Key_Home)
    np.testing.assert_allclose(tab.view.getPlotItem().viewRange(), full)

    QTest.mouseClick(tab.task_panel._cancel, LEFT)
    assert tab.task_panel._label.text() == "Cancelling"
    gate.set()
    tab.wait_idle()
    assert not tab.task_panel.busy and not tab.task_panel.isVisible()
    # the file being read when Cancel was pressed is finished; the next one is not started
    assert [session_path(f).is_file() for f in files[1:]] == [True, True, True, False]
    assert "3 of 4" in said[-1] and "cancelled" in said[-1]
    assert [f.loaded for f in tab.files] == [True, False, False, False, False]
    assert tab.current == 0 and tab.current_layerset() is first

    expected = propagate_layerset(first, read_radargram(files[1]))
    written = load_session(session_path(files[1]))
    np.testing.assert_array_equal(written[layer.id].picks, expected[layer.id].picks)
    on_truth = np.abs(written[layer.id].picks - truth_rows(files[1], LAYER)) <= 3
    assert np.mean(on_truth) >= 0.75

    tab.transect.reader = reader
    tab.next_file()  # the propagated file opens with its session's layers
    tab.wait_idle()
    assert tab.current == 1 and tab.state.session_path == session_path(files[1])
    assert tab.current_layerset().snapshot() == written.snapshot()
    assert not tab.state.modified and tab.state.stack.count == 0


def test_propagate_all_through_opened_and_unopened_files(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    a, _ = seed_by_click(qtbot, tab, transect)
    tab.next_file()
    tab.wait_idle()
    second = tab.state
    assert tab.current == 1 and set(second.layerset.ids) == {a.id}
    QTest.mouseClick(tab.btn["prev"], LEFT)
    assert tab.current == 0
    b, _ = seed_by_click(qtbot, tab, transect, layer=2)
    steps = second.stack.count

    tab.act_propagate_all.trigger()
    tab.wait_idle()
    assert tab.current == 0, "the current file stays displayed"
    assert set(second.layerset.ids) == {a.id, b.id} and second.modified
    assert second.stack.count == steps + 1, "the opened file got its layers as one undo step"
    assert not tab.files[2].loaded
    written = load_session(session_path(transect[2]))
    continued = propagate_layerset(second.layerset, read_radargram(transect[2]))
    assert set(written.ids) == {a.id, b.id}
    for i in (a.id, b.id):
        np.testing.assert_array_equal(written[i].picks, continued[i].picks)
    second.stack.undo()
    assert set(second.layerset.ids) == {a.id}


def test_propagate_all_reports_an_unreadable_file_and_goes_on(
    qtbot, make_window, transect, answers
):
    broken = transect[0].with_name("transect_002a.DZT")  # sorts between files 2 and 3
    broken.write_bytes(b"\xff" * 4096)
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect[:1])
    layer, _ = seed_by_click(qtbot, tab, transect)
    first = tab.current_layerset()
    said = []
    tab.statusMessage.connect(said.append)

    QTest.mouseClick(tab.btn["propagate_all"], LEFT)
    tab.wait_idle()
    assert answers["errors"] == [], "no error dialog: the run went on"
    assert answers["asked"].count("inform") == 1, "the skipped file is reported at the end"
    assert "skipped 1 unreadable file(s): transect_002a.DZT (" in said[-1]
    assert "Layers propagated through 2 of 3 file(s)" in said[-1]
    assert [session_path(f).is_file() for f in transect[1:]] == [True, True]
    assert not session_path(broken).exists()
    second = propagate_layerset(first, read_radargram(transect[1]))
    third = propagate_layerset(second, read_radargram(transect[2]))
    written = load_session(session_path(transect[2]))
    np.testing.assert_array_equal(written[layer.id].picks, third[layer.id].picks)
