"""Terrain parameters under each wheel along a run: steps and random walks (thesis section 6.4).

Only the two parameters that the thesis varies change along a run: the Preston-Thomas stiffness
``k`` (kPa/m) and the cohesion ``c`` (kPa); every other terrain parameter stays at its nominal
value.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rover_tools.errors import ParameterError
from rover_tools.logs import WHEELS

PARAMETERS = ("k", "c")
"""Names of the terrain parameters that may vary: ``k`` [kPa/m] and ``c`` [kPa]."""


@dataclass(frozen=True)
class TerrainStep:
    """A sudden change of ``k`` or ``c`` under some wheels (thesis figs 6.10-6.12).

    Attributes
    ----------
    parameter
        ``"k"`` (kPa/m) or ``"c"`` (kPa).
    value
        New value, kPa/m for ``k``, kPa for ``c``.
    wheels
        Indices of the wheels concerned, in ``fl, fr, rl, rr`` order.
    time_s
        Time from which the new value holds, s; or ``None`` when ``distance_m`` is given.
    distance_m
        Distance travelled by the rover from which the new value holds, m.
    """

    parameter: str
    value: float
    wheels: tuple[int, ...]
    time_s: float | None = None
    distance_m: float | None = None

    def __post_init__(self) -> None:
        if self.parameter not in PARAMETERS:
            raise ParameterError(f"terrain step parameter must be one of {PARAMETERS}")
        if (self.time_s is None) == (self.distance_m is None):
            raise ParameterError("a terrain step needs exactly one of time_s or distance_m")
        if not self.value > 0:
            raise ParameterError(f"terrain step value must be > 0, got {self.value}")
        if not self.wheels or any(w not in range(len(WHEELS)) for w in self.wheels):
            raise ParameterError(f"terrain step wheels must be indices in 0..3, got {self.wheels}")

    def active(self, t_s: float, distance_m: float) -> bool:
        """Whether the step has happened at time ``t_s`` and distance ``distance_m``."""
        if self.time_s is not None:
            return t_s >= self.time_s
        return self.distance_m is not None and distance_m >= self.distance_m


@dataclass(frozen=True)
class RandomWalkSpec:
    """Random walks of ``k`` and ``c`` along the track (thesis eqs 6.15 and 6.16).

    ``k_q = k_(q-1) + n_k dx`` and ``c_q = c_(q-1) + n_c dx`` with zero-mean Gaussian ``n_k``,
    ``n_c``. Both start from the nominal values at ``start_time_s``; the front axle reads the walk
    at the distance travelled since then and the rear axle one wheelbase later.

    Attributes
    ----------
    k_sigma_kPa_per_m2
        Standard deviation of ``n_k``, kPa/m^2 (thesis: 50); 0 keeps ``k`` constant.
    c_sigma_kPa_per_m
        Standard deviation of ``n_c``, kPa/m (thesis: 1); 0 keeps ``c`` constant.
    step_m
        Spatial step ``dx`` of the walk, m (thesis: 0.01 m).
    start_time_s
        Time until which the terrain stays nominal, s (thesis: 4 s).
    k_floor_kPa_per_m, c_floor_kPa
        Lower bounds applied to the walks so the terrain stays physical (not in the thesis).
    """

    k_sigma_kPa_per_m2: float = 50.0
    c_sigma_kPa_per_m: float = 1.0
    step_m: float = 0.01
    start_time_s: float = 4.0
    k_floor_kPa_per_m: float = 5.0
    c_floor_kPa: float = 0.05

    def __post_init__(self) -> None:
        if self.k_sigma_kPa_per_m2 < 0 or self.c_sigma_kPa_per_m < 0:
            raise ParameterError("random-walk standard deviations must be >= 0")
        if not self.step_m > 0:
            raise ParameterError(f"random-walk step_m must be > 0, got {self.step_m}")
        if not (self.k_floor_kPa_per_m > 0 and self.c_floor_kPa > 0):
            raise ParameterError("random-walk floors must be > 0")


def random_walk(
    start: float, sigma: float, step_m: float, n: int, rng: np.random.Generator, floor: float
) -> np.ndarray:
    """One random walk of thesis eq. 6.15/6.16, ``n`` values starting at ``start``.

    Parameters
    ----------
    start
        Value at the first point (the nominal value).
    sigma
        Standard deviation of the noise per metre (kPa/m^2 for ``k``, kPa/m for ``c``).
    step_m
        Spatial step, m.
    n
        Number of points.
    rng
        The random generator (consumes ``n - 1`` normal draws even when ``sigma`` is 0, so that
        the other walk of the same seed does not depend on this one's sigma).
    floor
        Values below ``floor`` are raised to it.
    """
    increments = rng.normal(0.0, 1.0, n - 1) * sigma * step_m
    walk = start + np.concatenate(([0.0], np.cumsum(increments)))
    return np.maximum(walk, floor)


@dataclass
class TerrainField:
    """``k`` and ``c`` under each of the four wheels as a function of time and distance.

    Attributes
    ----------
    k_nominal_kPa_per_m, c_nominal_kPa
        Nominal values, kPa/m and kPa.
    wheelbase_m
        Distance between the axles, m (the rear axle meets the walk this much later).
    steps
        Sudden changes, applied in order (a later step overrides an earlier one).
    walk_start_time_s
        Start time of the random walks, s (``None`` without walks).
    walk_step_m
        Spatial step of the walks, m.
    k_walk, c_walk
        Precomputed walks, kPa/m and kPa, indexed by distance since the walk start / step
        (``None``: that parameter keeps its nominal value).
    """

    k_nominal_kPa_per_m: float
    c_nominal_kPa: float
    wheelbase_m: float
    steps: list[TerrainStep] = field(default_factory=list)
    walk_start_time_s: float | None = None
    walk_step_m: float = 0.01
    k_walk: np.ndarray | None = None
    c_walk: np.ndarray | None = None

    @classmethod
    def with_random_walk(
        cls,
        k_nominal_kPa_per_m: float,
        c_nominal_kPa: float,
        wheelbase_m: float,
        spec: RandomWalkSpec,
        length_m: float,
        rng: np.random.Generator,
        steps: list[TerrainStep] | None = None,
    ) -> TerrainField:
        """A field whose ``k`` and ``c`` follow random walks over ``length_m`` metres."""
        n = int(np.ceil(length_m / spec.step_m)) + 2
        k_walk = random_walk(
            k_nominal_kPa_per_m,
            spec.k_sigma_kPa_per_m2,
            spec.step_m,
            n,
            rng,
            spec.k_floor_kPa_per_m,
        )
        c_walk = random_walk(
            c_nominal_kPa, spec.c_sigma_kPa_per_m, spec.step_m, n, rng, spec.c_floor_kPa
        )
        return cls(
            k_nominal_kPa_per_m,
            c_nominal_kPa,
            wheelbase_m,
            steps=list(steps or []),
            walk_start_time_s=spec.start_time_s,
            walk_step_m=spec.step_m,
            k_walk=k_walk,
            c_walk=c_walk,
        )

    def k_range(self) -> tuple[float, float]:
        """Smallest and largest ``k`` the field can take, kPa/m."""
        return self._range("k", self.k_nominal_kPa_per_m, self.k_walk)

    def c_range(self) -> tuple[float, float]:
        """Smallest and largest ``c`` the field can take, kPa."""
        return self._range("c", self.c_nominal_kPa, self.c_walk)

    def _range(self, name: str, nominal: float, walk: np.ndarray | None) -> tuple[float, float]:
        values = [nominal] + [s.value for s in self.steps if s.parameter == name]
        if walk is not None:
            values += [float(walk.min()), float(walk.max())]
        return min(values), max(values)

    def walk_distance(self, distance_m: float, walk_start_distance_m: float) -> np.ndarray:
        """Position along the walk of each wheel, m (negative before a wheel reaches it)."""
        front = distance_m - walk_start_distance_m
        return np.array([front, front, front - self.wheelbase_m, front - self.wheelbase_m])

    def at(
        self, t_s: float, distance_m: float, walk_start_distance_m: float | None
    ) -> tuple[np.ndarray, np.ndarray]:
        """``k`` (kPa/m) and ``c`` (kPa) under the four wheels, each of shape ``(4,)``.

        Parameters
        ----------
        t_s
            Time, s.
        distance_m
            Distance travelled by the rover since the start, m.
        walk_start_distance_m
            Distance travelled when the random walks started, m; ``None`` before they start.
        """
        k = np.full(4, self.k_nominal_kPa_per_m)
        c = np.full(4, self.c_nominal_kPa)
        if walk_start_distance_m is not None:
            pos = self.walk_distance(distance_m, walk_start_distance_m)
            k = self._read_walk(self.k_walk, pos, k)
            c = self._read_walk(self.c_walk, pos, c)
        for step in self.steps:
            if step.active(t_s, distance_m):
                target = k if step.parameter == "k" else c
                target[list(step.wheels)] = step.value
        return k, c

    def _read_walk(
        self, walk: np.ndarray | None, pos: np.ndarray, nominal: np.ndarray
    ) -> np.ndarray:
        """The walk at positions ``pos`` (m, clipped to its ends), or ``nominal`` without one."""
        if walk is None:
            return nominal
        index = np.clip(np.floor(pos / self.walk_step_m).astype(int), 0, walk.size - 1)
        return walk[index]
