"""Compiled inner loops of the ``alps`` tracing mode (greedy ASDF, thesis section 2.3.3).

The kernels work on trace-major float64 data ``D[trace, sample]`` and reproduce the original
ALPS arithmetic bit for bit: the 11-sample moving average is summed left to right and divided by
11, the ASDF cost of every shift is a left-to-right sum of squared differences multiplied by
``1 / N`` (thesis eq. 2.1 with the original's N-sample window), and ties go to the first maximum
(peak search) and to the first minimum (shift search). Internally the kernels use the 1-based
window start ``strt`` of the original so that its bound checks read exactly as it had them.

A pass stops (instead of failing as the original did) at the first trace where the original would
have left the data, read a row of the smoothed trace it never fills, or raised an index error.
"""

from __future__ import annotations

import numpy as np
from numba import njit

PASS_COMPLETE = 0
"""A pass reached its last requested trace."""

PASS_STOPPED = 1
"""A pass ended early at a data edge; later traces of that direction are left untraced."""


@njit(cache=True, nogil=True)
def _smoothed(trace, row):
    """ALPS' 11-point moving average of ``trace`` at 0-based ``row`` (0 in rows 0..4)."""
    if row < 5:
        return 0.0
    acc = trace[row - 5]
    for k in range(row - 4, row + 6):
        acc += trace[k]
    return acc / 11.0


@njit(cache=True, nogil=True)
def _peak(trace, ctr, half_p, n_samples, polarity):
    """1-based first extremum of the smoothed trace in ``[ctr - P/2, ctr + P/2]``, 0 if invalid.

    The window must lie in rows the original fills (1-based ``1 .. n_samples - 5``).
    """
    lo = ctr - half_p
    hi = ctr + half_p
    if lo < 1 or hi > n_samples - 5:
        return 0
    best = lo
    best_val = polarity * _smoothed(trace, lo - 1)
    for s in range(lo + 1, hi + 1):
        v = polarity * _smoothed(trace, s - 1)
        if v > best_val:
            best_val = v
            best = s
    return best


@njit(cache=True, nogil=True)
def _asdf_costs(prev, nxt, strt, n, half_h, n_samples, length, costs):
    """ASDF cost of every shift between ``prev`` and ``nxt`` for the window at 1-based ``strt``.

    ``costs[j]`` is the cost of shift ``j - H/2``. ``length`` is the original's
    ``length(samp) = max(n_samples, n_traces)`` used by its edge rules. Returns False where the
    original would raise an index error.
    """
    fin = strt + n - 1
    n_shift = 2 * half_h + 1
    scale = 1.0 / n
    if strt - half_h >= 1 and fin + half_h <= n_samples:
        for j in range(n_shift):
            costs[j] = 0.0
        base = strt - 1 - half_h
        for i in range(n):
            p = prev[strt - 1 + i]
            for j in range(n_shift):
                d = p - nxt[base + i + j]
                costs[j] += d * d
        for j in range(n_shift):
            costs[j] = costs[j] * scale
        return True
    for j in range(n_shift):
        tau = j - half_h
        add = 0
        sub = 0
        if strt + tau < 1:
            st = 1
            add = 1 - (strt + tau)
            stop = fin + tau
        elif fin + tau > length:
            st = strt + tau
            stop = length
            sub = (fin + tau) - length
        else:
            st = strt + tau
            stop = fin + tau
        a0 = strt + add
        a1 = fin - sub
        if a0 < 1 or st < 1 or a1 > n_samples or stop > n_samples or n - add - sub <= 0:
            return False
        acc = 0.0
        for i in range(a1 - a0 + 1):
            d = prev[a0 - 1 + i] - nxt[st - 1 + i]
            acc += d * d
        costs[j] = (1.0 / (n - add - sub)) * acc
    return True


@njit(cache=True, nogil=True)
def _best_shift(costs):
    """First minimum of ``costs`` and its relative margin over the best competing local minimum.

    The margin is ``(c2 - c1) / c2`` with ``c1`` the minimum and ``c2`` the lowest other local
    minimum (the largest cost when there is none), 0 when every cost is 0.
    """
    n_shift = costs.size
    jb = 0
    for j in range(1, n_shift):
        if costs[j] < costs[jb]:
            jb = j
    c1 = costs[jb]
    c2 = np.inf
    top = c1
    for j in range(n_shift):
        top = max(top, costs[j])
        if j == jb:
            continue
        left_ok = j == 0 or costs[j] < costs[j - 1]
        right_ok = j == n_shift - 1 or costs[j] <= costs[j + 1]
        if left_ok and right_ok and costs[j] < c2:
            c2 = costs[j]
    if c2 == np.inf:
        c2 = top
    margin = (c2 - c1) / c2 if c2 > 0.0 else 0.0
    return jb, c1, margin


