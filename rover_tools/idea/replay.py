"""Batch replay of the detector over a whole rover log (vectorised; same filters as streaming)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rover_tools.errors import ParameterError
from rover_tools.idea.bank import HypothesisBank, default_bank
from rover_tools.idea.detector import (
    PAIRS,
    DetectorSettings,
    armed_samples,
    flag_samples,
    onsets,
    pair_values,
    trailing_mean,
)
from rover_tools.idea.filterbank import FilterBankState, run_filter_bank
from rover_tools.idea.metrics import EventMetrics, event_metrics
from rover_tools.logs import RoverLog


@dataclass(frozen=True)
class Detection:
    """One detection: the first sample of a run of immobilization flags.

    Attributes
    ----------
    index
        0-based sample index.
    t_s
        Time, s.
    v_mps
        Ground speed at detection, m/s.
    pair
        The wheel pair with the lowest value (one of :data:`~rover_tools.idea.detector.PAIRS`).
    """

    index: int
    t_s: float
    v_mps: float
    pair: str

    def as_dict(self) -> dict:
        """JSON-ready dictionary."""
        return {"index": self.index, "t_s": self.t_s, "v_mps": self.v_mps, "pair": self.pair}


@dataclass
class Replay:
    """The detector's outputs over a log.

    Attributes
    ----------
    log, bank, settings
        What was replayed, with which hypotheses and settings.
    probability
        Posterior probability of each hypothesis, shape ``(n, 4, A)``.
    xi
        Wheel values (eq 7.14), shape ``(n, 4)``.
    pairs
        Pair values compared with the threshold (eqs 7.15-7.18, averaged if configured),
        shape ``(n, 4)`` in :data:`~rover_tools.idea.detector.PAIRS` order.
    flags
        Immobilization flag of each sample, shape ``(n,)``.
    detections
        First sample of each run of flags: every detection of the log.
    metrics
        Table 7.1 metrics of the detection that belongs to the log's immobilization, the
        others as alarms (:func:`~rover_tools.idea.metrics.event_metrics`).
    """

    log: RoverLog
    bank: HypothesisBank
    settings: DetectorSettings
    probability: np.ndarray
    xi: np.ndarray
    pairs: np.ndarray
    flags: np.ndarray
    detections: list[Detection]
    metrics: EventMetrics

    @property
    def detection_indices(self) -> list[int]:
        """0-based sample indices of the detections."""
        return [d.index for d in self.detections]

    def as_dict(self, name: str | None = None) -> dict:
        """The JSON layout of ``rover-tools idea replay`` for this log.

        ``name`` is the ``"log"`` entry (the log's path); the log's ``source`` by default.
        """
        return {
            "log": self.log.source if name is None else name,
            "n_samples": self.log.n_samples,
            "detections": [d.as_dict() for d in self.detections],
            "metrics": self.metrics.as_dict(),
        }


SAMPLE_RATE_TOLERANCE = 0.05
"""Largest relative difference between a log's and a bank's sample interval."""


def check_sample_rate(log: RoverLog, bank: HypothesisBank) -> None:
    """Refuse a log sampled at another rate than the bank's hypotheses were identified at.

    Raises
    ------
    ParameterError
        When the median sample interval of ``log`` differs from ``bank.sample_interval_s`` by
        more than :data:`SAMPLE_RATE_TOLERANCE` (banks without a recorded interval pass).
    """
    expected, actual = bank.sample_interval_s, log.sample_interval_s
    if expected is None or not np.isfinite(actual):
        return
    if abs(actual - expected) > SAMPLE_RATE_TOLERANCE * expected:
        raise ParameterError(
            f"{log.source or 'log'} is sampled every {actual:g} s but the hypothesis bank "
            f"{bank.name or ''} was identified at {expected:g} s; resample the log to "
            f"{1 / expected:g} Hz"
        )


def replay(log: RoverLog, bank: HypothesisBank | None = None, **settings: float) -> Replay:
    """Run the detector over a whole log.

    Parameters
    ----------
    log
        The rover log.
    bank
        Hypothesis bank; the published FrostyBoy bank by default.
    **settings
        Any field of :class:`~rover_tools.idea.detector.DetectorSettings`.

    Returns
    -------
    Replay
        Probabilities, ``xi``, pair values, flags, detections and table 7.1 metrics.
    """
    bank = default_bank() if bank is None else bank
    check_sample_rate(log, bank)
    s = DetectorSettings.from_kwargs(**settings)
    state = FilterBankState.initial(bank.size, s.x0, s.p0)
    result = run_filter_bank(
        bank, log.torque, log.wheel_speed, log.v_x, state, s.process_noise, s.measurement_noise
    )
    pairs = trailing_mean(pair_values(result.xi), s.average)
    flags = flag_samples(pairs, log.v_x, armed_samples(pairs, log.v_x, s), s)
    detections = [
        Detection(
            index=int(i),
            t_s=float(log.t[i]),
            v_mps=float(log.v_x[i]),
            pair=PAIRS[int(np.argmin(pairs[i]))],
        )
        for i in onsets(flags)
    ]
    return Replay(
        log=log,
        bank=bank,
        settings=s,
        probability=result.probability,
        xi=result.xi,
        pairs=pairs,
        flags=flags,
        detections=detections,
        metrics=event_metrics(log, [d.index for d in detections], flags),
    )
