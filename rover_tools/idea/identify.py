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

Constraints (the default): every model is stable or an integrator, ``0 < phi <= 1``, and keeps
the Gamma signs of its group in the published bank (:data:`GROUP_BOUNDS`): nominal mobility
speeds the rover up with torque and wheel speed (``gamma[0] > 0``, ``gamma[1] > 0``); in an
immobilization more torque goes with less speed (``gamma[0] < 0``). The output-error refinement
is then a bounded least-squares problem. Unconstrained, 8 of 27 nominal and 9 of 21
immobilization models of the nine site-1 events had ``phi > 1`` and the sign of ``gamma[0]`` no
longer separated the groups.

Segments are given by hand (``GROUP:START:STOP``, :func:`parse_segments`) or chosen from the
log's annotations by :func:`auto_segments`.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from alps_app.progress import Task, ensure_task
from rover_tools.errors import ParameterError
from rover_tools.idea.bank import IMMOBILIZATION, NOMINAL, HypothesisBank
from rover_tools.logs import WHEELS, RoverLog

_BOUND = re.compile(
    r"^\s*(?:(?P<event>[A-Za-z_]\w*)\s*(?P<offset>[+-]\s*\d+)?|(?P<index>-?\d+))\s*$"
)


POSITIVE = 1e-6
"""Smallest magnitude of a constrained coefficient: ``phi`` and the signed Gammas stay at least
this far from zero, so that the sign pattern holds strictly."""

GROUP_BOUNDS = {
    NOMINAL: ((POSITIVE, POSITIVE, POSITIVE), (1.0, np.inf, np.inf)),
    IMMOBILIZATION: ((POSITIVE, -np.inf, -np.inf), (1.0, -POSITIVE, np.inf)),
}
"""Bounds ``(lower, upper)`` on ``(phi, gamma[0], gamma[1])`` of each group's models."""

AUTO_RAMP_FRACTION = 0.9
"""Fraction of the cruise speed that ends the nominal ramp of :func:`auto_segments`."""

AUTO_STEADY_SAMPLES = 50
"""Samples of steady cruise after the ramp in the nominal segment of :func:`auto_segments`."""


@dataclass(frozen=True)
class Segment:
    """A slice of samples ``[start, stop)`` of a log, identified as one hypothesis group.

    ``mean_wheels``: one model from the mean torque and wheel speed of the four wheels instead
    of one model per wheel.
    """

    group: str
    start: int
    stop: int
    mean_wheels: bool = False


def auto_segments(log: RoverLog) -> list[Segment]:
    """The identification segments of a log from its ``start`` and ``stop`` annotations.

    The rule (the segments of thesis section 7.2: a nominal ramp to steady state, and the
    loss of mobility before the stop):

    * nominal: from the first sample through the ramp, up to the first sample where the speed
      reaches :data:`AUTO_RAMP_FRACTION` of the cruise speed (the median speed before
      ``start`` of the samples faster than 0.3 m/s), and :data:`AUTO_STEADY_SAMPLES` samples of
      cruise after it, ending at ``start`` at the latest; one model per wheel;
    * immobilization: ``start`` through ``stop`` (inclusive), one model of the four wheels'
      mean torque and speed (one hypothesis per event, as the published bank's nine).

    Raises
    ------
    ParameterError
        When the log lacks ``start`` or ``stop``, or never moves before ``start``.
    """
    missing = [k for k in ("start", "stop") if k not in log.events]
    if missing:
        raise ParameterError(
            f"{log.source or 'log'}: --segments auto needs the annotations start and stop "
            f"(missing: {', '.join(missing)})"
        )
    start, stop = log.events["start"], log.events["stop"]
    before = log.v_x[:start]
    moving = before[before > 0.3]
    if start < 4 or moving.size == 0 or not 0 < start < stop < log.n_samples:
        raise ParameterError(
            f"{log.source or 'log'}: no nominal drive before start={start} (stop={stop})"
        )
    ramp = int(np.argmax(before >= AUTO_RAMP_FRACTION * np.median(moving)))
    end = max(min(start, ramp + AUTO_STEADY_SAMPLES), 4)
    return [
        Segment(NOMINAL, 0, end),
        Segment(IMMOBILIZATION, start, stop + 1, mean_wheels=True),
    ]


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
    deviation, error = measured - measured.mean(), measured - simulated
    scale = max(float(np.max(np.abs(deviation))), float(np.max(np.abs(error))))
    if not (math.isfinite(scale) and scale > 0):
        return float("nan")
    spread = np.linalg.norm(deviation / scale)  # scaled: no overflow for speeds of 1e300
    if spread == 0:
        return float("nan")
    return float(100.0 * (1.0 - np.linalg.norm(error / scale) / spread))


