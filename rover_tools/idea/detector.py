"""The IDeA decision rule and the streaming detector (thesis eqs 7.15-7.18, section 7.4.1).

The wheel values ``xi`` (eq 7.14) are summed in pairs: front axle, rear axle and the two
diagonals (eqs 7.15-7.18). An incipient immobilization is flagged when any pair drops below a
threshold (0) while the rover is slower than a gate speed (1 m/s). Optionally the pair values
are averaged over the last few samples first. A *detection* is the first sample of each run of
flagged samples.

A rover starting from rest is below the gate speed while it accelerates, and at standstill or
while it digs in at start-up its samples look like an immobilization to the filters. The
detector is therefore armed only from the first sample showing nominal mobility: ground speed
at least ``arm_speed`` (0.3 m/s) with every pair value at or above the threshold. This rule is
not in the thesis; the published detections of the FrostyBoy events all lie after that point,
and none of the start-up flags is among them.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from rover_tools.errors import ParameterError
from rover_tools.idea.bank import HypothesisBank, default_bank
from rover_tools.idea.filterbank import FilterBankState, run_filter_bank

PAIRS = ("front", "rear", "diagonal_fl_rr", "diagonal_fr_rl")
"""Names of the four wheel pairs, in the order of eqs 7.15-7.18."""

_PAIR_WHEELS = np.array([[0, 1], [2, 3], [0, 3], [1, 2]])


@dataclass(frozen=True)
class DetectorSettings:
    """Tuning of the detector; the defaults are those of the original implementation.

    Attributes
    ----------
    threshold
        A pair value below this flags an immobilization (thesis: 0).
    gate_speed
        Flags are raised only below this ground speed, m/s (thesis: 1).
    average
        Number of trailing samples the pair values are averaged over before the threshold
        (1 = no averaging). The default, 2, reproduces the
        published detections best: on the nine site-1 FrostyBoy events it finds 7 of the 9
        final published detections at their sample and 8 of all 13 (average 1: 6 and 6;
        average 3: 6 and 9), and no final detection is then one sample early.
    arm_speed
        Flags wait for a first sample with at least this ground speed [m/s] and every pair
        value at or above ``threshold``.
    process_noise
        ``Lambda Q Lambda'`` of every filter, (m/s)^2 (0.1 * 20 * 0.1).
    measurement_noise
        ``R`` of every filter, (m/s)^2.
    x0, p0
        Initial speed estimate [m/s] and variance [(m/s)^2] of every filter.
    """

    threshold: float = 0.0
    gate_speed: float = 1.0
    average: int = 2
    arm_speed: float = 0.3
    process_noise: float = 0.2
    measurement_noise: float = 1.0
    x0: float = 0.0
    p0: float = 1.0

    def __post_init__(self) -> None:
        if int(self.average) != self.average or self.average < 1:
            raise ParameterError(f"average must be a positive integer, got {self.average}")
        if self.process_noise < 0 or self.measurement_noise <= 0 or self.p0 < 0:
            raise ParameterError("noise variances must be positive (process noise and p0 >= 0)")
        if self.gate_speed <= 0 or self.arm_speed < 0:
            raise ParameterError(
                f"gate_speed must be positive and arm_speed >= 0, got {self.gate_speed} and "
                f"{self.arm_speed} m/s"
            )

    @classmethod
    def from_kwargs(cls, **settings: Any) -> DetectorSettings:
        """Build settings from keyword arguments, rejecting unknown names."""
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(settings) - known)
        if unknown:
            names = ", ".join(sorted(known))
            raise ParameterError(f"unknown detector setting(s) {unknown}; known: {names}")
        return cls(**settings)


def pair_values(xi: np.ndarray) -> np.ndarray:
    """Sum wheel values in pairs (eqs 7.15-7.18).

    Parameters
    ----------
    xi
        Wheel values, shape ``(..., 4)`` in ``fl, fr, rl, rr`` order.

    Returns
    -------
    numpy.ndarray
        ``(..., 4)``: front axle, rear axle, diagonal fl-rr, diagonal fr-rl.
    """
    xi = np.asarray(xi, dtype=float)
    return xi[..., _PAIR_WHEELS[:, 0]] + xi[..., _PAIR_WHEELS[:, 1]]


def trailing_mean(values: np.ndarray, window: int) -> np.ndarray:
    """Mean of each row and the ``window - 1`` rows before it (fewer at the start).

    Parameters
    ----------
    values
        Shape ``(n, k)``.
    window
        Number of samples averaged.
    """
    values = np.asarray(values, dtype=float)
    total = values.copy()
    count = np.ones(values.shape[0])
    for lag in range(1, min(window, values.shape[0])):
        total[lag:] += values[:-lag]
        count[lag:] += 1
    return total / count[:, None]


def flag_samples(
    pairs: np.ndarray, v_x: np.ndarray, armed: np.ndarray, settings: DetectorSettings
) -> np.ndarray:
    """Immobilization flags: any pair below threshold while armed and below the gate speed."""
    below = np.asarray(pairs) < settings.threshold
    return below.any(axis=-1) & (np.asarray(v_x) < settings.gate_speed) & np.asarray(armed)


def nominal_samples(pairs: np.ndarray, v_x: np.ndarray, settings: DetectorSettings) -> np.ndarray:
    """Samples that show nominal mobility: moving at ``arm_speed`` or more, no pair below
    threshold. The detector arms at the first of them."""
    moving = np.asarray(v_x) >= settings.arm_speed
    return moving & (np.asarray(pairs) >= settings.threshold).all(axis=-1)


def armed_samples(pairs: np.ndarray, v_x: np.ndarray, settings: DetectorSettings) -> np.ndarray:
    """Whether the detector is armed at each sample (nominal mobility seen at or before it)."""
    return np.maximum.accumulate(nominal_samples(pairs, v_x, settings))


def onsets(flags: np.ndarray) -> np.ndarray:
    """0-based indices of the first sample of each run of ``True`` in ``flags``."""
    flags = np.asarray(flags, dtype=bool)
    before = np.concatenate(([False], flags[:-1]))
    return np.flatnonzero(flags & ~before)


@dataclass(frozen=True)
class DetectorOutput:
    """The detector's output for one sample.

    Attributes
    ----------
    xi
        Wheel values (eq 7.14), shape ``(4,)``, fl fr rl rr.
    pairs
        Pair values used by the threshold (averaged if configured), shape ``(4,)`` in
        :data:`PAIRS` order.
    flag
        Whether an immobilization is flagged at this sample.
    detection
        Whether this sample starts a new run of flags.
    pair
        Name of the lowest pair when flagged, else ``None``.
    """

    xi: np.ndarray
    pairs: np.ndarray
    flag: bool
    detection: bool
    pair: str | None


class Detector:
    """Streaming incipient-immobilization detector, one call per sample (10 Hz on a rover).

    Parameters
    ----------
    bank
        Hypothesis bank; the published FrostyBoy bank by default.
    **settings
        Any field of :class:`DetectorSettings`.

    Examples
    --------
    >>> det = Detector()
    >>> out = det.update([1.0, 1.0, 1.0, 1.0], [5.0, 5.0, 5.0, 5.0], 0.5)
    >>> out.flag
    False
    """

    def __init__(self, bank: HypothesisBank | None = None, **settings: float) -> None:
        self.bank = default_bank() if bank is None else bank
        self.settings = DetectorSettings.from_kwargs(**settings)
        self.reset()

    def reset(self) -> None:
        """Forget every past sample."""
        s = self.settings
        self._state = FilterBankState.initial(self.bank.size, s.x0, s.p0)
        self._history = np.empty((0, 4))
        self._armed = False
        self._flagged = False

    def update(self, torques: ArrayLike, speeds: ArrayLike, v: float) -> DetectorOutput:
        """Process one sample.

        Parameters
        ----------
        torques
            The four wheel torques, Nm, fl fr rl rr.
        speeds
            The four wheel angular speeds, rad/s.
        v
            Measured longitudinal ground speed, m/s.

        Returns
        -------
        DetectorOutput
            ``xi``, pair values, flag and detection of this sample.
        """
        torques = np.asarray(torques, dtype=float)
        speeds = np.asarray(speeds, dtype=float)
        if torques.shape != (4,) or speeds.shape != (4,):
            raise ParameterError(
                f"update needs 4 torques and 4 wheel speeds (fl fr rl rr), got shapes "
                f"{torques.shape} and {speeds.shape}"
            )
        torques, speeds = torques.reshape(1, 4), speeds.reshape(1, 4)
        v_x = np.array([float(v)])
        s = self.settings
        xi = run_filter_bank(
            self.bank, torques, speeds, v_x, self._state, s.process_noise, s.measurement_noise
        ).xi
        self._history = np.concatenate((self._history, pair_values(xi)))[-s.average :]
        pairs = trailing_mean(self._history, s.average)[-1:]
        self._armed = self._armed or bool(nominal_samples(pairs, v_x, s)[0])
        flag = bool(flag_samples(pairs, v_x, np.array([self._armed]), s)[0])
        detection = flag and not self._flagged
        self._flagged = flag
        return DetectorOutput(
            xi=xi[0],
            pairs=pairs[0],
            flag=flag,
            detection=detection,
            pair=PAIRS[int(np.argmin(pairs[0]))] if flag else None,
        )
