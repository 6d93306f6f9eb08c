"""Joint tracing of the layers of a file (:mod:`alps_app.picking.joint_tracing`): order kept,
pins and barriers respected, checked against the truth of synthetic radargrams."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.picking.joint_tracing import (
    JUMP_ROWS,
    SEPARATION_ROWS,
    conflict_choice,
    depth_order,
    stack_moves,
    stack_shifts,
)
from alps_app.picking.tracer import PreparedRadargram, trace_layer, trace_layers
from alps_app.synthetic import synthetic_close_firn


def pulses(n_samples, centres, amplitudes, noise, seed):
    """Gaussian pulses (width 3 rows) on row paths ``centres`` with amplitude per trace."""
    rng = np.random.default_rng(seed)
    rows = np.arange(n_samples)[:, None]
    data = noise * rng.standard_normal((n_samples, len(centres[0])))
    for path, amp in zip(centres, amplitudes):
        data += np.asarray(amp)[None, :] * np.exp(-(((rows - path[None, :]) / 3.0) ** 2))
    return data


@pytest.fixture(scope="module")
def fading_beside_strong():
    """A weak layer 12 rows above a strong one that fades to twice the noise over traces
    150..250."""
    t = np.arange(400)
    strong = 120 + 8 * np.sin(2 * np.pi * t / 300)
    weak = strong - 12
    fade = np.where((t > 150) & (t < 250), 0.06, 0.5)
    data = pulses(240, [weak, strong], [fade, np.ones(400)], 0.03, 3)
    return data, np.rint(weak).astype(int), np.rint(strong).astype(int)


def within(picks, truth, rows=2):
    return float(np.mean((picks >= 0) & (np.abs(picks - truth) <= rows)))


def test_the_weak_layer_keeps_its_place_beside_the_strong_one(fading_beside_strong):
    data, weak, strong = fading_beside_strong
    seeds = [(50, int(weak[50])), (50, int(strong[50]))]
    alone = trace_layer(data, *seeds[0], 40, 10, 4)
    assert within(alone.picks[250:], strong[250:]) > 0.9, "alone, it should take the strong one"
    joint = trace_layers(data, seeds, 40, 10, 4)
    assert within(joint[0].picks[250:], weak[250:]) > 0.95
    assert within(joint[1].picks, strong) == 1.0
    assert np.all(joint[1].picks - joint[0].picks >= SEPARATION_ROWS)


def test_joint_false_traces_each_layer_alone(fading_beside_strong):
    data, weak, strong = fading_beside_strong
    seeds = [(50, int(weak[50])), (50, int(strong[50]))]
    joint = trace_layers(data, seeds, 40, 10, 4, joint=False)
    for r, s in zip(joint, seeds):
        np.testing.assert_array_equal(r.picks, trace_layer(data, *s, 40, 10, 4).picks)


@pytest.fixture(scope="module")
def close_firn():
    rg, truth = synthetic_close_firn(512, 800, seed=3)
    seeds = [(400, int(truth.peak_rows[k, 400])) for k in range(truth.n_layers)]
    return PreparedRadargram(rg.data), truth, seeds


@pytest.mark.slow
def test_the_stack_keeps_its_order(close_firn):
    prep, truth, seeds = close_firn
    order = np.argsort(truth.peak_rows[:, 400])

    def gaps(results):
        picks = np.array([r.picks for r in results])[order]
        both = (picks[1:] >= 0) & (picks[:-1] >= 0)
        return np.where(both, picks[1:] - picks[:-1], SEPARATION_ROWS)

    alone = trace_layers(prep, seeds, joint=False)
    assert gaps(alone).min() < SEPARATION_ROWS, "alone, some layers should meet"
    assert gaps(trace_layers(prep, seeds)).min() >= SEPARATION_ROWS


def test_a_noise_burst_over_a_steep_section_is_crossed_with_the_stack_shift():
    """Eight layers 11-16 rows apart rise 30 rows over traces 200-280 under a burst of noise
    20 times stronger than the background over all depths (traces 190-290): alone, every
    layer crosses it flat and comes out on another reflector; together they are steered by
    the shift of the stack across the burst."""
    t = np.arange(500)
    ramp = -30 * np.clip((t - 200) / 80.0, 0, 1)
    rows = [100 + g + ramp for g in np.cumsum([0, 12, 15, 11, 14, 13, 16, 12])]
    strength = np.random.default_rng(5).uniform(0.4, 1.0, len(rows))
    data = pulses(300, rows, [np.full(500, a) for a in strength], 0.03, 4)
    burst = (t >= 190) & (t <= 290)
    data[:, burst] += 0.6 * np.random.default_rng(6).standard_normal((300, burst.sum()))
    truth = [np.rint(r).astype(int) for r in rows]
    seeds = [(100, int(r[100])) for r in truth]
    after = slice(300, None)
    alone = trace_layers(data, seeds, 100, 10, 4, joint=False)
    assert max(within(r.picks[after], tr[after]) for r, tr in zip(alone, truth)) < 0.5
    joint = trace_layers(data, seeds, 100, 10, 4)
    assert min(within(r.picks[after], tr[after]) for r, tr in zip(joint, truth)) > 0.95


def test_stack_shifts_outvote_a_window_on_a_wrong_crest():
    """Correlation curves peaking at shift -10 for every layer but one, whose highest peak
    is at +12 (a neighbour's crest): the stack's shift wins."""
    reach = 20
    shifts = np.arange(-reach, reach + 1)
    curves = np.array([np.exp(-(((shifts + 10) / 3.0) ** 2)) for _ in range(5)])
    curves[2] = 0.6 * curves[2] + np.exp(-(((shifts - 12) / 3.0) ** 2))
    rows = np.array([100, 112, 125, 137, 150])
    np.testing.assert_array_equal(stack_shifts(curves, rows, reach), [-10] * 5)


def test_stack_shifts_keep_faint_layers_with_the_clear_ones():
    """Three clear layers (peak 0.9 at shift -10) above four faint ones (peak 0.3 at -10 and
    0.4 at -2, 8 rows off, each within the change allowed from the layer above): the faint
    ones take the clear layers' shift. A clear layer 200 rows below with its own shift (+25,
    within the change allowed over 200 rows) keeps it."""
    reach = 40
    shifts = np.arange(-reach, reach + 1)

    def peak(at: float, height: float) -> np.ndarray:
        return height * np.exp(-(((shifts - at) / 3.0) ** 2))

    curves = [peak(-10, 0.9)] * 3 + [peak(-10, 0.3) + peak(-2, 0.4)] * 4 + [peak(25, 0.9)]
    rows = np.array([100, 112, 125, 140, 152, 166, 180, 380])
    np.testing.assert_array_equal(stack_shifts(np.array(curves), rows, reach), [-10] * 7 + [25])


def test_each_conflict_is_taken_from_the_stack_where_it_does_not_jump():
    """Five flat layers 12 rows apart in two retraced stacks that differ in two places: in the
    first stack the top layer jumps onto its neighbour's crest at trace 100, in the second
    the bottom one does at trace 300; the layers between are alike. The top layer comes from
    the second stack, the bottom one stays from the first."""
    rows = np.repeat(np.arange(100, 160, 12)[:, None], 400, axis=1)
    first, second = rows.copy(), rows.copy()
    first[0, 100:] += 12
    second[4, 300:] -= 12
    assert JUMP_ROWS <= 12
    order = np.arange(5)
    assert conflict_choice(first, second, order) == [[0]]
    assert conflict_choice(second, first, order) == [[4]]
    assert conflict_choice(first, first, order) == []


def test_pins_are_kept_and_bound_the_neighbours(fading_beside_strong):
    data, weak, strong = fading_beside_strong
    seeds = [(50, int(weak[50])), (50, int(strong[50]))]
    pins = [[(200, int(weak[200])), (350, int(weak[350]))], []]
    joint = trace_layers(data, seeds, 40, 10, 4, extra_seeds=pins)
    for t, r in pins[0]:
        assert joint[0].picks[t] == r
    assert within(joint[0].picks, weak) > 0.9
    assert np.all(joint[1].picks - joint[0].picks >= SEPARATION_ROWS)


def test_barriers_are_never_touched(fading_beside_strong):
    data, weak, strong = fading_beside_strong
    barrier = np.full(400, -1)
    barrier[100:300] = strong[100:300] + 8
    seeds = [(50, int(weak[50])), (50, int(strong[50]))]
    joint = trace_layers(data, seeds, 40, 10, 4, barriers=barrier[None, :])
    for r in joint:
        traced = (r.picks >= 0) & (barrier >= 0)
        assert np.all(r.picks[traced] < barrier[traced])


def test_depth_order_follows_the_stack_shape():
    """Seeds clicked at different traces of a dipping stack are ordered by depth."""
    t = np.arange(100)
    picks = np.array([50 + t, 40 + t, 70 + t])
    anchors = [(90, 140), (10, 50), (0, 70)]
    np.testing.assert_array_equal(depth_order(picks, anchors), [1, 0, 2])


def test_depth_order_takes_the_shape_of_the_nearest_layers():
    """Three flat shallow layers above four deep ones sinking 27 rows over 90 traces: a
    shallow seed clicked at trace 90 is placed by the shallow layers' shape (the median of all
    layers would lift it above the top layer)."""
    t = np.arange(100)
    picks = np.array([100 + 12 * k + (0.3 * t if k >= 3 else 0 * t) for k in range(7)]).astype(int)
    anchors = [(0, int(picks[k, 0])) for k in range(7)]
    anchors[1] = (90, int(picks[1, 90]))
    np.testing.assert_array_equal(depth_order(picks, anchors), np.arange(7))


def test_stack_moves_single_out_the_layer_that_jumps():
    t = np.arange(100)
    picks = np.array([100 + 20 * k + t // 2 for k in range(5)])
    picks[1, 60:] += 20
    moves = stack_moves(picks)
    assert np.nanmax(np.abs(moves[[0, 2, 3, 4]])) < 1
    assert np.nanmax(moves[1]) == 20
