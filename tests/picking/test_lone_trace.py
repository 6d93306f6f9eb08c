"""The lone ``global`` traces a :class:`~alps_app.picking.tracer.PreparedRadargram` keeps for
the traces in a stack (:meth:`~alps_app.picking.tracer.PreparedRadargram.lone_trace`)."""

from __future__ import annotations

import numpy as np
import pytest

from alps_app.errors import ALPSParameterError
from alps_app.picking import tracer
from alps_app.picking.tracer import PreparedRadargram, trace_layer


def test_a_kept_lone_trace_is_the_trace_of_the_layer_alone_and_read_only(small_firn):
    rg, truth = small_firn
    prep = PreparedRadargram(rg.data)
    seed = (80, int(round(truth[1, 80])))
    kept = prep.lone_trace(*seed, 40, 10, 4, 1)
    alone = trace_layer(PreparedRadargram(rg.data), *seed, 40, 10, 4, "global")
    np.testing.assert_array_equal(kept.picks, alone.picks)
    np.testing.assert_array_equal(kept.low_confidence, alone.low_confidence)
    assert prep.lone_trace(*seed, 40, 10, 4, 1) is kept
    with pytest.raises(ValueError):
        kept.picks[0] = 0  # shared by every caller: nobody may change it
    assert prep.lone_trace(*seed, 40, 10, 4, -1) is not kept, "polarity is part of the key"


def test_only_the_latest_lone_traces_are_kept(small_firn, monkeypatch):
    rg, truth = small_firn
    monkeypatch.setattr(tracer, "LONE_TRACES_KEPT", 2)
    prep = PreparedRadargram(rg.data)
    rows = [int(round(truth[k, 80])) for k in range(3)]
    first = prep.lone_trace(80, rows[0], 40, 10, 4, 1)
    for row in rows[1:]:
        prep.lone_trace(80, row, 40, 10, 4, 1)
    assert prep.lone_trace(80, rows[0], 40, 10, 4, 1) is not first
    with pytest.raises(ALPSParameterError):
        prep.lone_trace(80, rows[0], 41, 10, 4, 1)