@njit(cache=True, nogil=True)
def _similarity(prev, nxt, strt, n, tau, n_samples, cost):
    """``1 - cost / (mean prev**2 + mean nxt**2)`` over the chosen windows, clipped to [0, 1]."""
    e = 0.0
    count = 0
    for s in range(max(strt, 1, 1 - tau), min(strt + n - 1, n_samples - tau) + 1):
        e += prev[s - 1] * prev[s - 1] + nxt[s - 1 + tau] * nxt[s - 1 + tau]
        count += 1
    if count == 0 or e <= 0.0:
        return 0.0
    return min(max(1.0 - cost * count / e, 0.0), 1.0)


@njit(cache=True, nogil=True)
def forward_pass(data, seed_trace, seed_row, n, h, p, last, polarity, picks, cost, margin, sim):
    """Greedy forward pass from the seed (0-based) to trace ``last`` (inclusive).

    Writes ``picks`` (0-based rows), and for every pick after the seed the ASDF ``cost`` of the
    step that predicted it, its ``margin`` and the waveform similarity ``sim``. Returns
    ``PASS_COMPLETE`` or ``PASS_STOPPED``.
    """
    n_traces, n_samples = data.shape
    length = max(n_samples, n_traces)
    half_n = n // 2
    half_h = h // 2
    half_p = p // 2
    costs = np.empty(h + 1)
    strt = seed_row + 1 - half_n
    for t in range(seed_trace, last + 1):
        if strt < 0 or strt + n - 1 > length:
            return PASS_STOPPED
        pk = _peak(data[t], strt + half_n, half_p, n_samples, polarity)
        if pk == 0:
            return PASS_STOPPED
        picks[t] = pk - 1
        if t == last:
            break
        if not _asdf_costs(data[t], data[t + 1], strt, n, half_h, n_samples, length, costs):
            return PASS_STOPPED
        jb, c1, m = _best_shift(costs)
        cost[t + 1] = c1
        margin[t + 1] = m
        sim[t + 1] = _similarity(data[t], data[t + 1], strt, n, jb - half_h, n_samples, c1)
        strt = pk - half_n + jb - half_h
    return PASS_COMPLETE


@njit(cache=True, nogil=True)
def backward_pass(data, seed_trace, seed_row, n, h, p, first, polarity, picks, cost, margin, sim):
    """Greedy backward pass from the seed (0-based) down to trace ``first`` (inclusive).

    As the original, the step that picks trace ``t`` compares traces ``t + 1`` and ``t`` and
    uses that shift to predict trace ``t - 1`` (the shift lags one trace); its bounds keep the
    window ``H/2`` samples inside the data. A seed on the last trace, where the original had no
    trace ``t + 1``, compares traces ``t`` and ``t - 1`` for its first step.
    """
    n_traces, n_samples = data.shape
    length = max(n_samples, n_traces)
    half_n = n // 2
    half_h = h // 2
    half_p = p // 2
    costs = np.empty(h + 1)
    strt = seed_row + 1 - half_n
    for t in range(seed_trace, first - 1, -1):
        if strt - half_h < 0 or strt + n - 1 + half_h > length:
            return PASS_STOPPED
        pk = _peak(data[t], strt + half_n, half_p, n_samples, polarity)
        if pk == 0:
            return PASS_STOPPED
        picks[t] = pk - 1
        if t == first:
            break
        a = t + 1 if t + 1 < n_traces else t
        b = a - 1
        if not _asdf_costs(data[a], data[b], strt, n, half_h, n_samples, length, costs):
            return PASS_STOPPED
        jb, c1, m = _best_shift(costs)
        cost[t - 1] = c1
        margin[t - 1] = m
        sim[t - 1] = _similarity(data[a], data[b], strt, n, jb - half_h, n_samples, c1)
        strt = pk - half_n + jb - half_h
    return PASS_COMPLETE
