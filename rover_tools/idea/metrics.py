"""Per-event detection metrics and their summary (thesis table 7.1).

An immobilization event is bounded by two annotations of the log: ``start``, where the rover
begins to lose mobility, and ``stop``, where its speed reaches zero. Without a ``stop``
annotation the stop is the first sample where the rover, having moved, is slower than
:data:`STOP_SPEED_MPS`.

The *event's detection* is the onset of the run of immobilization flags that belongs to the
immobilization:

- with ``start`` and ``stop``: the first run that overlaps ``[start, stop]`` (it begins at or
  before ``stop`` and is still flagged at ``start`` or later). It is *early* when the run
  began before ``start``: the detector flagged this immobilization before its annotated
  beginning and kept flagging it;
- with a stop only: the last run that begins at or before the stop it precedes.

Every other detection is an *alarm* (:class:`Alarm`): a flag run that ended before the event
(``"before"``: a false or earlier alarm, e.g. an unrelated slowdown), a new run between the
event's detection and its stop (``"repeat"``) or one after the stop (``"after"``), with its own
speed, distance and time to the stop.

For the event's detection:

- stop distance and stop time: distance [m] and time [s] from ``start`` to ``stop``;
- velocity at detection [m/s];
- distance [m] and time [s] from the detection to ``stop`` (``v_x = 0``), or ``None`` when the
  detection is early, as in the table.

The thesis' table 7.1 took the first detection of each log: for events 1-3, 1-4 and 1-9 that is
an earlier flag (at 0.45, 0.91 and 0.99 m/s), here an alarm, and the metrics come from the
detection in the event window.

The summary gives the average, minimum and maximum of each quantity over the events where it
is defined (early events do not count in the distance and time to stop).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass, field, fields
from typing import Any

import numpy as np

from rover_tools.logs import RoverLog

STOP_SPEED_MPS = 0.02
"""Speed under which a rover that has moved counts as stopped (logs without a ``stop``), m/s."""


@dataclass(frozen=True)
class Alarm:
    """A detection that does not belong to the immobilization event.

    Attributes
    ----------
    index, t_s, v_mps
        0-based sample, time [s] and ground speed [m/s] of the detection.
    distance_to_stop_m, time_to_stop_s
        From the alarm to the event's stop (negative after it); ``None`` without a stop.
    kind
        ``"before"``: its flag run ended before the event's detection (a false or earlier
        alarm); ``"repeat"``: a new run of the same event between its detection and its stop;
        ``"after"``: it began after the stop.
    """

    index: int
    t_s: float
    v_mps: float
    distance_to_stop_m: float | None
    time_to_stop_s: float | None
    kind: str

    def as_dict(self) -> dict:
        """JSON-ready dictionary."""
        return asdict(self)


def _quantity(label: str) -> dict[str, Any]:
    """Field metadata of a table 7.1 quantity: its label, and that the summary averages it."""
    return {"label": label, "summarized": True}


@dataclass(frozen=True)
class EventMetrics:
    """Table 7.1 quantities of one log for the event's detection; ``None`` where undefined (no
    event bounds, no detection, or an early detection), and the other detections as alarms."""

    stop_distance_m: float | None = field(metadata=_quantity("Stop distance [m]"))
    stop_time_s: float | None = field(metadata=_quantity("Stop time [s]"))
    velocity_at_detect_mps: float | None = field(metadata=_quantity("Velocity at detect [m/s]"))
    distance_to_stop_m: float | None = field(metadata=_quantity("Distance to v=0 [m]"))
    time_to_stop_s: float | None = field(metadata=_quantity("Time to v=0 [s]"))
    early: bool | None = field(metadata={"label": "Early"})
    detection_index: int | None = field(metadata={"label": "Detection (sample)"})
    alarms: tuple[Alarm, ...] = field(default=(), metadata={"label": "Other alarms (sample @ m/s)"})

    @property
    def outside_detections(self) -> tuple[int, ...]:
        """Indices of the alarms."""
        return tuple(a.index for a in self.alarms)

    def as_dict(self) -> dict:
        """JSON-ready dictionary."""
        out = asdict(self)
        out["alarms"] = [a.as_dict() for a in self.alarms]
        return out


METRIC_KEYS = tuple(f.name for f in fields(EventMetrics))
"""The metrics of a log, in the order of the JSON and CSV reports and the GUI table."""

METRIC_LABELS = {f.name: f.metadata["label"] for f in fields(EventMetrics)}
"""Column title (with unit) of each metric."""

SUMMARY_FIELDS = tuple(f.name for f in fields(EventMetrics) if f.metadata.get("summarized"))
"""The quantities :func:`summarize` averages (the numeric table 7.1 columns)."""


def _value(x: float) -> float | None:
    return float(x) if np.isfinite(x) else None


def stop_index(log: RoverLog) -> int | None:
    """The event's stop: the ``stop`` annotation, else the first sample after the rover moved
    where it is slower than :data:`STOP_SPEED_MPS` (None if it never stops)."""
    if "stop" in log.events:
        return int(log.events["stop"])
    moving = np.flatnonzero(log.v_x >= STOP_SPEED_MPS)
    if moving.size == 0:
        return None
    slow = np.flatnonzero(log.v_x[moving[0] :] < STOP_SPEED_MPS)
    return int(moving[0] + slow[0]) if slow.size else None


def _runs(detections: Sequence[int], flags: np.ndarray | None, n: int) -> list[tuple[int, int]]:
    """``(onset, last flagged sample)`` of each detection's flag run."""
    runs = []
    for d in detections:
        end = d
        if flags is not None:
            while end + 1 < n and flags[end + 1]:
                end += 1
        runs.append((d, end))
    return runs


