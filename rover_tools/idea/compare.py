"""Comparison of an identified hypothesis bank with a reference bank (the published one).

Two parts:

* parameter distances: for every hypothesis of the identified bank, the nearest hypothesis of
  the same group in the reference bank, at the distance ``|(d phi, d gamma_0, d gamma_1) / s|``
  with ``s`` the range of each coefficient over the whole reference bank (dimensionless; 0.1
  is a tenth of the reference's spread);
* detection agreement: both banks replayed over the same logs; per log the event's detection
  of each (:func:`~rover_tools.idea.metrics.event_metrics`) and the log's final published
  detection (its last ``detect_imm*`` annotation), and how many of those each bank finds
  within :data:`AGREEMENT_SAMPLES` samples.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

from alps_app.progress import Task, ensure_task
from rover_tools.idea.bank import HypothesisBank
from rover_tools.idea.replay import replay
from rover_tools.logs import RoverLog

AGREEMENT_SAMPLES = 2
"""Largest distance, in samples, at which two detections agree."""


@dataclass(frozen=True)
class NearestHypothesis:
    """An identified hypothesis and its nearest reference hypothesis of the same group."""

    group: str
    index: int
    phi: float
    gamma: tuple[float, float]
    reference_index: int
    distance: float


@dataclass(frozen=True)
class LogAgreement:
    """The event detections of both banks in one log, and its final published detection."""

    log: str
    published: int | None
    reference: int | None
    identified: int | None


@dataclass(frozen=True)
class BankComparison:
    """Parameter distances and detection agreement of an identified and a reference bank."""

    reference_name: str
    hypotheses: tuple[NearestHypothesis, ...]
    logs: tuple[LogAgreement, ...]

    def found(self, which: str) -> int:
        """Final published detections that ``which`` (``"reference"`` or ``"identified"``)
        finds within :data:`AGREEMENT_SAMPLES` samples."""
        return sum(_close(getattr(a, which), a.published) for a in self.logs)

    @property
    def agreeing(self) -> int:
        """Logs where both banks' event detections agree within :data:`AGREEMENT_SAMPLES`."""
        return sum(_close(a.identified, a.reference) for a in self.logs)

    @property
    def n_published(self) -> int:
        """Logs with a published detection."""
        return sum(a.published is not None for a in self.logs)

    def as_dict(self) -> dict:
        """JSON-ready report."""
        return {
            "reference": self.reference_name,
            "hypotheses": [asdict(h) for h in self.hypotheses],
            "logs": [asdict(a) for a in self.logs],
            "summary": {
                "median_distance": float(np.median([h.distance for h in self.hypotheses])),
                "max_distance": float(max(h.distance for h in self.hypotheses)),
                "published_found_by_reference": self.found("reference"),
                "published_found_by_identified": self.found("identified"),
                "n_published": self.n_published,
                "logs_agreeing": self.agreeing,
                "agreement_samples": AGREEMENT_SAMPLES,
            },
        }

    def text(self) -> str:
        """A short human-readable report."""
        d = self.as_dict()["summary"]
        lines = [
            f"against {self.reference_name}: parameter distance median {d['median_distance']:.3f}"
            f", max {d['max_distance']:.3f} (in units of the reference's coefficient ranges)",
            f"final published detections within {AGREEMENT_SAMPLES} samples: identified "
            f"{d['published_found_by_identified']} of {d['n_published']}, reference "
            f"{d['published_found_by_reference']} of {d['n_published']}; the two banks agree "
            f"on {d['logs_agreeing']} of {len(self.logs)} logs",
        ]
        for a in self.logs:
            lines.append(
                f"  {a.log}: published {_text(a.published)}, reference {_text(a.reference)}, "
                f"identified {_text(a.identified)}"
            )
        return "\n".join(lines)


def _close(a: int | None, b: int | None) -> bool:
    return a is not None and b is not None and abs(a - b) <= AGREEMENT_SAMPLES


def _text(index: int | None) -> str:
    return "-" if index is None else str(index)


def final_published_detection(log: RoverLog) -> int | None:
    """The last ``detect_imm*`` annotation of a log (0-based), or None."""
    published = [v for k, v in log.events.items() if k.startswith("detect_imm")]
    return max(published) if published else None


def compare_banks(
    identified: HypothesisBank,
    reference: HypothesisBank,
    logs: Sequence[RoverLog],
    names: Sequence[str] | None = None,
    task: Task | None = None,
    **settings: float,
) -> BankComparison:
    """Compare ``identified`` with ``reference`` (see the module).

    Parameters
    ----------
    identified, reference
        The banks.
    logs
        Logs both banks are replayed over; ``names`` label them (their sources by default).
    task
        Progress (one step per log) and cancellation.
    **settings
        Detector settings of both replays.
    """
    task = ensure_task(task)
    ref = np.column_stack((reference.phi, reference.gamma))
    scale = np.ptp(ref, axis=0)
    scale = np.where(scale > 0, scale, 1.0)
    ref_groups = np.array(reference.groups)
    hypotheses = []
    for i, (group, phi, gamma) in enumerate(
        zip(identified.groups, identified.phi, identified.gamma)
    ):
        members = np.flatnonzero(ref_groups == group)
        if members.size == 0:
            members = np.arange(reference.size)
        distance = np.linalg.norm((ref[members] - [phi, *gamma]) / scale, axis=1)
        nearest = int(np.argmin(distance))
        hypotheses.append(
            NearestHypothesis(
                group=group,
                index=i,
                phi=float(phi),
                gamma=(float(gamma[0]), float(gamma[1])),
                reference_index=int(members[nearest]),
                distance=float(distance[nearest]),
            )
        )
    agreements = []
    for n, log in enumerate(logs):
        task.check("bank comparison")
        task.progress(n / max(len(logs), 1), f"replaying {log.source or 'log'}")
        agreements.append(
            LogAgreement(
                log=str(names[n]) if names is not None else log.source,
                published=final_published_detection(log),
                reference=replay(log, reference, **settings).metrics.detection_index,
                identified=replay(log, identified, **settings).metrics.detection_index,
            )
        )
    task.progress(1.0, "compared")
    return BankComparison(
        reference_name=reference.name or "reference bank",
        hypotheses=tuple(hypotheses),
        logs=tuple(agreements),
    )
