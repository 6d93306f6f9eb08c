"""Fixtures of the IDeA tests: the shipped sample logs and the FrostyBoy events."""

from __future__ import annotations

from pathlib import Path

import pytest

from alps_app.resources import sample_data_path
from rover_tools.logio import read_log

EVENTS = tuple(f"event_1_{i}" for i in range(1, 10))


@pytest.fixture(scope="session")
def sample_logs() -> dict:
    """The synthetic sample logs by file name."""
    folder = sample_data_path("rover_logs")
    names = ("nominal_run.csv", "immobilization_run.csv", "commanded_stop.h5")
    return {name: read_log(folder / name) for name in names}


@pytest.fixture(scope="session")
def frostyboy_dir(shared_data: Path) -> Path:
    path = shared_data / "frostyboy_events"
    if not path.is_dir():
        pytest.skip("the FrostyBoy events are not in the reference data")
    return path


@pytest.fixture(scope="session")
def frostyboy_logs(frostyboy_dir: Path) -> dict:
    """The nine FrostyBoy events by name (``event_1_1``...)."""
    return {name: read_log(frostyboy_dir / f"{name}.mat") for name in EVENTS}
