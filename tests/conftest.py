"""Shared fixtures: the reference data folder ``../shared`` (skipped cleanly when absent)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import settings

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

# CI runs the property tests on a fixed sequence of examples so that a red run can be reproduced
# exactly; a developer's run explores new random examples every time.
settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True)
settings.register_profile("dev", deadline=None, print_blob=True)
settings.load_profile("ci" if os.environ.get("CI") else "dev")

REPO = Path(__file__).resolve().parents[1]
SHARED = Path(os.environ.get("ALPS_SHARED_DIR", REPO.parent / "shared"))


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """``../shared/data`` of the repository, or skip the test when it is not there."""
    path = SHARED / "data"
    if not path.is_dir():
        pytest.skip("reference data ../shared/data is not available")
    return path


@pytest.fixture(scope="session")
def reference_tracer():
    """The slow exact oracle of the original ALPS tracer (``../shared/tools``), or skip."""
    path = SHARED / "tools" / "alps_reference_tracer.py"
    if not path.is_file():
        pytest.skip("reference tracer ../shared/tools/alps_reference_tracer.py is not available")
    import importlib.util

    spec = importlib.util.spec_from_file_location("alps_reference_tracer", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
