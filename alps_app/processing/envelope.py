"""Hilbert-transform envelope of each trace (thesis section 2.3.2)."""

from __future__ import annotations

import numpy as np

from alps_app.io.radargram import Radargram

_TRACE_BLOCK = 512
"""Traces transformed at a time, to bound the complex work array."""


def envelope(rg: Radargram) -> Radargram:
    """Replace each trace by its envelope, the modulus of its analytic signal.

    The analytic signal is ``x + i H[x]`` with ``H`` the Hilbert transform along the sample
    axis (``scipy.signal.hilbert``). A wavelet becomes a single positive lobe whose maximum is
    at the wavelet's centre, which turns polarity-alternating reflections into one peak each.
    """
    from scipy import signal  # imported on use: importing the package stays fast

    out = np.empty_like(rg.data)
    for t0 in range(0, rg.n_traces, _TRACE_BLOCK):
        block = rg.data[:, t0 : t0 + _TRACE_BLOCK]
        out[:, t0 : t0 + _TRACE_BLOCK] = np.abs(signal.hilbert(block, axis=0))
    return rg.with_step("envelope", out)
