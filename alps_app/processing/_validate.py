"""Parameter checks shared by the processing steps (they raise :class:`ALPSParameterError`)."""

from __future__ import annotations

import math
import numbers
import os

from alps_app.errors import ALPSParameterError


class StepNotApplicable(ALPSParameterError):
    """A processing step cannot run on this file because the file lacks what it needs (e.g.
    distance normalisation without positions). A recipe skips the step with a note in the
    history instead of failing."""


def number(name: str, value: object) -> float:
    """Return ``value`` as a finite float, or raise naming the parameter."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ALPSParameterError(f"{name} must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ALPSParameterError(f"{name} must be finite, got {value!r}")
    return v


def positive(name: str, value: object) -> float:
    """Return ``value`` as a float > 0, or raise naming the parameter."""
    v = number(name, value)
    if v <= 0:
        raise ALPSParameterError(f"{name} must be > 0, got {value!r}")
    return v


def non_negative(name: str, value: object) -> float:
    """Return ``value`` as a float >= 0, or raise naming the parameter."""
    v = number(name, value)
    if v < 0:
        raise ALPSParameterError(f"{name} must be >= 0, got {value!r}")
    return v


def positive_int(name: str, value: object) -> int:
    """Return ``value`` as an int >= 1, or raise naming the parameter."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ALPSParameterError(f"{name} must be an integer, got {value!r}")
    if int(value) < 1:
        raise ALPSParameterError(f"{name} must be >= 1, got {value!r}")
    return int(value)


def available_memory_bytes() -> int:
    """Physical memory currently available to the process, bytes (a large default where the OS
    does not tell)."""
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (AttributeError, ValueError, OSError):
        return 1 << 40


def allocation(what: str, n_bytes: float) -> None:
    """Raise when an array of ``n_bytes`` would not fit in the available memory (before it is
    allocated: a parameter such as ``spacing_m = 1e-12`` must not ask for petabytes)."""
    free = available_memory_bytes()
    if not n_bytes <= free:
        raise ALPSParameterError(
            f"{what} would need {n_bytes / 2**30:.3g} GiB, more than the {free / 2**30:.3g} GiB "
            "of memory available"
        )
