"""Jump-free layer path by dynamic programming (Viterbi): the tracer's ``global`` mode.

The ``alps`` tracer (thesis section 2.3.3) follows one greedy path and never recovers once it
hops to a neighbouring reflector. Here the layer is the cheapest continuous path of rows ``r_t``
through the traces, with ``|r_t - r_{t-1}| <= H/2``. The cost of the step from row ``r'`` of
trace ``t-1`` to row ``r = r' + h`` of trace ``t`` is

``c = q * l * (d + PEAK_WEIGHT * e) + SHIFT_WEIGHT * |h - g| / (H/2)`` (plus ``JUMP_WEIGHT``
for deviations beyond ``P/2``), and where a position prior is given (a target row ``r*`` and
weight ``w`` per trace), ``w * |r - r*| / (H/2)`` for being at row ``r`` of trace ``t``

* ``d``, waveform dissimilarity: with ``rho(h)`` the correlation coefficient of the ``N``-sample
  window centred on ``r'`` in trace ``t-1`` and the window centred on ``r' + h`` in trace ``t``
  (samples outside a trace count as 0), ``d = max_h rho - rho(h)``. ``1 - rho`` is half the
  ASDF of eq. 2.1 between the standardised windows; measuring it from the best shift removes
  the row-dependent noise floor, so that only the choice of shift is priced.
* ``e``, phase-consistent peak cost near ``r`` on the raw trace ``x`` (polarity applied), in
  units of the reference amplitude ``a`` (``REFERENCE_FRACTION`` of the amplitude at the
  anchor, re-estimated along the committed path): the missing strength ``1 - x(r) / a``
  clipped to [0, 2], plus how far ``x(r)`` lies below its larger neighbouring row (clipped to
  1), the least of it within ``PEAK_TOLERANCE`` rows of ``r``. The path sits on a crest of
  the chosen polarity of the data the user sees, so it cannot slide onto an opposite lobe of
  the wavelet (the 11-sample smoothing of the ``alps`` peak search merges reflectors 10
  samples apart and shifts the pick off the raw peak); every crest at least as strong as ``a``
  costs nothing, and a crest a row beside the path as much as one on it, so a stronger or
  steadier neighbour does not attract the path.
* ``q = clip(max_h rho, 0, 1)``, the coherence of the step, and ``l`` the best local
  coherence in the band (the same correlation over windows of ``N / LOCAL_DIVISOR`` samples):
  where adjacent traces do not correlate (a noise burst) the data terms fade out and the path
  continues along the guide instead of wandering after noise.
* ``g``, the guide's drift (dip steering, :class:`_DipGuide`): the layer is traced twice; the
  first pass (``g = 0``) measures the local slope (the shift of best correlation between
  adjacent traces, sub-sample), which is averaged along track weighted by coherence and
  summed into a guide curve. The linear penalty prices the path's deviation from that slope,
  so a path crossing a noise burst on a steep section carries the slope of the coherent
  traces on both sides instead of going flat onto a neighbour, and drifting across to a
  neighbouring layer costs what jumping would.
* the position prior (``w`` 0 unless given, e.g. past a noise burst the stack's shift across
  it carries a layer over, :func:`alps_app.picking.joint_tracing.bridge_prior`): the guide
  prices only the path's slope, the prior its position. It is not part of a step's cost
  reported in :class:`Path`.

Band: the states of trace ``t`` are the ``2 BAND_HALF_WIDTH (H/2) + 1`` rows centred on the
cheapest state of trace ``t - 1``: a moving band re-centred at every trace, so it follows a
layer wandering over the whole depth at up to ``H/2`` rows per trace, limited to the rows
allowed by barriers. Towards a pinned point the band centre is kept inside the cone of rows from
which the pin can still be reached. Horizon: each dynamic-programming chunk looks ``HORIZON``
traces ahead and commits ``COMMIT`` of them (see :func:`_segment`). Anchors (the seed and the
pinned points) split the layer into segments: a backward segment from the first anchor, pinned
segments between anchors and a forward segment from the last one; each is guided by the slope
of its own first pass. Picks are the extremum of the raw trace within ``P/2`` rows of the path,
inside the barrier limits; anchors are picked exactly at their local raw peak.

Speed: the dissimilarity of a step is kept (:func:`_memo`) for the second pass and the overlap
of chunks; long segments run in parallel threads, and the second pass of a long segment runs in
a thread of its own a few chunks behind its first pass (:class:`_DipGuide`), the memo a ring of
:data:`RING_SLOTS` steps between them (:class:`_MemoRoom`); the picks are the same as those of
one segment and one pass after the other.
"""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from functools import partial

import numpy as np
from numba import njit

from alps_app.errors import ALPSParameterError

PEAK_WEIGHT = 1.0
"""Weight of the peak cost relative to the waveform dissimilarity (dimensionless)."""

SHIFT_WEIGHT = 1.0
"""Cost of a shift of ``H/2`` rows between adjacent traces (dimensionless, linear in shift)."""

JUMP_WEIGHT = 4.0
"""Cost of a shift of ``H/2 + P/2`` rows on top of the linear penalty (quadratic beyond ``P/2``)."""

SNAP_COHERENCE = 0.5
"""Below this step coherence the pick stays on the path instead of the nearest raw peak
(where adjacent traces do not correlate, that peak is noise)."""

REFERENCE_FRACTION = 0.3
"""Fraction of the anchor's amplitude above which a crest counts as fully strong."""

PEAK_TOLERANCE = 1
"""The peak cost of a row is the least crest cost within this many rows: the path may run
smoothly beside a crest that noise moves by a row (the picks then snap to the raw peak), so a
faint layer costs no more to follow than a strong one."""

LOCAL_DIVISOR = 8
"""The local coherence compares windows of ``N / LOCAL_DIVISOR`` samples (25 for N = 200,
about two periods of a 400 MHz wavelet at the GreenTrACS sample interval). The data terms of a
step count with the step coherence times the best local coherence in the band, so that in a
noise burst the guide's slope carries the path rather than noise crests."""

