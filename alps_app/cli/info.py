"""``alps-cli info FILE [--json] [--line K]``: format, header, trace count, GPS coverage and
length of a radargram (of a DZT only the header and the GPS sidecar are read)."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

import numpy as np

from alps_app.io.formats import FileFormat, read_radargram_and_format
from alps_app.io.radargram import Radargram

_HEADER_KEYS = (
    "rh_nchan",
    "rh_nsamp",
    "rh_bits",
    "rhf_range",
    "rhf_position",
    "rhb_cdt",
    "rh_system",
)


def _finite_or_none(value: float | None) -> float | None:
    return None if value is None or not math.isfinite(value) else float(value)


def _extreme(values: np.ndarray | None, fn: Any) -> float | None:
    if values is None or not np.isfinite(values).any():
        return None
    return float(fn(values[np.isfinite(values)]))


def radargram_summary(rg: Radargram, fmt: FileFormat | None = None) -> dict[str, Any]:
    """JSON-safe description of ``rg`` (None where a value is unknown; lengths in metres).

    ``fmt`` gives the ``format`` and ``n_lines`` entries (None and 1 without it).
    """
    return {
        "format": fmt.name if fmt else None,
        "n_lines": fmt.n_lines if fmt else 1,
        "n_samples": rg.n_samples,
        "n_traces": rg.n_traces,
        "sample_interval_ns": rg.sample_interval_ns,
        "range_ns": rg.range_ns,
        "first_sample": rg.first_sample,
        "channel": rg.channel,
        "permittivity": rg.permittivity,
        "frequency_mhz": rg.frequency_mhz,
        "antenna": rg.antenna,
        "scans_per_m": rg.scans_per_m,
        "scans_per_s": rg.scans_per_s,
        "gps_fraction": rg.gps_fraction,
        "lat_min": _extreme(rg.lat, np.min),
        "lat_max": _extreme(rg.lat, np.max),
        "lon_min": _extreme(rg.lon, np.min),
        "lon_max": _extreme(rg.lon, np.max),
        "length_m": _finite_or_none(rg.length_m),
        "start_time_posix_s": _extreme(rg.trace_time, np.min),
        "sources": list(rg.sources),
        "history": [s.to_dict() for s in rg.history],
        "header": {k: rg.header[k] for k in _HEADER_KEYS if k in rg.header},
    }


def _text(summary: dict[str, Any]) -> str:
    s = summary
    length = "unknown" if s["length_m"] is None else f"{s['length_m'] / 1000:.3f} km"
    lines = [
        f"file:        {', '.join(s['sources'])}",
        f"format:      {s['format']} ({s['n_lines']} line{'s' if s['n_lines'] != 1 else ''})",
        f"size:        {s['n_samples']} samples x {s['n_traces']} traces (channel {s['channel']})",
        f"time axis:   {s['sample_interval_ns']:g} ns/sample, {s['range_ns']:g} ns window",
        f"antenna:     {s['antenna'] or '?'} ({s['frequency_mhz'] or '?'} MHz), "
        f"eps_r {s['permittivity']:g}",
        f"GPS:         {s['gps_fraction']:.1%} of traces, length {length}",
    ]
    if s["lat_min"] is not None and s["lon_min"] is not None:
        lines.append(
            f"extent:      lat {s['lat_min']:.6f}..{s['lat_max']:.6f}, "
            f"lon {s['lon_min']:.6f}..{s['lon_max']:.6f}"
        )
    lines += [f"header:      {k} = {v}" for k, v in s["header"].items()]
    lines += [f"history:     {h['name']} {h['params']}" for h in s["history"]]
    return "\n".join(lines)


def add_selection_arguments(p: argparse.ArgumentParser) -> None:
    """``--channel``, ``--line`` and ``--component``: which profile of a file to read."""
    p.add_argument(
        "--channel", type=int, default=0, help="channel of a multi-channel DZT or BSI file (0)"
    )
    p.add_argument(
        "--line", type=int, default=0, help="line of a BSI file, receiver of a gprMax file (0)"
    )
    p.add_argument("--component", default=None, help="field component of a gprMax file (Ez)")


def run(args: argparse.Namespace) -> int:
    rg, fmt = read_radargram_and_format(
        args.file,
        channel=args.channel,
        line=args.line,
        component=args.component,
        header_only=True,
    )
    summary = radargram_summary(rg, fmt)
    print(json.dumps(summary, indent=2) if args.json else _text(summary))
    return 0


def register(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("file", help="radargram file")
    add_selection_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print a JSON object instead of text")
    parser.set_defaults(func=run)
