"""Conversion of header values (numpy scalars, bytes, datetimes...) to JSON-safe Python."""

from __future__ import annotations

import datetime as dt
import math
from typing import Any

import numpy as np


def json_safe(value: Any) -> Any:
    """Return ``value`` as nested dict/list/str/int/float/bool/None that :mod:`json` can dump.

    Bytes become text when they decode as printable ASCII (trailing NULs stripped), otherwise a
    hex string; datetimes become ISO 8601 strings; non-finite floats become None; numpy arrays
    become lists; classes and other objects become their name or ``str``.
    """
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, np.generic):
        return json_safe(value.item())
    if isinstance(value, int):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, bytes):
        text = value.rstrip(b"\x00")
        if all(32 <= b < 127 for b in text):
            return text.decode("ascii")
        return value.hex()
    if isinstance(value, dt.datetime | dt.date):
        return value.isoformat()
    if isinstance(value, np.ndarray):
        return json_safe(value.tolist())
    if isinstance(value, dict):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    if isinstance(value, type):
        return value.__name__
    return str(value)