BAND_HALF_WIDTH = 2
"""Half width of the band of states, in units of ``H/2`` rows."""

HORIZON = 128
"""Traces a chunk of the path looks ahead (see :func:`trace_path`)."""

COMMIT = 96
"""Traces of a chunk kept before the next chunk starts from its end."""

MEMO_BYTES = 256 * 2**20
"""Most memory (bytes) kept of the dissimilarity of each step, so that the second pass and the
overlap of consecutive chunks reuse it where they place the band of a trace at nearly the same
rows (:data:`MEMO_MARGIN`); shared among the segments of a path by their lengths."""

MEMO_MARGIN = 2
"""Rows stored beyond each side of a step's band, so that a later band of the same trace
shifted by up to this many rows (the second pass, a chunk's overlap) reuses the step."""

_INF = np.inf

_NO_PRIOR_ROWS = np.zeros(0, dtype=np.int64)
_NO_PRIOR_WEIGHTS = np.zeros(0)


@dataclass(frozen=True)
class Path:
    """A ``global`` path over all traces (see :func:`trace_path`).

    ``picks``: int64 rows (-1 untraced). ``cost``: the path's cost of the step into each trace
    (dimensionless, see the module docstring). ``margin`` in [0, 1]: how much more the cheapest
    step into a state more than ``P`` rows away from the path costs than the path's step
    (clipped; 1 if there is no such state): small where another reflector matches as well
    locally. ``coherence`` in [0, 1]: the best correlation coefficient of the windows compared in
    that step. ``deviation``: rows the path moved in that step beyond the guide's
    drift (in the direction of travel away from the segment's anchor). All NaN at anchors and
    untraced traces. ``anchors``: the traces of the seed and the pinned points.
    """

    picks: np.ndarray
    cost: np.ndarray
    margin: np.ndarray
    coherence: np.ndarray
    forward_stopped: bool
    backward_stopped: bool
    warnings: tuple[str, ...]
    deviation: np.ndarray
    anchors: tuple[int, ...]


@njit(cache=True, nogil=True)
def _local_peak(trace, row, half_p, lo, hi, polarity):
    """Row of the first extremum of ``polarity * trace`` within ``row +- P/2`` and ``lo..hi``."""
    a = max(row - half_p, lo, 0)
    b = min(row + half_p, hi, trace.size - 1)
    if a > b:
        return min(max(row, lo), hi)
    best = a
    for r in range(a + 1, b + 1):
        if polarity * trace[r] > polarity * trace[best]:
            best = r
    return best


@njit(cache=True, nogil=True)
def _peak_cost(trace, offs, band, polarity, amp, out):
    """Phase-consistent peak cost (see module docstring) of the ``band`` rows from ``offs``:
    the least raw crest cost within :data:`PEAK_TOLERANCE` rows of each row."""
    n = trace.size
    inv = 1.0 / amp
    tol = PEAK_TOLERANCE
    for i in range(band):
        out[i] = 3.0
    for r in range(offs - tol, offs + band + tol):
        if r < 0 or r >= n:
            continue
        v = polarity * trace[r] * inv
        c = min(max(1.0 - v, 0.0), 2.0)
        top = v
        if r > 0:
            top = max(top, polarity * trace[r - 1] * inv)
        if r < n - 1:
            top = max(top, polarity * trace[r + 1] * inv)
        c += min(top - v, 1.0)
        for i in range(max(r - tol - offs, 0), min(r + tol - offs + 1, band)):
            out[i] = min(out[i], c)


@njit(cache=True, nogil=True, fastmath=True, error_model="numpy")
def _window_moments(x, count, n, mean, inv_std):
    """Mean and inverse standard deviation of ``x[i : i + n]`` for ``i < count`` (sliding sums;
    ``x`` holds at least ``count + n - 1`` samples).

    The inverse is 0 for windows whose standard deviation is below ``1e-6`` of their RMS (constant
    windows, where the sliding sums leave only rounding noise). The divisions raise nothing
    (``error_model="numpy"``), so that the last loop runs on vectors.
    """
    s1 = 0.0
    s2 = 0.0
    for k in range(n):
        s1 += x[k]
        s2 += x[k] * x[k]
    # the sums slid along (in mean and inv_std), then the moments of all windows at once
    mean[0], inv_std[0] = s1, s2
    for i in range(1, count):
        enter, leave = x[i - 1 + n], x[i - 1]
        s1 += enter - leave
        s2 += enter * enter - leave * leave
        mean[i], inv_std[i] = s1, s2
    inv_n = 1.0 / n
    for i in range(count):
        m = mean[i] * inv_n
        power = max(inv_std[i] * inv_n, 0.0)
        var = power - m * m
        mean[i] = m
        inv_std[i] = 1.0 / np.sqrt(var) if var > 1e-12 * power else 0.0


@njit(cache=True, nogil=True)
def _padded(trace, first, count, out):
    """``out[i] = trace[first + i]``, 0 outside the trace."""
    n = trace.size
    if first >= 0 and first + count <= n:
        out[:count] = trace[first : first + count]
        return
    for i in range(count):
        k = first + i
        out[i] = trace[k] if 0 <= k < n else 0.0


@njit(cache=True, nogil=True, fastmath=True)
def _sliding_products(a, b, count, m, n_shift, out):
    """``out[i, j] = sum(a[i + k] * b[i + k + j] for k < m)`` for ``i < count``, ``j < n_shift``:
    the first row summed, the next ones slid by one sample (add the entering product, remove the
    leaving one)."""
    for j in range(n_shift):
        total = 0.0
        for k in range(m):
            total += a[k] * b[k + j]
        out[0, j] = total
    for i in range(1, count):
        x_add = a[i - 1 + m]
        x_rem = a[i - 1]
        previous = out[i - 1]
        row = out[i]
        entering = b[i - 1 + m : i - 1 + m + n_shift]
        leaving = b[i - 1 : i - 1 + n_shift]
        for j in range(n_shift):
            row[j] = previous[j] + (x_add * entering[j] - x_rem * leaving[j])


