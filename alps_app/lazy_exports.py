"""Package namespaces whose names are imported on first use (PEP 562).

A package ``__init__`` that re-exports the names of its modules would import every module, and
the slow libraries they use (scipy.signal, numba, h5py), whenever any one of them is needed;
command-line start-up then pays for all of them. With :func:`lazy_exports` the package lists
which module holds each name and imports that module when the name is first read.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any


def lazy_exports(
    package: str, exports: Mapping[str, str]
) -> tuple[Callable[[str], Any], list[str]]:
    """``__getattr__`` and ``__all__`` for ``package``, whose name ``n`` lives in the module
    ``package + "." + exports[n]``."""
    namespace = importlib.import_module(package).__dict__

    def __getattr__(name: str) -> Any:
        module = exports.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{module}"), name)
        namespace[name] = value
        return value

    return __getattr__, sorted(exports)
