"""A seed click snaps to the reflector within a few screen pixels: radius from the zoom, polarity
from the Settings group."""

from __future__ import annotations

import shutil

from alps_app.gui.interaction import SNAP_PIXELS
from tests.gui.gui_driver import LAYER, SEED_TRACE, click, open_first, tab_of, truth_rows


def _zoom_rows(qtbot, tab, top: float, bottom: float) -> None:
    x0 = tab.current_offset()
    tab.view.getPlotItem().setRange(
        xRange=(x0, x0 + tab.current_layerset().n_traces), yRange=(top, bottom), padding=0
    )
    qtbot.wait(20)


def test_click_snaps_to_the_reflector_at_two_zoom_levels(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    truth = truth_rows(transect[0], LAYER)[SEED_TRACE]
    tab.set_mode("add")

    # full file: about 2-3 rows per screen pixel, so a click 7 rows off is a near miss
    full_radius = tab.interaction.snap_radius()
    _, px_rows = tab.view.pixel_size()
    assert full_radius >= 7 and full_radius <= SNAP_PIXELS * px_rows + 1
    clicked = click(qtbot, tab, SEED_TRACE, truth - 7)
    assert abs(clicked - (truth - 7)) <= 2
    layer = tab.current_layerset()[tab.current_layerset().ids[-1]]
    assert abs(layer.seeds[0][1] - truth) <= 1
    assert abs(layer.picks[SEED_TRACE] - truth) <= 1

    # zoomed in to 80 rows: the radius shrinks to a few samples, the same miss stays a miss
    _zoom_rows(qtbot, tab, truth - 40, truth + 40)
    near_radius = tab.interaction.snap_radius()
    assert 2 <= near_radius < 7 < full_radius
    tab.interaction.set_mode("add")
    clicked = click(qtbot, tab, SEED_TRACE, truth - 7)
    second = tab.current_layerset()[tab.current_layerset().ids[-1]]
    assert second.id != layer.id
    assert abs(second.seeds[0][1] - clicked) <= near_radius
    assert abs(second.seeds[0][1] - truth) > 1


def test_minima_polarity_snaps_to_the_trough(qtbot, make_window, transect):
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    truth = truth_rows(transect[0], LAYER)[SEED_TRACE]
    tab.tracing.combo_polarity.setCurrentIndex(tab.tracing.combo_polarity.findData(-1))
    assert tab.tracing_parameters()["polarity"] == -1
    tab.set_mode("add")
    clicked = click(qtbot, tab, SEED_TRACE, truth)
    layer = tab.current_layerset()[tab.current_layerset().ids[-1]]
    data = tab.state.radargram.data
    seed_row = layer.seeds[0][1]
    assert layer.polarity == -1
    assert data[seed_row, SEED_TRACE] < 0 < data[truth, SEED_TRACE]
    # the trough is the deepest sample within the radius: no sample there is lower
    r = tab.interaction.snap_radius()
    window = data[max(clicked - r, 0) : clicked + r + 1, SEED_TRACE]
    assert data[seed_row, SEED_TRACE] == window.min()


def test_snap_on_the_real_gssi_file_at_two_zoom_levels(qtbot, make_window, shared_data, tmp_path):
    """On the 200 MHz GSSI recording the seed lands on the strongest crest within the radius of
    the zoom: about 15 samples at full file, a few samples zoomed in to 80 rows."""
    for f in (shared_data / "impdar_gssi").glob("test_gssi.*"):
        shutil.copy(f, tmp_path / f.name)
    tab = tab_of(make_window())
    open_first(qtbot, tab, [tmp_path / "test_gssi.DZT"])
    data = tab.state.radargram.data
    trace, row = 172, 300
    tab.set_mode("add")
    seeds = []
    for top, bottom in ((None, None), (row - 40, row + 40)):
        if top is not None:
            _zoom_rows(qtbot, tab, top, bottom)
            tab.interaction.set_mode("add")
        radius = tab.interaction.snap_radius()
        clicked = click(qtbot, tab, trace, row)
        layer = tab.current_layerset()[tab.current_layerset().ids[-1]]
        seed = layer.seeds[0][1]
        window = data[clicked - radius : clicked + radius + 1, trace]
        assert data[seed, trace] == window.max(), "the strongest crest within the radius"
        assert data[seed - 1, trace] < data[seed, trace] > data[seed + 1, trace]
        assert layer.picks[trace] == seed, "the pick stays on the raw peak"
        seeds.append((radius, seed))
    (full, _), (near, near_seed) = seeds
    assert full >= 10 > 4 >= near and abs(near_seed - row) <= near


def test_the_status_after_a_click_counts_the_flags_and_names_retracing_together(
    qtbot, make_window, transect
):
    """After each click the status line says how many traces of the new layer are flagged
    (as many as the layer holds) and, from the third ``global`` layer of the file on, points to
    Edit > Retrace All Layers Together."""
    tab = tab_of(make_window())
    open_first(qtbot, tab, transect)
    tab.set_mode("add")
    said: list[str] = []
    tab.statusMessage.connect(said.append)
    for n, layer_id in enumerate((1, 2, 3), start=1):
        click(qtbot, tab, SEED_TRACE, truth_rows(transect[0], layer_id)[SEED_TRACE])
        layerset = tab.current_layerset()
        layer = layerset[layerset.ids[-1]]
        flagged = int((layer.low_confidence & layer.valid).sum())
        message = said[-1]
        assert message.startswith(f"{layer.name} traced from trace {SEED_TRACE}")
        traces = "trace" if flagged == 1 else "traces"
        assert (f"; {flagged} {traces} flagged for review" in message) == (flagged > 0)
        assert ("Retrace All Layers Together" in message) == (n >= 3)