@njit(cache=True, nogil=True, fastmath={"nnan", "nsz"})
def _dissimilarity(data, tp, t, offs, band, half_n, half_h, half_l, bufs, out, coherence, local):
    """Waveform dissimilarity for each band state (column of ``out``) and each shift (row) of
    the step from trace ``prev = data[tp]`` to ``cur = data[t]``.

    With ``rho[i, j]`` the correlation coefficient of the ``N``-sample window centred on row
    ``offs + i`` of ``prev`` and the window centred on row ``offs + i + j - H/2`` of ``cur``
    (samples outside a trace count as 0), ``out[j, i] = max_j rho[i, :] - rho[i, j]`` and
    ``coherence[i] = max_j rho[i, :]`` clipped to [0, 1] (``out`` float32; the shift where
    ``rho[i, :]`` peaks: :func:`_best_shift`); ``local[i]`` is the best correlation
    coefficient (clipped to [0, 1]) of the shorter ``2 half_l``-sample windows centred on the
    same rows: the coherence of the layer itself. ``bufs[-1]`` holds the trace and first row of
    the windows of ``cur`` whose moments the buffers hold (trace -1: none): where the step
    before ended on ``prev`` (a pass steps trace by trace) the moments of ``prev`` are taken
    from them.
    """
    n_shift = 2 * half_h + 1
    n = 2 * half_n
    span = band + n
    m = 2 * half_l
    c0 = half_n - half_l
    a, b, ma, sa, mb, sb, sab, ma2, sa2, mb2, sb2, sab2, rho, held = bufs
    _padded(data[tp], offs - half_n, span, a)
    _padded(data[t], offs - half_n - half_h, span + 2 * half_h, b)
    shift = offs - half_n - held[1]
    if held[0] == tp and 0 <= shift <= 2 * half_h:
        ma[:band], sa[:band] = mb[shift : shift + band], sb[shift : shift + band]
        ma2[:band], sa2[:band] = mb2[shift : shift + band], sb2[shift : shift + band]
    else:
        _window_moments(a, band, n, ma, sa)
        _window_moments(a[c0:], band, m, ma2, sa2)
    _window_moments(b, band + 2 * half_h, n, mb, sb)
    _window_moments(b[c0:], band + 2 * half_h, m, mb2, sb2)
    held[0], held[1] = t, offs - half_n - half_h
    _sliding_products(a, b, band, n, n_shift, sab)
    _sliding_products(a[c0:], b[c0:], band, m, n_shift, sab2)
    inv_n = 1.0 / n
    inv_m = 1.0 / m
    for i in range(band):
        # the correlations of a state on vectors, then their best (a scalar loop)
        m_i, s_i = ma2[i], sa2[i]
        products, means, scales = sab2[i], mb2[i : i + n_shift], sb2[i : i + n_shift]
        for j in range(n_shift):
            rho[j] = (products[j] * inv_m - m_i * means[j]) * s_i * scales[j]
        best = 0.0
        for j in range(n_shift):
            best = max(best, rho[j])
        local[i] = min(best, 1.0)
        m_i, s_i = ma[i], sa[i]
        products, means, scales = sab[i], mb[i : i + n_shift], sb[i : i + n_shift]
        for j in range(n_shift):
            rho[j] = min(max((products[j] * inv_n - m_i * means[j]) * s_i * scales[j], -1.0), 1.0)
        top = -1.0
        for j in range(n_shift):
            top = max(top, rho[j])
        for j in range(n_shift):
            out[j, i] = top - rho[j]
        coherence[i] = min(max(top, 0.0), 1.0)


@njit(cache=True, nogil=True)
def _stored_step(data, tp, t, offs, memo, bufs, sizes):
    """Slot of ``memo`` (see :func:`_memo`) holding the dissimilarity of the step from trace
    ``tp`` to ``t`` with the band from row ``offs``, computed now if it is not stored, and the
    band's first column in it."""
    memo_trace, memo_offs, memo_dis, memo_coh, memo_lcoh = memo
    half_n, half_h, half_l, stored = sizes
    slot = t % memo_trace.size
    d = offs - memo_offs[slot] + MEMO_MARGIN
    if memo_trace[slot] != t or not 0 <= d <= 2 * MEMO_MARGIN:
        _dissimilarity(data, tp, t, offs - MEMO_MARGIN, stored, half_n, half_h, half_l, bufs,
                       memo_dis[slot], memo_coh[slot], memo_lcoh[slot])  # fmt: skip
        memo_trace[slot] = t
        memo_offs[slot] = offs
        d = MEMO_MARGIN
    return slot, d


@njit(cache=True, nogil=True)
def _best_shift(dis, i, half_h):
    """Shift (rows, sub-sample) of best correlation of band state ``i`` of a step's
    dissimilarity ``dis`` (``[shift, state]``, see :func:`_dissimilarity`): the first shift
    where it is 0, refined by a parabola through it and its neighbours."""
    n_shift = dis.shape[0]
    jt = 0
    while dis[jt, i] != 0.0:
        jt += 1
    frac = 0.0
    if 0 < jt < n_shift - 1:
        below, above = float(dis[jt - 1, i]), float(dis[jt + 1, i])
        if below + above > 0.0:
            frac = min(max(0.5 * (below - above) / (below + above), -0.5), 0.5)
    return jt - half_h + frac


@njit(cache=True, nogil=True)
def _add_prior(row, offs, target, weight):
    """Add ``weight * |offs + i - target|`` to every reachable state ``i`` of ``row`` (the
    position prior, see :func:`_chunk`); the cheapest state after it."""
    best = -1
    for i in range(row.size):
        if row[i] == _INF:
            continue
        row[i] += weight * abs(offs + i - target)
        if best < 0 or row[i] < row[best]:
            best = i
    return best


