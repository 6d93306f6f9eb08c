"""Say in words what processing changed: trace and sample counts, spacing, skipped steps."""

from __future__ import annotations

import numpy as np

from alps_app.io.radargram import ProcessingStep, Radargram
from alps_app.processing.recipe import SKIPPED_KEY


def trace_spacing_m(rg: Radargram) -> float:
    """Median along-track distance between neighbouring traces, m (NaN without positions)."""
    d = rg.distance_m()
    steps = np.diff(d[np.isfinite(d)])
    return float(np.median(steps)) if steps.size else float("nan")


def skipped_steps(history: tuple[ProcessingStep, ...]) -> list[str]:
    """``"name: reason"`` of every step of ``history`` that was skipped."""
    return [f"{s.name}: {s.params[SKIPPED_KEY]}" for s in history if SKIPPED_KEY in s.params]


def describe_change(before: Radargram, after: Radargram) -> str:
    """One line such as ``"1000 traces -> 86 traces, 3.5 m spacing; 2047 -> 2010 samples"``,
    followed by the skipped steps (one per line)."""
    parts = []
    if after.n_traces != before.n_traces:
        text = f"{before.n_traces} traces -> {after.n_traces} traces"
    else:
        text = f"{after.n_traces} traces"
    spacing = trace_spacing_m(after)
    if np.isfinite(spacing) and spacing > 0:
        text += f", {spacing:.3g} m spacing"
    parts.append(text)
    if after.n_samples != before.n_samples:
        parts.append(f"{before.n_samples} -> {after.n_samples} samples")
    line = "; ".join(parts)
    new_steps = after.history[len(before.history) :]
    return "\n".join([line, *(f"skipped {s}" for s in skipped_steps(new_steps))])
