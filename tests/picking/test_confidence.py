"""Review flags of global layers: stretches, navigation, and what gets flagged."""

from __future__ import annotations

import numpy as np

from alps_app.picking.confidence import (
    FLAG_DRIFT,
    FLAG_JOIN_TRACES,
    flagged_stretches,
    join_stretches,
    jump_drift,
    next_flagged,
    review_flags,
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
    traces[30:35, 10] = 0.2  # the reflector fades to 20 %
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
