"""Per-event detection metrics and their summary (thesis table 7.1).

An immobilization event is bounded by two annotations of the log: ``start``, where the rover
begins to lose mobility, and ``stop``, where its speed reaches zero. For the first detection
at or before ``stop``:

- stop distance and stop time: distance [m] and time [s] from ``start`` to ``stop``;
- velocity at detection [m/s];
- distance [m] and time [s] from the detection to ``stop`` (``v_x = 0``), or ``None`` when the
  detection is *early* (before ``start``), as in the table;
- every detection outside ``[start, stop]`` is listed as well.

The summary gives the average, minimum and maximum of each quantity over the events where it
is defined (early events do not count in the distance and time to stop).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

from rover_tools.logs import RoverLog

SUMMARY_FIELDS = (
    "stop_distance_m",
    "stop_time_s",
    "velocity_at_detect_mps",
    "distance_to_stop_m",
    "time_to_stop_s",
)


@dataclass(frozen=True)
class EventMetrics:
    """Table 7.1 quantities of one log; ``None`` where undefined (no event bounds, no detection,
    or an early detection)."""

    stop_distance_m: float | None
    stop_time_s: float | None
    velocity_at_detect_mps: float | None
    distance_to_stop_m: float | None
    time_to_stop_s: float | None
    early: bool | None
    detection_index: int | None
    outside_detections: tuple[int, ...]

    def as_dict(self) -> dict:
        """JSON-ready dictionary."""
        out = asdict(self)
        out["outside_detections"] = list(self.outside_detections)
        return out


def _value(x: float) -> float | None:
    return float(x) if np.isfinite(x) else None


def event_metrics(log: RoverLog, detections: Sequence[int]) -> EventMetrics:
    """Table 7.1 metrics of one log from its ``start``/``stop`` events and the detections.

    Parameters
    ----------
    log
        The log; without both ``start`` and ``stop`` events only the detection speed is given
        (first detection of the log).
    detections
        0-based sample indices of the detections, ascending.
    """
    detections = [int(d) for d in detections]
    start, stop = log.events.get("start"), log.events.get("stop")
    bounded = start is not None and stop is not None
    candidates = [d for d in detections if not bounded or d <= stop]
    det = candidates[0] if candidates else None
    t, dist, v = log.t, log.distance, log.v_x
    early = None if det is None or not bounded else det < start
    in_time = det is not None and bounded and not early
    return EventMetrics(
        stop_distance_m=_value(dist[stop] - dist[start]) if bounded else None,
        stop_time_s=_value(t[stop] - t[start]) if bounded else None,
        velocity_at_detect_mps=None if det is None else _value(v[det]),
        distance_to_stop_m=_value(dist[stop] - dist[det]) if in_time else None,
        time_to_stop_s=_value(t[stop] - t[det]) if in_time else None,
        early=early,
        detection_index=det,
        outside_detections=tuple(d for d in detections if bounded and not start <= d <= stop),
    )


def summarize(metrics: Sequence[EventMetrics]) -> dict[str, dict[str, float | None]]:
    """Average, minimum and maximum of each table 7.1 quantity over events.

    Returns
    -------
    dict
        ``{field: {"avg", "min", "max", "n"}}`` over the events where the field is defined.
    """
    out = {}
    for name in SUMMARY_FIELDS:
        values = np.array([getattr(m, name) for m in metrics if getattr(m, name) is not None])
        if values.size:
            out[name] = {
                "avg": float(values.mean()),
                "min": float(values.min()),
                "max": float(values.max()),
                "n": int(values.size),
            }
        else:
            out[name] = {"avg": None, "min": None, "max": None, "n": 0}
    return out
