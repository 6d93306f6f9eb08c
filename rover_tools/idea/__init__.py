"""IDeA: incipient-immobilization detection for a four-wheel rover (thesis chapter 7).

A bank of first-order hypotheses of how each wheel's torque and speed drive the rover speed
(:mod:`~rover_tools.idea.bank`) is tracked by one scalar Kalman filter per wheel and
hypothesis (:mod:`~rover_tools.idea.filterbank`); the probabilities of nominal versus
immobilizing hypotheses are combined over wheel pairs into a flag
(:mod:`~rover_tools.idea.detector`). :func:`replay` runs it over a whole log,
:class:`Detector` one sample at a time; :mod:`~rover_tools.idea.identify` fits new
hypotheses from log segments.
"""

from rover_tools.idea.bank import HypothesisBank, default_bank, load_bank, save_bank
from rover_tools.idea.detector import PAIRS, Detector, DetectorOutput, DetectorSettings
from rover_tools.idea.metrics import EventMetrics, event_metrics, summarize
from rover_tools.idea.replay import Detection, Replay, replay
from rover_tools.logio import read_log as load_log

__all__ = [
    "PAIRS",
    "Detection",
    "Detector",
    "DetectorOutput",
    "DetectorSettings",
    "EventMetrics",
    "HypothesisBank",
    "Replay",
    "default_bank",
    "event_metrics",
    "load_bank",
    "load_log",
    "replay",
    "save_bank",
    "summarize",
]
