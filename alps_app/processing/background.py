"""Horizontal background removal: subtract a running mean over traces (thesis section 2.3.2).

A horizontal FIR boxcar of W traces estimates the part of the signal that is the same on
neighbouring traces (antenna ringing, system noise bands); subtracting it leaves the
reflections that change along track. The thesis uses W = 501 scans.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from alps_app.errors import ALPSParameterError
from alps_app.io.radargram import Radargram
from alps_app.processing._validate import positive_int


def running_mean_traces(data: np.ndarray, window: int) -> np.ndarray:
    """Centred running mean over ``window`` traces (odd), truncated at the profile ends.

    Near the first and last traces the mean is taken over the traces that exist inside the
    window, so a background that is constant along track is estimated exactly everywhere.
    """
    half = window // 2
    n = data.shape[1]
    summed = ndimage.uniform_filter1d(data, window, axis=1, mode="constant", cval=0.0)
    idx = np.arange(n)
    count = np.minimum(idx + half, n - 1) - np.maximum(idx - half, 0) + 1
    return summed * (window / count).astype(np.float32)


def background_removal(rg: Radargram, window: int = 501) -> Radargram:
    """Subtract a horizontal boxcar running mean of ``window`` traces from every trace.

    Parameters
    ----------
    rg
        Radargram.
    window
        Boxcar length in traces, odd (thesis: 501). On a profile of n traces, a window of
        2n - 1 traces or more removes the mean trace of the whole profile from every trace.
    """
    window = positive_int("window", window)
    if window % 2 == 0:
        raise ALPSParameterError(f"window must be an odd number of traces, got {window}")
    size = min(window, 2 * rg.n_traces - 1)
    background = running_mean_traces(rg.data, size)
    return rg.with_step("background_removal", rg.data - background, params={"window": window})
