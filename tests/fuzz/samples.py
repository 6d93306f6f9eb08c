"""Valid files of every format the project reads: the seeds the fuzz cases mutate."""

from __future__ import annotations

import functools
import re
import tempfile
from pathlib import Path

import h5py
import numpy as np

from alps_app.resources import resource_path, sample_data_path

KML = (
    '<?xml version="1.0"?><kml xmlns="http://www.opengis.net/kml/2.2"><Placemark><LineString>'
    "<coordinates>-49.5,73.25,0 -49.4,73.3,0 -49.3,73.35,0</coordinates>"
    "</LineString></Placemark></kml>"
)

NASTY_NUMBERS = (
    "nan",
    "inf",
    "-inf",
    "1e300",
    "-1e300",
    "1e-300",
    "-1",
    "0",
    "1e-12",
    "9" * 400,
    "-" + "9" * 30,
    '"text"',
    "true",
    "[]",
    "",
)
"""Values put in place of a number of a text file, or given to a numeric option."""

_NUMBER = re.compile(rb"(?<![A-Za-z_])-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


def number_spans(text: bytes) -> list[tuple[int, int]]:
    """Positions of the numbers in a text file."""
    return [m.span() for m in _NUMBER.finditer(text)]


def replace_numbers(text: bytes, choices: list[tuple[int, int]]) -> bytes:
    """``text`` with the ``(number index, nasty value index)`` replacements applied."""
    spans = number_spans(text)
    if not spans:
        return text
    edits = {spans[i % len(spans)]: NASTY_NUMBERS[k % len(NASTY_NUMBERS)] for i, k in choices}
    out, last = [], 0
    for (start, end), value in sorted(edits.items()):
        out += [text[last:start], value.encode()]
        last = end
    out.append(text[last:])
    return b"".join(out)


def flip_bytes(data: bytes, flips: list[tuple[int, int]], keep: float) -> bytes:
    """``data`` with XOR flips at (position, mask) and truncated to a fraction ``keep``."""
    raw = bytearray(data)
    for pos, mask in flips:
        if raw:
            raw[pos % len(raw)] ^= mask
    return bytes(raw[: max(0, int(len(raw) * keep))])


def _radargram():
    from alps_app.io.radargram import Radargram

    rng = np.random.default_rng(4)
    data = np.round(rng.normal(size=(64, 24)) * 300).astype(np.float32)
    data[30, :] += 3000.0
    return Radargram(
        data,
        0.8,
        first_sample=1,
        frequency_mhz=400.0,
        antenna="5103",
        lat=np.linspace(73.30, 73.31, 24),
        lon=np.linspace(-49.90, -49.88, 24),
        elevation=np.linspace(2400.0, 2410.0, 24),
        trace_time=1.497e9 + np.arange(24) / 8.0,
    )


@functools.cache
def seeds() -> dict[str, bytes]:
    """Seed file contents by name (suffix as the readers expect it)."""
    from alps_app.io.dzt import write_dzt
    from alps_app.io.hdf5 import write_radargram_h5
    from alps_app.io.matlab import write_mat_radargram
    from alps_app.picking.commands import AddLayer
    from alps_app.picking.layers import LayerSet
    from alps_app.picking.session import save_session

    rg = _radargram()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        write_dzt(folder / "rg.DZT", rg)
        write_mat_radargram(folder / "rg.mat", rg)
        write_radargram_h5(folder / "rg.h5", rg)
        with h5py.File(folder / "foreign.h5", "w") as f:  # unsealed: takes the probe path
            f["data"] = rg.data
            f.attrs["sample_interval_ns"] = 0.8
        layerset = LayerSet(radargram=rg)
        AddLayer(layerset, (3, 30), N=10, H=4, P=2).do()
        save_session(folder / "session.h5", layerset)
        out = {p.name: p.read_bytes() for p in folder.iterdir()}
    log = sample_data_path("rover_logs", "immobilization_run.csv").read_bytes()
    out.update(
        {
            "rg.kml": KML.encode(),
            "recipe.toml": resource_path("recipes", "default.toml").read_bytes(),
            "terrain.toml": resource_path("snows", "simulation.toml").read_bytes(),
            "rover.toml": resource_path("rovers", "frostyboy.toml").read_bytes(),
            "scenario.toml": resource_path("scenarios", "commanded_stop.toml").read_bytes(),
            "bank.json": resource_path("idea", "frostyboy_bank.json").read_bytes(),
            "log.csv": b"\n".join(log.splitlines()[:80]) + b"\n",
        }
    )
    return out