def fit_first_order(
    v_x: np.ndarray, inputs: np.ndarray, refine: bool = True, group: str | None = None
) -> FirstOrderFit:
    """Fit one first-order model to a segment.

    Parameters
    ----------
    v_x
        Measured speed over the segment, m/s, shape ``(n,)``, ``n >= 4``.
    inputs
        Torque [Nm] and wheel speed [rad/s], shape ``(n, 2)``.
    refine
        Refine the least-squares estimate by output-error minimisation.
    group
        Constrain the model to the bounds of this group (:data:`GROUP_BOUNDS`); None fits
        without constraints.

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

    def output_error(params: np.ndarray) -> np.ndarray:
        return simulate(params[0], params[1:], v_x[0], inputs) - v_x

    with np.errstate(all="ignore"):  # overflow is judged below, on the result
        try:
            theta = np.linalg.lstsq(regressors, v_x[1:], rcond=None)[0]
            if group is not None:
                lower, upper = (np.array(b, dtype=float) for b in GROUP_BOUNDS[group])
                inside = np.clip(theta, lower, upper)
                margin = 1e-3 * np.maximum(np.abs(inside), 1e-3)
                theta = np.minimum(np.maximum(inside, lower + margin), upper - margin)
                theta = least_squares(output_error, theta, bounds=(lower, upper), method="trf").x
            elif refine:
                theta = least_squares(output_error, theta, method="lm").x
            simulated = simulate(theta[0], theta[1:], v_x[0], inputs)
        except (np.linalg.LinAlgError, ValueError) as exc:  # SVD or residuals not finite
            raise ParameterError(f"the first-order fit failed ({exc})") from None
    if not (np.all(np.isfinite(theta)) and np.all(np.isfinite(simulated))):
        raise ParameterError(
            "the first-order fit gives no finite model (speeds or inputs of the segment out of "
            f"range: |v_x| up to {np.max(np.abs(v_x)):.3g} m/s, inputs up to "
            f"{np.max(np.abs(inputs)):.3g})"
        )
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
    constrained: bool = True,
    task: Task | None = None,
) -> HypothesisBank:
    """Identify a bank: one model per segment and wheel (or per segment on the wheels' mean),
    near-duplicates removed per group.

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
    constrained
        Fit within the bounds of each group (:data:`GROUP_BOUNDS`, always refined).
    task
        Progress (one step per log) and cancellation (:class:`alps_app.progress.Task`).
    """
    task = ensure_task(task)
    if len(logs) != len(segments):
        raise ParameterError(f"{len(logs)} logs but {len(segments)} segment lists")
    rows: dict[str, list[tuple[float, float, float, float]]] = {NOMINAL: [], IMMOBILIZATION: []}
    for n, (log, log_segments) in enumerate(zip(logs, segments)):
        task.check("identification")
        task.progress(n / len(logs), f"identifying {log.source or 'log'}")
        for seg in log_segments:
            sl = slice(seg.start, seg.stop)
            torque, speed = log.torque[sl], log.wheel_speed[sl]
            if seg.mean_wheels:
                channels = [(torque.mean(axis=1), speed.mean(axis=1))]
            else:
                channels = [(torque[:, w], speed[:, w]) for w in range(len(WHEELS))]
            for wheel_torque, wheel_speed in channels:
                try:
                    fit = fit_first_order(
                        log.v_x[sl],
                        np.column_stack((wheel_torque, wheel_speed)),
                        refine=refine,
                        group=seg.group if constrained else None,
                    )
                except ParameterError as exc:
                    where = f"{log.source or 'log'}, segment {seg.group}:{seg.start}:{seg.stop}"
                    raise ParameterError(f"{where}: {exc}") from None
                rows[seg.group].append(
                    (fit.phi, float(fit.gamma[0]), float(fit.gamma[1]), fit.fit_percent)
                )
    task.progress(1.0, "identified")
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
