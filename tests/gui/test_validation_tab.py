"""The "Validation" tab compares the calculator with the FrostyBoy logs as the command does."""

from __future__ import annotations

import pytest

from alps_app.gui.tabs import validation


@pytest.fixture
def tab(qtbot):
    widget = validation.create_tab()
    yield widget
    qtbot.waitUntil(lambda: not widget.tasks.busy, timeout=20000)
    widget.close()
    widget.deleteLater()


def test_site1_logs_support_the_default_bulldozing_model(tab, qtbot, shared_data, tmp_path):
    paths = sorted((shared_data / "frostyboy_events").glob("event_1_*.mat"))
    if len(paths) != 9:
        pytest.skip("the site-1 FrostyBoy events are not available")
    tab.set_logs(paths)
    qtbot.waitUntil(lambda: tab.result is not None, timeout=30000)
    assert tab.result.supported_model == "thesis-code"
    assert "<b>thesis-code</b>" in tab.summary.text()
    rows = {tab.table.item(r, 0).text(): r for r in range(tab.table.rowCount())}
    assert set(rows) == {"thesis-code", "si", "none"}
    assert abs(float(tab.table.item(rows["thesis-code"], 1).text())) < 30.0
    assert float(tab.table.item(rows["si"], 1).text()) < -200.0
    assert tab.table.item(rows["thesis-code"], 0).font().bold()
    assert len(tab.pull_plot.getPlotItem().listDataItems()) == 1 + 2 * 3
    tab.result.to_csv(tmp_path / "v.csv")
    assert (tmp_path / "v.csv").read_text(encoding="utf-8").startswith("bulldozing_model,")


def test_a_bad_log_is_reported_and_the_tab_keeps_working(tab, qtbot, tmp_path):
    bad = tmp_path / "broken.csv"
    bad.write_text("t,v_X\n0,1\n", encoding="utf-8")
    tab.set_logs([bad])
    qtbot.waitUntil(lambda: "failed" in tab.summary.text(), timeout=10000)
    assert "broken.csv" in tab.summary.text()
    assert tab.result is None
