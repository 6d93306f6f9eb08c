"""Small radargrams and file fixtures shared by the I/O tests."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from alps_app.io.radargram import Radargram


def make_radargram(
    n_samples: int = 64,
    n_traces: int = 9,
    *,
    bits: int = 16,
    seed: int = 0,
    first_sample: int = 1,
    gps: bool = True,
) -> Radargram:
    """Integer-valued amplitudes spanning the full signed ``bits`` range, a track near 73 N."""
    rng = np.random.default_rng(seed)
    top = 2 ** (bits - 1) if bits < 32 else 2**24
    data = rng.integers(-top, top, size=(n_samples, n_traces)).astype(np.float32)
    data[0, 0], data[-1, -1] = -top, top - 1
    extra = {}
    if gps:
        extra = dict(
            lat=np.linspace(73.30, 73.31, n_traces),
            lon=np.linspace(-49.90, -49.88, n_traces),
            elevation=np.linspace(2400.0, 2410.0, n_traces),
            trace_time=1_497_000_000.0 + np.arange(n_traces) / 8.0,
        )
    return Radargram(
        data=data,
        sample_interval_ns=800.0 / (n_samples + 1),
        first_sample=first_sample,
        frequency_mhz=400.0,
        antenna="5103",
        scans_per_s=8.0,
        scans_per_m=0.25,
        permittivity=2.0,
        **extra,
    )


@pytest.fixture(scope="session")
def radargram_factory():
    """:func:`make_radargram`, for tests that need several variants."""
    return make_radargram


@pytest.fixture
def radargram() -> Radargram:
    return make_radargram()


@pytest.fixture
def quiet():
    """Silence the 'no GPS file' warning of files written without a sidecar."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        yield
