"""The bank of scalar Kalman filters of IDeA, one per wheel and hypothesis (thesis eqs 7.5-7.14).

For every wheel ``w`` and hypothesis ``a`` a scalar Kalman filter (H = 1) tracks the rover speed
with the hypothesis' model (see :mod:`rover_tools.idea.bank`). With the settings of the original
implementation, at sample ``s``::

    x-  = phi x+[s-1] + gamma . u[s]        P- = phi^2 P+[s-1] + q     (eqs 7.5, 7.6)
    K   = P- / (P- + R)                     P+ = (1/P- + 1/R)^-1       (eqs 7.7, 7.9)
    r   = z[s] - x-                         x+ = x- + K r              (eqs 7.8, 7.10)
    S   = P+ + R                                                       (posterior, cf. eq 7.11)
    log pr(z | a) = -(log(2 pi S) + r^2 / S) / 2                       (eq 7.12)

with ``u[s] = [torque, wheel speed]`` of the same sample, ``q = Lambda Q Lambda' = 0.1 * 20 *
0.1`` (m/s)^2 and ``R = 1`` (m/s)^2. The prior over hypotheses is reset to uniform at every
step, so the posterior is the softmax of the log-likelihoods over the hypotheses (eq 7.13),
computed with a log-sum-exp so that no probability underflows. Each wheel's ``xi`` is the mean
posterior probability of the nominal hypotheses minus that of the immobilization ones
(eq 7.14).

The covariance recursion does not depend on the measurements, so it is shared by the four
wheels. :func:`run_filter_bank` is the single implementation behind both the streaming
detector (one sample per call) and the batch replay (a whole log per call); it is compiled with
numba.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from rover_tools.errors import ParameterError
from rover_tools.idea.bank import HypothesisBank


@dataclass
class FilterBankState:
    """The running state of the filter bank between samples.

    Attributes
    ----------
    x
        Posterior speed estimate of every wheel and hypothesis, m/s, shape ``(4, A)``.
    p
        Posterior variance of every hypothesis, (m/s)^2, shape ``(A,)`` (the same for all
        wheels).
    """

    x: np.ndarray
    p: np.ndarray

    @classmethod
    def initial(cls, n_hypotheses: int, x0: float = 0.0, p0: float = 1.0) -> FilterBankState:
        """The state before the first sample: every estimate ``x0`` [m/s], variance ``p0``."""
        return cls(x=np.full((4, n_hypotheses), float(x0)), p=np.full(n_hypotheses, float(p0)))


@dataclass
class FilterBankResult:
    """Per-sample outputs of the filter bank over ``n`` samples.

    Attributes
    ----------
    log_likelihood
        Gaussian log-likelihood of the measured speed under each wheel's hypotheses, shape
        ``(n, 4, A)``.
    probability
        Posterior probability of each hypothesis with a uniform prior, shape ``(n, 4, A)``.
    xi
        Nominal-minus-immobilization mean probability of each wheel (eq 7.14), shape ``(n, 4)``.
    """

    log_likelihood: np.ndarray
    probability: np.ndarray
    xi: np.ndarray


@numba.njit(nogil=True, cache=True)
def _run_kernel(phi, gamma, torque, speed, z, q, r, n_nominal, x, p, loglik, prob, xi):
    n, n_wheels = torque.shape
    n_hyp = phi.shape[0]
    log_2pi = math.log(2.0 * math.pi)
    gain = np.empty(n_hyp)
    s_post = np.empty(n_hyp)
    for s in range(n):
        for a in range(n_hyp):
            p_prior = phi[a] * phi[a] * p[a] + q
            gain[a] = p_prior / (p_prior + r)
            p[a] = p_prior * r / (p_prior + r)
            s_post[a] = p[a] + r
        for w in range(n_wheels):
            top = -np.inf
            for a in range(n_hyp):
                x_prior = phi[a] * x[w, a] + gamma[a, 0] * torque[s, w] + gamma[a, 1] * speed[s, w]
                resid = z[s] - x_prior
                x[w, a] = x_prior + gain[a] * resid
                ll = -0.5 * (log_2pi + math.log(s_post[a]) + resid * resid / s_post[a])
                loglik[s, w, a] = ll
                top = max(top, ll)
            total = 0.0
            for a in range(n_hyp):
                e = math.exp(loglik[s, w, a] - top)
                prob[s, w, a] = e
                total += e
            nominal = 0.0
            immobile = 0.0
            for a in range(n_hyp):
                prob[s, w, a] /= total
                if a < n_nominal:
                    nominal += prob[s, w, a]
                else:
                    immobile += prob[s, w, a]
            xi[s, w] = nominal / n_nominal - immobile / (n_hyp - n_nominal)


def run_filter_bank(
    bank: HypothesisBank,
    torque: np.ndarray,
    wheel_speed: np.ndarray,
    v_x: np.ndarray,
    state: FilterBankState,
    process_noise: float = 0.2,
    measurement_noise: float = 1.0,
) -> FilterBankResult:
    """Run the filter bank over ``n`` samples, advancing ``state`` in place.

    Parameters
    ----------
    bank
        The hypotheses.
    torque, wheel_speed
        Wheel torques [Nm] and angular speeds [rad/s], shape ``(n, 4)``.
    v_x
        Measured longitudinal speed [m/s], shape ``(n,)``.
    state
        Filter state before the first sample; updated to the state after the last one.
    process_noise
        ``Lambda Q Lambda'`` [(m/s)^2] (0.2 in the original implementation).
    measurement_noise
        ``R`` [(m/s)^2] (1 in the original implementation).

    Returns
    -------
    FilterBankResult
        Log-likelihoods, posterior probabilities and ``xi`` of every sample.

    Raises
    ------
    ParameterError
        When the shapes disagree or a sample is not finite (a NaN would stay in the filter
        estimates for good); ``state`` is then left unchanged.
    """
    torque = np.ascontiguousarray(torque, dtype=float)
    wheel_speed = np.ascontiguousarray(wheel_speed, dtype=float)
    v_x = np.ascontiguousarray(v_x, dtype=float)
    _check_inputs(torque, wheel_speed, v_x)
    n = v_x.shape[0]
    loglik = np.empty((n, 4, bank.size))
    prob = np.empty((n, 4, bank.size))
    xi = np.empty((n, 4))
    _run_kernel(
        bank.phi,
        bank.gamma,
        torque,
        wheel_speed,
        v_x,
        float(process_noise),
        float(measurement_noise),
        bank.n_nominal,
        state.x,
        state.p,
        loglik,
        prob,
        xi,
    )
    return FilterBankResult(log_likelihood=loglik, probability=prob, xi=xi)


def _check_inputs(torque: np.ndarray, wheel_speed: np.ndarray, v_x: np.ndarray) -> None:
    """Raise :class:`ParameterError` unless the inputs are finite ``(n, 4), (n, 4), (n,)``."""
    n = v_x.shape[0] if v_x.ndim == 1 else -1
    if v_x.ndim != 1 or torque.shape != (n, 4) or wheel_speed.shape != (n, 4):
        raise ParameterError(
            f"the filter bank needs torques and wheel speeds of shape (n, 4) and speeds of shape "
            f"(n,), got {torque.shape}, {wheel_speed.shape} and {v_x.shape}"
        )
    finite = np.isfinite(v_x) & np.isfinite(torque).all(axis=1) & np.isfinite(wheel_speed).all(1)
    if not finite.all():
        first = int(np.argmin(finite))
        raise ParameterError(
            f"torques, wheel speeds and ground speed must be finite; sample {first} (0-based) "
            "is not"
        )
