"""Review flags of global layers: stretches, navigation, and what gets flagged."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.picking.confidence import (
    FLAG_AMPLITUDE_FRACTION,
    FLAG_DRIFT,
    FLAG_JOIN_TRACES,
    STACK_TOLERANCE_GAP,
    STACK_TOLERANCE_ROWS,
    flagged_stretches,
    join_stretches,
    jump_drift,
    next_flagged,
    review_flags,
    stack_flags,
    stack_residual,
)


def test_close_flags_join_into_stretches():
    flags = np.zeros(40, dtype=bool)
    flags[[3, 5, 20, 20 + FLAG_JOIN_TRACES + 2]] = True
    joined = join_stretches(flags, FLAG_JOIN_TRACES)
    assert joined[3:6].all()
    assert not joined[6:20].any()  # 15 traces apart: two stretches
    assert not joined[21 : 20 + FLAG_JOIN_TRACES + 2].any()  # just over the gap
    assert flagged_stretches(joined) == [(3, 5), (20, 20), (27, 27)]


def test_next_flagged_walks_the_stretches_and_wraps():
    flags = np.zeros(100, dtype=bool)
    flags[10:15] = flags[60:62] = True
    assert next_flagged(flags, -1) == (10, 14)
    assert next_flagged(flags, 10) == (60, 61)
    assert next_flagged(flags, 61) == (10, 14)  # wraps round
    assert next_flagged(np.zeros(5, dtype=bool), 0) is None


def test_faint_and_incoherent_picks_are_flagged():
    n = 50
    traces = np.zeros((n, 20))
    picks = np.full(n, 10)
    traces[:, 10] = 1.0
    traces[30:35, 10] = FLAG_AMPLITUDE_FRACTION / 2  # the reflector fades below the fraction
    coherence = np.full(n, 0.9)
    coherence[5] = 0.05  # a noise burst step
    picks[45:] = -1
    flags = review_flags(traces, picks, coherence, polarity=1)
    assert flags[30:35].all() and flags[5]
    assert not flags[:5].any() and not flags[6:30].any() and not flags[35:].any()
    assert not review_flags(-traces, picks, coherence, polarity=-1)[10:30].any()


def test_a_jump_off_the_guide_flags_the_layer_beyond_it_not_a_slow_drift():
    n = 400
    deviation = np.zeros(n)
    deviation[250:253] = [4.0, 4.0, 3.0]  # an 11-row jump onto a neighbour, forward of the seed
    deviation[:200] = 0.05  # a 10-row drift over 200 traces behind the seed
    drift = jump_drift(deviation, anchors=(200,))
    flagged = np.abs(drift) >= FLAG_DRIFT
    assert flagged[253:].all() and not flagged[:250].any()
    deviation[300:303] = -4.0, -4.0, -3.0  # and back onto its own reflector
    back = np.abs(jump_drift(deviation, anchors=(200,))) >= FLAG_DRIFT
    assert back[253:300].all() and not back[303:].any()


def _stack(n_traces: int = 600) -> np.ndarray:
    """Six conformal layers 12-16 rows apart, dipping together, each gap breathing by 10 %."""
    t = np.arange(n_traces)
    shape = 20 * np.sin(t / 150)
    gaps = np.array([0, 12, 14, 16, 12, 15])
    breathing = 1 + 0.1 * np.sin(t / 200)[None, :] * np.array([0, 1, -1, 1, -1, 1])[:, None]
    return np.rint(100 + np.cumsum(gaps[:, None] * breathing, axis=0) + shape).astype(np.int64)


def test_a_layer_that_slides_onto_its_neighbour_is_flagged_not_the_neighbour():
    picks = _stack()
    anchors = [300] * 6
    assert not stack_flags(picks, anchors).any(), "conformal layers that breathe stay unflagged"
    picks[2, 400:500] = picks[3, 400:500]  # layer 2 follows layer 3 over 100 traces
    picks[4, 100:150] -= 7  # layer 4 onto the other lobe of its wavelet
    picks[5, 550:] = -1
    flags = stack_flags(picks, anchors)
    assert flags[2, 400:500].all() and not flags[2, :400].any() and not flags[2, 500:].any()
    assert flags[4, 100:150].all() and flags[4].sum() == 50
    assert not flags[[0, 1, 3, 5]].any(), "the layers it landed beside keep their place"
    residual = stack_residual(picks, anchors)
    assert residual[2, 450] == pytest.approx(
        np.median(
            np.abs(
                picks[2, 450]
                - picks[[0, 1, 3, 4], 450]
                - (picks[2, 300] - picks[[0, 1, 3, 4], 300])
            )
            / (
                STACK_TOLERANCE_ROWS
                + STACK_TOLERANCE_GAP * np.abs(picks[2, 300] - picks[[0, 1, 3, 4], 300])
            )
        )
    )
    two = stack_flags(picks[:2], anchors[:2])
    assert not two.any(), "with one neighbour nobody can tell which of the two is wrong"
    one = stack_flags(picks, anchors, [2])
    assert np.array_equal(one[2], flags[2]) and not np.delete(one, 2, axis=0).any(), (
        "the flags of one layer alone are its flags among all"
    )


def test_flag_score_counts_wrong_and_correct_traces_by_hand():
    from alps_app.picking.flag_score import FlagScore

    score = FlagScore()
    # trace 0 correct, 1 wrong (6 rows off), 2 wrong (untraced), 3 neither (3 rows off)
    score.add(np.array([10, 20, -1, 13]), np.array([10, 26, 5, 10]), np.array([0, 1, 0, 1], bool))
    assert (score.wrong, score.caught, score.correct, score.false) == (2, 1, 1, 0)
    assert score.catch == 0.5 and score.false_rate == 0.0
