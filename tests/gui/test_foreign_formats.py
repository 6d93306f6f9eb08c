"""The desktop app on radar files of other systems: Load reads them, Import Layers takes ImpDAR
picks, and a file ALPS does not read is reported while the app keeps working."""

from __future__ import annotations

import h5py
import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from alps_app.gui import dialogs
from tests.gui.gui_driver import open_first, tab_of
from tests.io import radar_format_files as files
from tests.io.radar_format_files import IMPDAR_PICK_ROWS


def test_load_filter_names_every_format():
    for pattern in ("*.rd3", "*.rd7", "*.HD", "*.DT1", "*.sgy", "*.h5", "*.mat", "*.DZT"):
        assert pattern in dialogs.RADARGRAM_FILTER


def test_import_impdar_picks_as_layers(qtbot, make_window, monkeypatch, tmp_path):
    path = files.write_impdar(tmp_path / "impdar_line.mat")
    tab = tab_of(make_window())
    open_first(qtbot, tab, [path])
    assert tab.state.radargram.n_traces == IMPDAR_PICK_ROWS.shape[1]
    monkeypatch.setattr(dialogs, "open_file_name", lambda *a: str(path))
    QTest.mouseClick(tab.btn["import"], Qt.MouseButton.LeftButton)
    layers = list(tab.current_layerset())
    assert [layer.name for layer in layers] == ["ImpDAR pick 3", "ImpDAR pick 8"]
    expected = np.where(np.isnan(IMPDAR_PICK_ROWS[1]), -1, IMPDAR_PICK_ROWS[1]).astype(int)
    np.testing.assert_array_equal(layers[1].picks, expected)
    tab.state.stack.undo()
    assert len(tab.current_layerset()) == 0


def test_unknown_hdf5_is_reported_and_the_app_keeps_working(qtbot, make_window, answers, tmp_path):
    foreign = tmp_path / "model.h5"
    with h5py.File(foreign, "w") as f:
        f["field"] = np.zeros(3)
    good = files.write_mala(tmp_path)
    tab = tab_of(make_window())
    tab.open_files([foreign], wait=True)
    assert any("not a format ALPS reads" in str(e) for e in answers["errors"])
    open_first(qtbot, tab, [good])
    assert tab.state.radargram.n_samples == files.N_SAMPLES
