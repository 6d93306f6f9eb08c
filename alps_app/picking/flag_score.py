"""How well review flags point at tracing errors, measured against ground truth (issue 11).

A trace of a layer is *wrong* when it is untraced or more than :data:`WRONG_ROWS` rows from
the true row, *correct* when traced within :data:`CORRECT_ROWS` rows; traces in between count
as neither. A good flag catches most wrong traces and few correct ones.
"""

from __future__ import annotations

import numpy as np

WRONG_ROWS = 4
"""A pick more than this many rows from its truth is wrong."""

CORRECT_ROWS = 2
"""A pick within this many rows of its truth is correct."""


class FlagScore:
    """Running counts over layers: wrong traces and how many are flagged, correct traces and
    how many are flagged."""

    def __init__(self) -> None:
        self.wrong = self.caught = self.correct = self.false = 0

    def add(self, picks: np.ndarray, truth: np.ndarray, flags: np.ndarray) -> None:
        """Count one layer: ``picks`` (int rows, -1 untraced), ``truth`` (rows) and ``flags``
        (bool) per trace."""
        err = np.abs(picks - truth)
        wrong = (picks < 0) | (err > WRONG_ROWS)
        correct = (picks >= 0) & (err <= CORRECT_ROWS)
        self.wrong += int(wrong.sum())
        self.caught += int((flags & wrong).sum())
        self.correct += int(correct.sum())
        self.false += int((flags & correct).sum())

    @property
    def catch(self) -> float:
        """Share of the wrong traces that are flagged (NaN without a wrong trace)."""
        return self.caught / self.wrong if self.wrong else float("nan")

    @property
    def false_rate(self) -> float:
        """Share of the correct traces that are flagged (NaN without a correct trace)."""
        return self.false / self.correct if self.correct else float("nan")

    def __str__(self) -> str:
        return (
            f"flags catch {self.caught}/{self.wrong} wrong traces ({self.catch:.1%}), "
            f"flag {self.false}/{self.correct} correct ones ({self.false_rate:.1%})"
        )
