"""Hypothesis banks: sets of first-order wheel-rover models (thesis section 7.2, eqs 7.1-7.4).

Each hypothesis is a scalar model of the rover longitudinal speed ``x`` [m/s] driven by one
wheel's torque ``T`` [Nm] and angular speed ``omega`` [rad/s], sampled at 10 Hz::

    x[s] = phi * x[s-1] + gamma[0] * T[s] + gamma[1] * omega[s]

(the input of the same sample as the state, as in the original implementation). A bank lists
the nominal-mobility hypotheses first, then the immobilization ones.

Bank files are JSON::

    {"name": "...", "source": "...",
     "hypotheses": [{"group": "nominal", "phi": 0.54, "gamma": [0.0024, 0.107]}, ...]}

``group`` is ``"nominal"`` or ``"immobilization"``; nominal hypotheses must come first. An
optional ``"fit_percent"`` per hypothesis records its identification fit.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path

import numpy as np

from alps_app.atomic import atomic_write
from alps_app.resources import resource_path
from rover_tools.errors import LogFormatError, ParameterError

NOMINAL = "nominal"
IMMOBILIZATION = "immobilization"
DEFAULT_BANK_FILE = ("idea", "frostyboy_bank.json")
"""Path parts, under ``resources/``, of the published FrostyBoy bank (20 hypotheses)."""


@dataclass(frozen=True)
class HypothesisBank:
    """A bank of first-order hypotheses, nominal ones first.

    Attributes
    ----------
    phi
        State coefficients, shape ``(A,)``, dimensionless.
    gamma
        Input coefficients, shape ``(A, 2)``: column 0 multiplies the wheel torque [m/s per Nm],
        column 1 the wheel speed [m/s per rad/s].
    n_nominal
        Number of nominal-mobility hypotheses (the first ``n_nominal`` rows).
    name, source
        Human-readable name and provenance.
    fit_percent
        Identification fit of each hypothesis (normalised RMSE fit, %), NaN when unknown.
    sample_interval_s
        Sample interval the hypotheses were identified at, s (the published bank: 0.1 s,
        10 Hz); None when unknown. A first-order model only holds at its own rate.
    """

    phi: np.ndarray
    gamma: np.ndarray
    n_nominal: int
    name: str = ""
    source: str = ""
    fit_percent: np.ndarray = field(default_factory=lambda: np.zeros(0))
    sample_interval_s: float | None = None

    def __post_init__(self) -> None:
        phi = np.asarray(self.phi, dtype=float).reshape(-1)
        gamma = np.asarray(self.gamma, dtype=float)
        if gamma.shape != (phi.size, 2):
            raise ParameterError(f"gamma must have shape ({phi.size}, 2), got {gamma.shape}")
        if not 1 <= self.n_nominal < phi.size:
            raise ParameterError(
                f"a bank needs at least one nominal and one immobilization hypothesis "
                f"(n_nominal={self.n_nominal}, {phi.size} hypotheses)"
            )
        if not (np.all(np.isfinite(phi)) and np.all(np.isfinite(gamma))):
            raise ParameterError("hypothesis coefficients must be finite")
        fit = np.asarray(self.fit_percent, dtype=float).reshape(-1)
        if fit.size == 0:
            fit = np.full(phi.size, np.nan)
        if fit.shape != phi.shape:
            raise ParameterError(f"fit_percent must have shape {phi.shape}, got {fit.shape}")
        object.__setattr__(self, "phi", phi)
        object.__setattr__(self, "gamma", gamma)
        object.__setattr__(self, "fit_percent", fit)
        if self.sample_interval_s is not None and not self.sample_interval_s > 0:
            raise ParameterError(f"sample interval must be > 0 s, got {self.sample_interval_s}")

    @property
    def size(self) -> int:
        """Total number of hypotheses ``A``."""
        return int(self.phi.size)

    @property
    def n_immobilization(self) -> int:
        """Number of immobilization hypotheses."""
        return self.size - self.n_nominal

    @property
    def groups(self) -> list[str]:
        """Group name of each hypothesis."""
        return [NOMINAL] * self.n_nominal + [IMMOBILIZATION] * self.n_immobilization


def default_bank() -> HypothesisBank:
    """The 20 published FrostyBoy hypotheses (11 nominal, 9 immobilization; thesis fig 7.1)."""
    return load_bank(resource_path(*DEFAULT_BANK_FILE))


def load_bank(path: str | PathLike[str]) -> HypothesisBank:
    """Read a hypothesis bank from a JSON file (layout in the module documentation).

    Raises
    ------
    LogFormatError
        When the file is missing, is not JSON, or does not describe a valid bank.
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise LogFormatError(path, "no such hypothesis-bank file") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise LogFormatError(path, f"not a JSON hypothesis bank ({exc})") from None
    try:
        rows = data["hypotheses"]
        groups = [str(h["group"]) for h in rows]
        phi = [float(h["phi"]) for h in rows]
        gamma = [[float(g) for g in h["gamma"]] for h in rows]
        fit = [float(h.get("fit_percent", np.nan)) for h in rows]
        dt = data.get("sample_interval_s")
        dt = None if dt is None else float(dt)
    except (KeyError, TypeError, ValueError, OverflowError) as exc:
        raise LogFormatError(path, f"malformed hypothesis entry ({exc!r})") from None
    unknown = sorted(set(groups) - {NOMINAL, IMMOBILIZATION})
    if unknown:
        raise LogFormatError(path, f"unknown hypothesis group(s) {unknown}")
    n_nominal = groups.count(NOMINAL)
    if groups != [NOMINAL] * n_nominal + [IMMOBILIZATION] * (len(groups) - n_nominal):
        raise LogFormatError(path, "nominal hypotheses must come before immobilization ones")
    if any(len(g) != 2 for g in gamma):
        raise LogFormatError(path, "each gamma must hold two coefficients (torque, wheel speed)")
    try:
        return HypothesisBank(
            phi=np.array(phi),
            gamma=np.array(gamma).reshape(-1, 2),
            n_nominal=n_nominal,
            name=str(data.get("name", "")),
            source=str(data.get("source", path)),
            fit_percent=np.array(fit),
            sample_interval_s=dt,
        )
    except ParameterError as exc:
        raise LogFormatError(path, str(exc)) from None


def save_bank(path: str | PathLike[str], bank: HypothesisBank) -> Path:
    """Write a bank as JSON (atomically) and return the path written."""
    path = Path(path)
    rows = []
    for group, phi, gamma, fit in zip(bank.groups, bank.phi, bank.gamma, bank.fit_percent):
        row = {"group": group, "phi": float(phi), "gamma": [float(g) for g in gamma]}
        if np.isfinite(fit):
            row["fit_percent"] = float(fit)
        rows.append(row)
    data: dict[str, str | float] = {"name": bank.name, "source": bank.source}
    if bank.sample_interval_s is not None:
        data["sample_interval_s"] = bank.sample_interval_s
    text = json.dumps({**data, "hypotheses": rows}, indent=2)
    return atomic_write(path, lambda tmp: tmp.write_text(text + "\n", encoding="utf-8"))
