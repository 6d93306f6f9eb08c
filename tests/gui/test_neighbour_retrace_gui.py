"""A click in Add Layer mode that retraces the layer beside it
(:mod:`alps_app.picking.neighbour_retrace`) names it in the status line, and Ctrl+Z restores
it with the new layer removed.

The file: ``synthetic_close_firn(seed=6)`` (2000 traces, traced in the worker). Its layer 4
(from 0), clicked before layer 5, is on its own reflector on only half of the file; the click
on layer 5 moves it back (``tests/picking/test_neighbour_retrace.py``).
"""

from __future__ import annotations

import numpy as np

from alps_app.io import write_radargram
from alps_app.synthetic import synthetic_close_firn
from tests.gui.gui_driver import assert_undo_redo, click, open_first, tab_of


def test_the_status_names_the_neighbour_a_click_retraced_and_undo_restores_it(
    qtbot, make_window, tmp_path
):
    rg, truth = synthetic_close_firn(seed=6)
    path = tmp_path / "close_firn.h5"
    write_radargram(path, rg)
    tab = tab_of(make_window())
    open_first(qtbot, tab, [path])
    seeds = [truth.visible_seed(k, rg.n_traces // 2) for k in range(6)]
    top, bottom = seeds[0][1] - 30, seeds[-1][1] + 30
    tab.view.getPlotItem().setRange(yRange=(top, bottom), padding=0)
    qtbot.wait(20)
    assert tab.interaction.snap_radius() <= 3, "zoomed in, a click snaps to its own crest"
    tab.set_mode("add")
    said: list[str] = []
    tab.statusMessage.connect(said.append)
    for trace, row in seeds[:5]:
        click(qtbot, tab, trace, row)
    layerset = tab.current_layerset()
    fourth = layerset[layerset.ids[4]]
    own = truth.peak_rows[4]
    assert np.mean(np.abs(fourth.picks - own) <= 2) < 0.6
    before = layerset.snapshot()

    click(qtbot, tab, *seeds[5])
    assert len(layerset) == 6
    assert f"{fourth.name}, " in said[-1] and "retraced with it in their stack" in said[-1]
    assert np.mean(np.abs(layerset[fourth.id].picks - own) <= 2) > 0.95
    assert_undo_redo(tab, layerset, before, "Ctrl+Z removes the layer and restores its neighbour")