@njit(cache=True, nogil=True)
def _chunk(
    data,
    t0,
    step,
    n_steps,
    r0,
    pin_steps,
    pin_row,
    lo,
    hi,
    n,
    h,
    p,
    polarity,
    amp,
    guide,
    prior_row,
    prior_weight,
    rows,
    cost,
    margin,
    coherence,
    slope,
    memo,
):
    """Viterbi path over traces ``t0, t0 + step, ...`` (``n_steps`` steps) from row ``r0``.

    ``pin_steps >= 0`` means the path must reach row ``pin_row`` ``pin_steps`` steps after
    ``t0`` (the band is kept inside the cone of rows from which it can). Writes, per step ``k``,
    ``rows[k]``, ``cost[k]`` (cost of the step into it), ``margin[k]`` and ``coherence[k]``
    (see :class:`Path`). ``prior_row`` and ``prior_weight`` (per trace, or empty for none): the
    position prior, ``prior_weight * |r - prior_row| / (H/2)`` added to the path's cost at each
    state (not to the step's ``cost``). Returns the number of steps done (``n_steps`` unless
    barriers closed the band). ``memo`` (see :func:`_memo`) holds the dissimilarity of steps
    computed before (by the previous chunk or the first pass), reused where the band of a trace
    lies within :data:`MEMO_MARGIN` rows of the band stored (the values of a row are those a new
    computation would give, to rounding).
    """
    half_n = n // 2
    half_h = h // 2
    width = BAND_HALF_WIDTH * half_h
    band = 2 * width + 1
    n_shift = h + 1
    acc = np.full((n_steps + 1, band), _INF)
    back = np.zeros((n_steps + 1, band), dtype=np.int16)
    local = np.full((n_steps + 1, band), _INF)
    coh_in = np.zeros((n_steps + 1, band))
    offs = np.empty(n_steps + 1, dtype=np.int64)
    deficit = np.empty(band)
    trust = np.empty(band)
    best_j = np.empty(band, dtype=np.int64)
    before = np.empty(band)
    reach_cost = np.empty(band)
    memo_dis, memo_coh, memo_lcoh = memo[2:]
    # penalty[m]: cost of a step deviating by m - 2 H/2 rows from the guide's drift
    deviation = np.abs(np.arange(4 * half_h + 1) - 2 * half_h)
    fast = np.maximum(deviation - p // 2, 0) / half_h
    penalty = SHIFT_WEIGHT * deviation / half_h + JUMP_WEIGHT * fast * fast
    stored = band + 2 * MEMO_MARGIN
    span = stored + 2 * half_n
    half_l = max(min(half_n // LOCAL_DIVISOR, half_n), 1)
    bufs = (np.empty(span), np.empty(span + h), np.empty(stored), np.empty(stored),
            np.empty(stored + h), np.empty(stored + h), np.empty((stored, n_shift)),
            np.empty(stored), np.empty(stored), np.empty(stored + h), np.empty(stored + h),
            np.empty((stored, n_shift)), np.empty(n_shift), np.full(2, -1))  # fmt: skip
    sizes = (half_n, half_h, half_l, stored)
    with_prior = prior_weight.size > 0
    offs[0] = r0 - width
    acc[0, width] = 0.0
    done = 0
    best_prev = width
    for k in range(1, n_steps + 1):
        tp = t0 + step * (k - 1)
        t = tp + step
        drift = min(max(guide[t] - guide[tp], -half_h), half_h)
        centre = offs[k - 1] + best_prev + drift
        reach = half_h * (pin_steps - k)
        if pin_steps >= 0:
            centre = min(max(centre, pin_row - reach), pin_row + reach)
        offs[k] = centre - width
        delta = offs[k] - offs[k - 1]
        slot, d = _stored_step(data, tp, t, offs[k - 1], memo, bufs, sizes)
        dis = memo_dis[slot]
        coh = memo_coh[slot, d : d + band]
        lcoh = memo_lcoh[slot, d : d + band]
        _peak_cost(data[t], offs[k], band, polarity, amp, deficit)
        clear = 0.0
        for ip in range(band):
            clear = max(clear, lcoh[ip])
        for ip in range(band):
            trust[ip] = coh[ip] * clear
        row = acc[k]
        choice = back[k]
        pen0 = half_h - drift
        for i in range(band):
            deficit[i] *= PEAK_WEIGHT
            best_j[i] = half_h
            before[i] = acc[k - 1, i]
            reach_cost[i] = _INF
        # state ip reaches i = ip + j - delta - H/2 with shift index j in 0..H: for each j, all
        # predecessors at once; a tie keeps the lowest predecessor (the last j to reach i)
        for j in range(n_shift):
            to = j - delta - half_h
            ip0, ip1 = max(0, -to), min(band, band - to)
            if ip1 <= ip0:
                continue
            start = before[ip0:ip1]
            w = trust[ip0:ip1]
            step_dis = dis[j, d + ip0 : d + ip1]
            peak = deficit[ip0 + to : ip1 + to]
            reached = reach_cost[ip0 + to : ip1 + to]
            reached_j = best_j[ip0 + to : ip1 + to]
            pen = penalty[pen0 + j]
            for q in range(ip1 - ip0):
                v = start[q] + w[q] * (step_dis[q] + peak[q]) + pen
                old = reached[q]
                better = v <= old
                reached[q] = v if better else old
                reached_j[q] = j if better else reached_j[q]
        for i in range(band):
            row[i] = reach_cost[i]
            choice[i] = best_j[i] - half_h
        best_now = -1
        for i in range(band):
            r = offs[k] + i
            blocked = r < lo[t] or r > hi[t]
            if pin_steps >= 0 and abs(r - pin_row) > reach:
                blocked = True
            if blocked or row[i] == _INF:
                row[i] = _INF
                continue
            ip = i + delta - choice[i]
            local[k, i] = row[i] - acc[k - 1, ip]
            coh_in[k, i] = coh[ip]
            if best_now < 0 or row[i] < row[best_now]:
                best_now = i
        if best_now < 0:
            break
        if with_prior and prior_weight[t] > 0.0:
            best_now = _add_prior(row, offs[k], prior_row[t], prior_weight[t] / half_h)
        best_prev = best_now
        done = k
    i = best_prev
    if pin_steps == done:
        i = pin_row - offs[done]
    for k in range(done, -1, -1):
        rows[k] = offs[k] + i
        if k == 0:
            break
        ip = rows[k] - back[k, i] - offs[k - 1]
        cost[k] = local[k, i]
        coherence[k] = coh_in[k, i]
        # the slope of the step from the memo (computed again where a ring of few slots lost it)
        tp = t0 + step * (k - 1)
        slot, d = _stored_step(data, tp, tp + step, offs[k - 1], memo, bufs, sizes)
        slope[k] = _best_shift(memo_dis[slot], d + ip, half_h)
        alt = _INF
        for m in range(band):
            if abs(m - i) > p and local[k, m] < alt:
                alt = local[k, m]
        margin[k] = min(max(alt - local[k, i], 0.0), 1.0)
        i = ip
    return done


def _segment(
    data,
    t0,
    step,
    n_steps,
    r0,
    end_row,
    lo,
    hi,
    windows,
    polarity,
    amp,
    prior,
    guide,
    out,
    memo,
    ready=None,
    committed=None,
) -> int:
    """Run :func:`_chunk` with a receding horizon over one segment.

    Each chunk looks ``HORIZON`` traces ahead and commits its first ``COMMIT`` traces, so a noisy
    stretch shorter than the look-ahead is bridged while the noise accumulated along two parallel
    reflectors (which grows without bound along a long free-ended path) never decides between
    them. After each chunk the reference amplitude ``amp`` is re-estimated along the committed
    path, so that a layer fading slowly along track keeps its own reference instead of losing to
    a stronger neighbour. ``prior``: the position prior's rows and weights per trace (see
    :func:`_chunk`; empty arrays for none). ``out`` holds the per-trace ``path``, ``cost``,
    ``margin`` and ``coherence`` arrays to fill. ``ready(k)``, if given, is called before a
    chunk that needs the guide up to step ``k``; ``committed(k)`` after each chunk, with the
    steps committed so far. Returns the number of steps done.
    """
    k0, row = 0, r0
    while True:
        todo = n_steps - k0
        n_chunk = min(HORIZON, todo)
        if ready is not None:
            ready(k0 + n_chunk)
        rows = np.full(n_chunk + 1, -1, dtype=np.int64)
        per_step = [np.full(n_chunk + 1, np.nan) for _ in range(4)]
        pin_steps = todo if end_row >= 0 else -1
        start = t0 + step * k0
        done = _chunk(data, start, step, n_chunk, row, pin_steps, end_row, lo, hi, *windows,
                     polarity, amp, guide, *prior, rows, *per_step, memo)  # fmt: skip
        keep = done if done < n_chunk or n_chunk == todo else COMMIT
        first = 1 if k0 else 0
        idx = start + step * np.arange(first, keep + 1)
        for target, values in zip(out, [rows, *per_step]):
            target[idx] = values[first : keep + 1]
        amp = _path_reference(data, idx, rows[first : keep + 1], polarity, amp)
        k0 += keep
        row = int(rows[keep])
        if committed is not None:
            committed(k0)
        if done < n_chunk or k0 == n_steps:
            return k0


def _memo(n_traces: int, h: int, budget: int = MEMO_BYTES) -> tuple[np.ndarray, ...]:
    """Store of the dissimilarity outputs of a segment's steps, for both passes of
    :func:`trace_path`: per slot ``trace % slots``, the trace, the band's first row, ``out``,
    ``coherence`` and ``local`` of :func:`_dissimilarity` over the band and
    :data:`MEMO_MARGIN` rows on each side (trace -1: empty). ``n_traces`` slots (one per trace
    of a segment, or a ring, see :func:`_trace_plan`), up to ``budget`` bytes (pages are only
    touched for the slots used); fewer slots only mean fewer reuses (a slot holding another
    trace is computed again)."""
    stored = 2 * BAND_HALF_WIDTH * (h // 2) + 1 + 2 * MEMO_MARGIN
    slot_bytes = 4 * stored * (h + 1) + 8 * (2 * stored + 2)
    slots = max(1, min(n_traces, budget // slot_bytes))
    empty = np.full(slots, -1, dtype=np.int64)
    per_row = [np.empty((slots, stored)) for _ in range(2)]
    return (empty, empty.copy(), np.empty((slots, h + 1, stored), dtype=np.float32), *per_row)


@njit(cache=True, nogil=True)
def _path_reference(data, traces, rows, polarity, previous):
    """``REFERENCE_FRACTION`` of the median amplitude along a path (``previous`` if the
    median is not above 0)."""
    values = np.empty(traces.size)
    for i in range(traces.size):
        values[i] = polarity * data[traces[i], rows[i]]
    median = np.median(values) if values.size else 0.0
    return REFERENCE_FRACTION * median if median > 0.0 else previous


def _anchor_amplitude(data: np.ndarray, trace: int, row: int, half_n: int, polarity: int) -> float:
    """Reference amplitude ``a`` of the peak cost: ``REFERENCE_FRACTION`` of the anchor's
    amplitude, or, where that is not above 0, the RMS of the anchor's search window."""
    value = polarity * float(data[trace, row])
    if value > 0.0:
        return REFERENCE_FRACTION * value
    window = data[trace, max(row - half_n, 0) : row + half_n]
    rms = float(np.sqrt(np.mean(window**2)))
    return rms if rms > 0.0 else 1.0


GUIDE_SIGMA = 10.0
"""Gaussian width (traces) over which the guide averages the local slope of the first path."""

GUIDE_RADIUS = int(4 * GUIDE_SIGMA + 0.5)
"""Traces on each side over which that average reaches."""

GUIDE_COHERENCE = 0.8
"""Step coherence from which a step's slope counts fully in the guide (less: weight falls
as the square of the excess over 0.5)."""

PIPELINE_STEPS = 4 * HORIZON
"""Paths of at least this many steps run each pass of each segment in a thread of its own, the
second passes a few chunks behind the first (the results are the same as one after the other)."""

RING_SLOTS = 16 * HORIZON
"""Slots of the memo of a segment of such a path (a ring, slot ``trace % slots``; about 9 MB for
H = 20): its first pass stays at most this many steps ahead of its second pass
(:class:`_MemoRoom`), so that the memo stays small and in cache, and is not paged in afresh for
every trace of a long file."""

_GAUSS = np.exp(-0.5 * (np.arange(-GUIDE_RADIUS, GUIDE_RADIUS + 1) / GUIDE_SIGMA) ** 2)
_GAUSS /= _GAUSS.sum()


@dataclass
class _Segment:
    """One segment of a path: from anchor ``(t0, r0)`` ``n_steps`` traces in direction ``step``,
    ending at row ``end_row`` (-1: free end); the per-trace outputs of its (second) pass."""

    t0: int
    r0: int
    step: int
    n_steps: int
    end_row: int
    outputs: tuple[np.ndarray, ...] = ()
    guide: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    guide_steps: int = 0
    measured_steps: int = 0
    guide_total: np.ndarray = field(default_factory=lambda: np.zeros(1))
    done: int = 0
    prior: tuple[np.ndarray, np.ndarray] = (_NO_PRIOR_ROWS, _NO_PRIOR_WEIGHTS)


@njit(cache=True, nogil=True)
def _smoothed_slope(slope, weight, kernel, t):
    """Average of ``slope`` (rows per trace, NaN: not measured) weighted by ``weight`` and the
    Gaussian ``kernel`` centred on trace ``t`` (normalised convolution; 0 where the weights
    sum to at most ``1e-3``)."""
    radius = kernel.size // 2
    num = 0.0
    den = 0.0
    for u in range(max(t - radius, 0), min(t + radius, slope.size - 1) + 1):
        if not np.isnan(slope[u]):
            w = weight[u] * kernel[u - t + radius]
            num += w * slope[u]
            den += w
    return num / den if den > 1e-3 else 0.0


@njit(cache=True, nogil=True)
def _integrate_guide(slope, weight, kernel, t0, step, first, last, smooth, total, rows):
    """Guide rows of steps ``first..last`` of a segment from anchor ``t0`` in direction ``step``
    (``first >= 1``, the steps before done): the smoothed slope at each trace (``smooth``, NaN
    where not yet computed) summed by trapezoids from the anchor (``total[0]``: the running
    sum)."""
    for q in range(first - 1, last + 1):
        t = t0 + step * q
        if np.isnan(smooth[t]):
            smooth[t] = _smoothed_slope(slope, weight, kernel, t)
        if q >= first:
            total[0] += step * 0.5 * (smooth[t] + smooth[t - step])
            rows[t] = round(total[0])


class _DipGuide:
    """Guides of the second passes of a path: the cumulative local layer slope of its first path.

    The first path's slope at each trace (the shift between adjacent traces where the
    correlation of their ``N``-sample windows peaks, rows per trace along increasing traces,
    sub-sample) is averaged with a Gaussian of :data:`GUIDE_SIGMA` traces weighted by the
    step's coherence (normalised convolution), so that through a noise burst the guide carries
    the slope of the coherent traces on both sides instead of a flat line: firn layers are
    nearly conformal, so even a path on a neighbouring reflector measures the right slope.
    Where nothing is coherent over several sigma the guide is flat. Each segment's guide is
    that average summed from its anchor. The segments' first passes report each chunk they
    commit (:meth:`committed`); a second pass waits (:meth:`ready`) until the slopes within
    :data:`GUIDE_RADIUS` traces of the traces it needs are measured, so it can follow a few
    chunks behind (the guide is the same as after the whole first pass).
    """

    def __init__(self, n_traces: int, plan: list[_Segment]) -> None:
        self.anchors = [seg.t0 for seg in plan]
        self.slope = np.full(n_traces, np.nan)  # along increasing traces; NaN at anchors
        self.weight = np.zeros(n_traces)
        self.smooth = np.full(n_traces, np.nan)
        self.final = np.ones(n_traces, dtype=bool)  # slope known (or never measured)
        for seg in plan:
            self.final[seg.t0 + seg.step * np.arange(1, seg.n_steps + 1)] = False
        self.final[self.anchors] = True
        self._failed = False
        self._changed = threading.Condition()

    def committed(self, seg: _Segment, measured: tuple[np.ndarray, ...], k: int) -> None:
        """The first pass of ``seg`` has committed steps ``1..k`` into ``measured`` (its
        per-trace outputs, :func:`_outputs`)."""
        first, last = seg.measured_steps + 1, k
        seg.measured_steps = k
        if seg.end_row >= 0 and last == seg.n_steps:
            last -= 1  # the end of a pinned segment is the next anchor
        ends = sorted((seg.t0 + seg.step * first, seg.t0 + seg.step * last))
        idx = slice(ends[0], ends[1] + 1) if last >= first else slice(0, 0)
        coherence = measured[3][idx]
        self.slope[idx] = seg.step * measured[4][idx]
        self.weight[idx] = np.clip((coherence - 0.5) / (GUIDE_COHERENCE - 0.5), 0.0, 1.0) ** 2
        with self._changed:
            self.final[idx] = True
            self._changed.notify_all()

    def finish(self, seg: _Segment, ok: bool) -> None:
        """The first pass of ``seg`` ended (``ok``: after its last committed chunk)."""
        with self._changed:
            self._failed |= not ok
            self.final[seg.t0 + seg.step * np.arange(1, seg.n_steps + 1)] = True
            self._changed.notify_all()

    def ready(self, seg: _Segment, k: int) -> None:
        """Wait until the guide of ``seg`` is known up to step ``k``, and make it."""
        k = min(k, seg.n_steps)
        ends = (seg.t0, seg.t0 + seg.step * k)
        lo = max(min(ends) - GUIDE_RADIUS, 0)
        hi = max(ends) + GUIDE_RADIUS + 1
        with self._changed:
            self._changed.wait_for(lambda: self._failed or bool(self.final[lo:hi].all()))
            if self._failed:
                raise RuntimeError("a first pass of the path failed")
        done = seg.guide_steps
        if k > done:
            _integrate_guide(self.slope, self.weight, _GAUSS, seg.t0, seg.step, done + 1, k,
                             self.smooth, seg.guide_total, seg.guide)  # fmt: skip
            seg.guide_steps = k


class _MemoRoom:
    """Keeps the first pass of a segment at most its memo's ``slots`` steps ahead of the second
    pass reading the memo (a ring, see :data:`RING_SLOTS`), so that the second pass reads every
    step the first pass stored (and gives the picks of one pass after the other)."""

    def __init__(self, slots: int) -> None:
        self.slots = slots
        self.read = 0  # steps the second pass has committed (it reads none of them again)
        self._changed = threading.Condition()

    def wait(self, k: int) -> None:
        """Before the first pass stores steps up to ``k``: wait until their slots are read."""
        if k - self.slots <= self.read:
            return
        with self._changed:
            self._changed.wait_for(lambda: k - self.slots <= self.read)

    def done(self, k: int) -> None:
        """The second pass has committed steps ``1..k`` (or ended: ``k`` past the last step)."""
        with self._changed:
            self.read = k
            self._changed.notify_all()


def _plan(anchors: list[tuple[int, int]], first: int, last: int) -> list[_Segment]:
    """The segments of a path: backward from the first anchor, between consecutive anchors
    (pinned at both ends), forward from the last anchor."""
    plan = [_Segment(*anchors[0], -1, anchors[0][0] - first, -1)]
    plan += [_Segment(*a, 1, b[0] - a[0], b[1]) for a, b in zip(anchors[:-1], anchors[1:])]
    plan.append(_Segment(*anchors[-1], 1, last - anchors[-1][0], -1))
    return plan


def _outputs(n_traces: int) -> tuple[np.ndarray, ...]:
    """Per-trace ``path``, ``cost``, ``margin``, ``coherence`` and ``slope`` of a pass."""
    path = np.full(n_traces, -1, dtype=np.int64)
    return (path, *(np.full(n_traces, np.nan) for _ in range(4)))


def _segment_args(seg, data, lo, hi, windows, polarity):
    """The leading arguments of :func:`_segment` for ``seg`` (with its anchor's amplitude and
    its position prior)."""
    amp = _anchor_amplitude(data, seg.t0, seg.r0, windows[0] // 2, polarity)
    return (data, seg.t0, seg.step, seg.n_steps, seg.r0, seg.end_row, lo, hi, windows, polarity,
            amp, seg.prior)  # fmt: skip


def _first_pass(seg, args, dip, memo, room=None):
    """Trace ``seg`` with a flat guide, reporting each committed chunk to ``dip`` (and waiting
    for ``room`` in the memo, if given, before each chunk)."""
    measured = _outputs(args[0].shape[0])
    ok = False
    try:
        _segment(*args, np.zeros(args[0].shape[0], dtype=np.int64), measured, memo,
                 ready=None if room is None else room.wait,
                 committed=lambda k: dip.committed(seg, measured, k))  # fmt: skip
        ok = True
    finally:
        dip.finish(seg, ok)


def _second_pass(seg, args, dip, memo, room=None):
    """Trace ``seg`` along its guide (``dip``: made as the first passes go, else given),
    reporting each committed chunk to ``room``, if given."""
    seg.outputs = _outputs(args[0].shape[0])
    ready = None if dip is None else (lambda k: dip.ready(seg, k))
    try:
        seg.done = _segment(*args, seg.guide, seg.outputs, memo, ready=ready,
                            committed=None if room is None else room.done)  # fmt: skip
    finally:
        if room is not None:
            room.done(seg.n_steps + room.slots)


def _trace_plan(data, plan, lo, hi, windows, polarity, guide, memo_bytes):
    """Trace the segments of ``plan`` (see :func:`trace_path`), each with a memo of its own:
    with ``guide`` given (int64 rows per trace) in one pass, else a first pass with a flat guide
    measures the slope for the second (:class:`_DipGuide`). Long paths run in threads (the
    compiled loops release the GIL): every first pass, and every second pass beside them."""
    n_traces = data.shape[0]
    total = sum(max(seg.n_steps, 1) for seg in plan)
    # a ring of slots per segment where one pass reads only its chunk's steps again, or where
    # a second pass reads beside its first pass (threads, _MemoRoom); a slot per step where a
    # second pass follows the whole first pass
    cap = RING_SLOTS if total >= PIPELINE_STEPS or guide is not None else n_traces
    slots = [min(seg.n_steps, cap) + 1 for seg in plan]
    memos = [_memo(k, windows[1], memo_bytes * k // sum(slots)) for k in slots]
    args = [_segment_args(seg, data, lo, hi, windows, polarity) for seg in plan]
    dip = None if guide is not None else _DipGuide(n_traces, plan)
    for seg in plan:
        seg.guide = guide if guide is not None else np.zeros(n_traces, dtype=np.int64)
    # threads only where the memo holds every slot asked for (else a first pass could
    # overwrite a step before the second pass reads it)
    pipelined = total >= PIPELINE_STEPS and all(
        memo[0].size >= k - 1 for k, memo in zip(slots, memos)
    )
    rooms = [_MemoRoom(memo[0].size) if pipelined and dip else None for memo in memos]
    passes = list(zip(plan, args, memos, rooms))
    jobs = [] if dip is None else [partial(_first_pass, s, a, dip, m, r) for s, a, m, r in passes]
    jobs += [partial(_second_pass, s, a, dip, m, r) for s, a, m, r in passes]
    if not pipelined:
        for job in jobs:
            job()
        return
    with ThreadPoolExecutor(max_workers=len(jobs)) as pool:
        running = [pool.submit(job) for job in jobs]
        for future in running:
            future.result()


def _joined(
    plan: list[_Segment], n_traces: int, given: np.ndarray | None
) -> tuple[tuple[np.ndarray, ...], np.ndarray]:
    """The outputs of all segments in per-trace arrays, and the guide: ``given``, or the
    segments' guides joined into one curve (each shifted to continue the previous one at
    their common anchor)."""
    outputs = _outputs(n_traces)
    guide = np.zeros(n_traces, dtype=np.int64) if given is None else given
    offset = 0
    for seg in plan:
        idx = seg.t0 + seg.step * np.arange(seg.done + 1)
        for target, values in zip(outputs, seg.outputs):
            target[idx] = values[idx]
        if given is None:
            guide[idx] = seg.guide[idx] + (offset if seg.step > 0 else 0)
            offset = int(guide[idx[-1]]) if seg.step > 0 else offset
    return outputs, guide


def trace_path(
    data: np.ndarray,
    seed: tuple[int, int],
    pins: list[tuple[int, int]],
    n: int,
    h: int,
    p: int,
    first: int,
    last: int,
    polarity: int,
    lo: np.ndarray,
    hi: np.ndarray,
    snap: bool = True,
    guide: np.ndarray | None = None,
    prior: tuple[np.ndarray, np.ndarray] | None = None,
) -> Path:
    """Global path through ``seed`` and ``pins`` over traces ``first..last``.

    Parameters
    ----------
    data
        float64 ``[trace, sample]`` (trace-major) amplitudes.
    seed, pins
        (trace, row) anchors; pins must lie on different traces from each other and the seed.
    n, h, p
        Search, shift and peak windows (samples, even).
    first, last
        Trace range (inclusive).
    polarity
        1 for maxima, -1 for minima.
    lo, hi
        int64 ``[n_traces]`` lowest and highest allowed row per trace (barriers).
    snap
        Move each anchor to its local peak (else the anchors are used as given; they must lie
        within ``lo..hi``).
    guide
        int64 ``[n_traces]`` guide rows (only their differences between adjacent traces
        count), e.g. the slope of a layer stack; default: measured on a first path
        (:class:`_DipGuide`).
    prior
        Position prior: int64 target rows and float weights ``[n_traces]`` (weight 0: none),
        adding ``weight * |r - target| / (H/2)`` to the cost of the path at row ``r`` of each
        trace (in units of the shift penalty: a weight of 1 prices being ``H/2`` rows off the
        target as a step of ``H/2`` rows), e.g. the layer's position carried across a noise
        burst by the stack (:func:`alps_app.picking.joint_tracing.bridge_prior`).

    Raises
    ------
    ALPSParameterError
        If two anchors share a trace or consecutive anchors are further apart than ``H/2`` rows
        per trace.
    """
    n_traces = data.shape[0]
    half_p = p // 2
    anchors = sorted(
        (t, int(_local_peak(data[t], r, half_p, lo[t], hi[t], polarity) if snap else r))
        for t, r in [seed, *pins]
    )
    traces = [t for t, _ in anchors]
    if len(set(traces)) != len(traces):
        raise ALPSParameterError("the seed and the extra seeds must lie on different traces")
    for (ta, ra), (tb, rb) in zip(anchors[:-1], anchors[1:]):
        if abs(rb - ra) > (h // 2) * (tb - ta):
            raise ALPSParameterError(
                f"pinned points (trace {ta}, row {ra}) and (trace {tb}, row {rb}) are more than "
                f"H/2 = {h // 2} rows per trace apart"
            )
    plan = _plan(anchors, first, last)
    if prior is not None:
        for seg in plan:
            seg.prior = (np.asarray(prior[0], np.int64), np.asarray(prior[1], np.float64))
    _trace_plan(data, plan, lo, hi, (n, h, p), polarity, guide, MEMO_BYTES)
    (path, cost, margin, coherence, _), guide = _joined(plan, n_traces, guide)
    stopped = [seg.done < seg.n_steps for seg in plan]
    notes = [
        f"barriers close the band after trace {seg.t0 + seg.step * seg.done}: the path stops there"
        for seg in plan
        if seg.done < seg.n_steps
    ]
    picks = _snap(data, path, half_p, lo, hi, polarity)
    incoherent = coherence < SNAP_COHERENCE
    picks[incoherent] = path[incoherent]
    deviation = _deviation(path, guide, anchors)
    for t, r in anchors:
        picks[t], cost[t], margin[t], coherence[t] = r, np.nan, np.nan, np.nan
    return Path(
        picks=picks,
        cost=cost,
        margin=margin,
        coherence=coherence,
        forward_stopped=any(stopped[1:]),
        backward_stopped=stopped[0],
        warnings=tuple(notes),
        deviation=deviation,
        anchors=tuple(t for t, _ in anchors),
    )


def _deviation(path: np.ndarray, guide: np.ndarray, anchors: list[tuple[int, int]]) -> np.ndarray:
    """Per step, the path's move beyond the guide's drift, away from the segment's anchor."""
    off = np.where(path >= 0, path - guide, 0).astype(float)
    out = np.full(path.size, np.nan)
    out[1:] = off[1:] - off[:-1]  # forward steps: from t - 1 to t
    t0 = anchors[0][0]
    out[:t0] = off[:t0] - off[1 : t0 + 1]  # backward steps: from t + 1 to t
    out[path < 0] = np.nan
    return out


@njit(cache=True, nogil=True)
def _snap_kernel(data, path, half_p, lo, hi, polarity, out):
    for t in range(path.size):
        if path[t] >= 0:
            out[t] = _local_peak(data[t], path[t], half_p, lo[t], hi[t], polarity)


def snap_row(trace: np.ndarray, row: int, half_p: int, lo: int, hi: int, polarity: int) -> int:
    """Row of the extremum of ``polarity * trace`` within ``row +- P/2`` and ``lo..hi``."""
    return int(_local_peak(trace, row, half_p, lo, hi, polarity))


def _snap(data, path, half_p, lo, hi, polarity):
    """Move every path row to the raw trace's extremum within ``P/2`` rows (barriers kept)."""
    out = np.full(path.size, -1, dtype=np.int64)
    _snap_kernel(data, path, half_p, lo, hi, polarity, out)
    return out
