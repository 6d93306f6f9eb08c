"""Hypothesis identification from log segments (thesis section 7.2).

For every chosen segment of a log (a nominal ramp to steady state, or the seconds before an
immobilization) and every wheel, a first-order model of the rover speed ``x`` [m/s] driven by
that wheel's torque and speed is fitted::

    x[s] = phi * x[s-1] + gamma[0] * T[s] + gamma[1] * omega[s]        (eqs 7.1-7.4)

(input of the same sample, as used by the detector). The fit starts from linear least squares
on the one-step equation error and can be refined by minimising the output error of the model
simulated from the segment's first speed, the criterion of prediction-error identification
with H = 1. Each model is scored with the normalised-RMSE fit of its simulated output,
``100 (1 - |x - x_sim| / |x - mean(x)|)`` [%]; near-duplicates within a group are removed and
the rest form a :class:`~rover_tools.idea.bank.HypothesisBank`.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from rover_tools.errors import ParameterError
from rover_tools.idea.bank import IMMOBILIZATION, NOMINAL, HypothesisBank
from rover_tools.logs import WHEELS, RoverLog

_BOUND = re.compile(
    r"^\s*(?:(?P<event>[A-Za-z_]\w*)\s*(?P<offset>[+-]\s*\d+)?|(?P<index>-?\d+))\s*$"
)


@dataclass(frozen=True)
class Segment:
    """A slice of samples ``[start, stop)`` of a log, identified as one hypothesis group."""

    group: str
    start: int
    stop: int


@dataclass(frozen=True)
class FirstOrderFit:
    """One identified model: ``phi`` [-], ``gamma`` (2,) and its fit [%]."""

    phi: float
    gamma: np.ndarray
    fit_percent: float


def simulate(phi: float, gamma: np.ndarray, x0: float, inputs: np.ndarray) -> np.ndarray:
    """Simulate ``x[s] = phi x[s-1] + gamma . u[s]`` from ``x[0] = x0``.

    Parameters
    ----------
    phi, gamma
        Model coefficients (``gamma`` of shape ``(2,)``).
    x0
        Speed at the first sample, m/s.
    inputs
        ``u`` of shape ``(n, 2)``: torque [Nm], wheel speed [rad/s]; ``u[0]`` is unused.

    Returns
    -------
    numpy.ndarray
        Simulated speed, shape ``(n,)``.
    """
    drive = np.asarray(inputs, dtype=float) @ np.asarray(gamma, dtype=float)
    x = np.empty(drive.shape[0])
    x[0] = x0
    for s in range(1, x.size):
        x[s] = phi * x[s - 1] + drive[s]
    return x


def fit_percent(measured: np.ndarray, simulated: np.ndarray) -> float:
    """Normalised-RMSE fit ``100 (1 - |y - y_sim| / |y - mean(y)|)``, %."""
    measured = np.asarray(measured, dtype=float)
    spread = np.linalg.norm(measured - measured.mean())
    if spread == 0:
        return float("nan")
    return float(100.0 * (1.0 - np.linalg.norm(measured - simulated) / spread))


def fit_first_order(v_x: np.ndarray, inputs: np.ndarray, refine: bool = True) -> FirstOrderFit:
    """Fit one first-order model to a segment.

    Parameters
    ----------
    v_x
        Measured speed over the segment, m/s, shape ``(n,)``, ``n >= 4``.
    inputs
        Torque [Nm] and wheel speed [rad/s], shape ``(n, 2)``.
    refine
        Refine the least-squares estimate by output-error minimisation.

    Returns
    -------
    FirstOrderFit
    """
    v_x = np.asarray(v_x, dtype=float)
    inputs = np.asarray(inputs, dtype=float)
    if v_x.ndim != 1 or inputs.shape != (v_x.size, 2) or v_x.size < 4:
        raise ParameterError("a segment needs at least 4 samples of speed and two inputs")
    if not (np.all(np.isfinite(v_x)) and np.all(np.isfinite(inputs))):
        raise ParameterError("a segment holds non-finite samples")
    regressors = np.column_stack((v_x[:-1], inputs[1:]))
    theta = np.linalg.lstsq(regressors, v_x[1:], rcond=None)[0]
    if refine:

        def output_error(params: np.ndarray) -> np.ndarray:
            return simulate(params[0], params[1:], v_x[0], inputs) - v_x

        theta = least_squares(output_error, theta, method="lm").x
    simulated = simulate(theta[0], theta[1:], v_x[0], inputs)
    return FirstOrderFit(
        phi=float(theta[0]), gamma=np.array(theta[1:]), fit_percent=fit_percent(v_x, simulated)
    )


def remove_duplicates(params: np.ndarray, tolerance: float = 0.05) -> np.ndarray:
    """Indices of the rows to keep so that no two kept rows are near-duplicates.

    Two hypotheses are duplicates when every coefficient differs by less than ``tolerance``
    times that coefficient's range over all rows (the first one is kept).

    Parameters
    ----------
    params
        ``(A, 3)`` rows of ``phi, gamma[0], gamma[1]``.
    tolerance
        Relative tolerance (0 keeps every distinct row).
    """
    params = np.asarray(params, dtype=float)
    span = np.ptp(params, axis=0) if params.shape[0] > 1 else np.ones(params.shape[1])
    scale = np.where(span > 0, span, 1.0)
    keep: list[int] = []
    for i, row in enumerate(params):
        if not any(np.all(np.abs(row - params[k]) <= tolerance * scale) for k in keep):
            keep.append(i)
    return np.array(keep, dtype=int)


def parse_segments(spec: str, log: RoverLog) -> list[Segment]:
    """Parse a segment specification against a log.

    ``spec`` is a comma-separated list of ``GROUP:START:STOP``, where ``GROUP`` is
    ``nominal`` or ``immobilization`` and ``START``/``STOP`` are 0-based sample indices (stop
    exclusive) or event names of the log with an optional offset, e.g.
    ``nominal:20:80,immobilization:start-20:stop``.
    """
    segments = []
    for item in filter(None, (s.strip() for s in spec.split(","))):
        parts = item.split(":")
        if len(parts) != 3:
            raise ParameterError(f"segment {item!r}: expected GROUP:START:STOP")
        group = {"nom": NOMINAL, "imm": IMMOBILIZATION}.get(parts[0].strip()[:3].lower())
        if group is None:
            raise ParameterError(f"segment {item!r}: group must be nominal or immobilization")
        start, stop = (_bound(p, log, item) for p in parts[1:])
        if not 0 <= start < stop <= log.n_samples:
            raise ParameterError(
                f"segment {item!r}: samples {start}:{stop} not within 0:{log.n_samples}"
            )
        segments.append(Segment(group, start, stop))
    if not segments:
        raise ParameterError("no segment given")
    return segments


def _bound(text: str, log: RoverLog, item: str) -> int:
    match = _BOUND.match(text)
    if match is None:
        raise ParameterError(f"segment {item!r}: cannot read bound {text!r}")
    if match["index"] is not None:
        return int(match["index"])
    if match["event"] not in log.events:
        raise ParameterError(
            f"segment {item!r}: no event {match['event']!r} in {log.source or 'the log'}"
        )
    offset = int(match["offset"].replace(" ", "")) if match["offset"] else 0
    return log.events[match["event"]] + offset


def identify_bank(
    logs: Sequence[RoverLog],
    segments: Sequence[Sequence[Segment]],
    refine: bool = True,
    tolerance: float = 0.05,
    name: str = "identified",
) -> HypothesisBank:
    """Identify a bank: one model per segment and wheel, near-duplicates removed per group.

    Parameters
    ----------
    logs
        The logs.
    segments
        For each log, its segments.
    refine
        Output-error refinement of each fit.
    tolerance
        Relative duplicate tolerance of :func:`remove_duplicates`.
    name
        Name of the bank.
    """
    if len(logs) != len(segments):
        raise ParameterError(f"{len(logs)} logs but {len(segments)} segment lists")
    rows: dict[str, list[tuple[float, float, float, float]]] = {NOMINAL: [], IMMOBILIZATION: []}
    for log, log_segments in zip(logs, segments):
        for seg in log_segments:
            sl = slice(seg.start, seg.stop)
            for w in range(len(WHEELS)):
                inputs = np.column_stack((log.torque[sl, w], log.wheel_speed[sl, w]))
                fit = fit_first_order(log.v_x[sl], inputs, refine=refine)
                rows[seg.group].append((fit.phi, *fit.gamma, fit.fit_percent))
    if not rows[NOMINAL] or not rows[IMMOBILIZATION]:
        raise ParameterError("a bank needs at least one nominal and one immobilization segment")
    kept = []
    for group in (NOMINAL, IMMOBILIZATION):
        table = np.array(rows[group])
        kept.append(table[remove_duplicates(table[:, :3], tolerance)])
    table = np.vstack(kept)
    sources = ", ".join(log.source or "(memory)" for log in logs)
    intervals = [log.sample_interval_s for log in logs if log.n_samples > 1]
    return HypothesisBank(
        phi=table[:, 0],
        gamma=table[:, 1:3],
        n_nominal=kept[0].shape[0],
        name=name,
        source=f"identified from {sources}",
        fit_percent=table[:, 3],
        sample_interval_s=float(np.median(intervals)) if intervals else None,
    )
