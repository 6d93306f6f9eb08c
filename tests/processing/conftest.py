"""Helpers for the processing tests: radargrams built from explicit arrays."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from alps_app.io.radargram import Radargram

MakeRadargram = Callable[..., Radargram]


@pytest.fixture
def make_radargram() -> MakeRadargram:
    """Factory ``make_radargram(data, dt_ns=0.125, **attributes) -> Radargram``."""

    def make(data: np.ndarray, dt_ns: float = 0.125, **attributes: object) -> Radargram:
        data = np.asarray(data, dtype=np.float32)
        if data.ndim == 1:
            data = data[:, None]
        return Radargram(data=data, sample_interval_ns=dt_ns, **attributes)

    return make
