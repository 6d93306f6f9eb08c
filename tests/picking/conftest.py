"""Small synthetic radargrams shared by the picking tests."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from alps_app.io.radargram import Radargram
from alps_app.processing import envelope
from alps_app.resources import sample_data_path
from alps_app.synthetic import synthetic_firn, synthetic_transect


@pytest.fixture(scope="session")
def small_firn() -> tuple[Radargram, np.ndarray]:
    """A 512-sample x 160-trace synthetic firn radargram (its envelope) and its true layer rows.

    The envelope keeps the shape, so the true rows stay rows of the data, and puts the maximum
    of every reflection on its row, as the picking assumes.
    """
    rg, truth = synthetic_firn(512, 160, seed=11, layers=5, pairs=0, bursts=0, diffractions=0)
    return envelope(rg), truth.rows


@pytest.fixture(scope="session")
def small_transect():
    """Three consecutive synthetic files (1024 samples x 400 traces) and their true layers."""
    return synthetic_transect(3, 1024, 400, seed=5, layers=6, pairs=1)


@pytest.fixture
def files(tmp_path) -> list[Path]:
    """A writable copy of the three-file sample transect."""
    src = sample_data_path()
    copied = list(src.glob("transect_*"))
    if not copied:
        pytest.skip("the sample transect is not bundled")
    for f in copied:
        shutil.copy(f, tmp_path / f.name)
    return sorted(tmp_path.glob("transect_*.DZT"))