def _alarm_kind(index: int, detection: int | None, stop: int | None) -> str:
    if stop is not None and index > stop:
        return "after"
    return "repeat" if detection is not None and index > detection else "before"


def event_metrics(
    log: RoverLog, detections: Sequence[int], flags: np.ndarray | None = None
) -> EventMetrics:
    """Table 7.1 metrics of one log for the detection that belongs to its immobilization.

    Parameters
    ----------
    log
        The log, with ``start``/``stop`` annotations where known (see the module).
    detections
        0-based sample indices of the detections (onsets of flag runs), ascending.
    flags
        The immobilization flag of every sample, to follow each detection's run; without it
        each run is its onset alone.
    """
    detections = sorted(int(d) for d in detections)
    start, stop = log.events.get("start"), stop_index(log)
    runs = _runs(detections, None if flags is None else np.asarray(flags, bool), log.n_samples)
    if start is not None and stop is not None:
        own = [r for r in runs if r[0] <= stop and r[1] >= start][:1]
    elif stop is not None:
        own = [r for r in runs if r[0] <= stop][-1:]
    else:
        own = []
    det = own[0][0] if own else None
    t, dist, v = log.t, log.distance, log.v_x
    bounded = start is not None and stop is not None
    early = None if det is None or start is None else det < start
    in_time = det is not None and stop is not None and not early
    alarms = tuple(
        Alarm(
            index=d,
            t_s=float(t[d]),
            v_mps=float(v[d]),
            distance_to_stop_m=None if stop is None else _value(dist[stop] - dist[d]),
            time_to_stop_s=None if stop is None else float(t[stop] - t[d]),
            kind=_alarm_kind(d, det, stop),
        )
        for d in detections
        if d != det
    )
    return EventMetrics(
        stop_distance_m=_value(dist[stop] - dist[start]) if bounded else None,
        stop_time_s=_value(t[stop] - t[start]) if bounded else None,
        velocity_at_detect_mps=None if det is None else _value(v[det]),
        distance_to_stop_m=_value(dist[stop] - dist[det]) if in_time else None,
        time_to_stop_s=_value(t[stop] - t[det]) if in_time else None,
        early=early,
        detection_index=det,
        alarms=alarms,
    )


def summarize(metrics: Sequence[EventMetrics]) -> dict[str, dict[str, float | None]]:
    """Average, minimum and maximum of each table 7.1 quantity over events.

    Returns
    -------
    dict
        ``{field: {"avg", "min", "max", "n"}}`` over the events where the field is defined.
    """
    out: dict[str, dict[str, float | None]] = {}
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
