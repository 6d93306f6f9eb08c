"""``alps-cli quicklook FILE... --out-dir DIR [--recipe R] [--layers SESSION]``: one PNG per file.

Each picture is the radargram through the default display transform of the window
(:mod:`alps_app.processing.display`: DC offset removed, AGC, contrast from the data below the
direct wave), with two-way time below the surface on the left axis, depth on the right one,
along-track distance (or trace number for a file without a moving track) at the bottom, the
surface pick dashed and the layers of a session, if given. A file that cannot be read is
reported on standard error and skipped; the exit code is 1 when any file was skipped.
Pictures are full-colour PNGs drawn by matplotlib's Agg canvas (no GUI toolkit).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from alps_app.atomic import atomic_write
from alps_app.errors import ALPSError
from alps_app.io import read_radargram
from alps_app.io.radargram import Radargram
from alps_app.picking.layers import LayerSet
from alps_app.resources import recipe_presets

FIGURE_INCHES = (12.0, 6.0)
DPI = 110
KM_ABOVE_M = 2000.0
"""Tracks longer than this (m) are labelled in km."""


def _x_axis(rg: Radargram) -> tuple[np.ndarray, str]:
    """Horizontal coordinate of every trace and its label: distance when the track moves."""
    from alps_app.processing.summary import trace_spacing_m

    d = rg.distance_m()
    ok = np.isfinite(d)
    if ok.sum() > 1 and np.nanmax(d) > np.nanmin(d) and np.isfinite(trace_spacing_m(rg)):
        idx = np.arange(rg.n_traces)
        d = np.interp(idx, idx[ok], d[ok])
        if d[-1] - d[0] > KM_ABOVE_M:
            return d / 1000.0, "Along-track distance (km)"
        return d, "Along-track distance (m)"
    return np.arange(rg.n_traces, dtype=float), "Trace"


def render_quicklook(
    rg: Radargram, out: Path, title: str, layerset: LayerSet | None = None
) -> Path:
    """Draw ``rg`` (and the layers of ``layerset``) into the PNG ``out``, atomically."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    # the display chain imports scipy.signal: only when a quicklook is drawn, not on --help
    from alps_app.processing.display import DisplayTransform, display_image, display_levels
    from alps_app.processing.surface import surface_rows

    surface = layerset.ref.surface_rows() if layerset is not None else surface_rows(rg)
    transform = DisplayTransform()
    image = display_image(rg, transform, surface)
    lo, hi = display_levels(image, rg, transform, surface)
    x, x_label = _x_axis(rg)
    t0 = float(np.median(surface))
    dt = rg.sample_interval_ns
    top, bottom = (-0.5 - t0) * dt, (rg.n_samples - 0.5 - t0) * dt
    half = (x[-1] - x[0]) / max(rg.n_traces - 1, 1) / 2 if rg.n_traces > 1 else 0.5

    fig = Figure(figsize=FIGURE_INCHES, dpi=DPI)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    ax.imshow(
        image,
        cmap="gray",
        vmin=lo,
        vmax=hi,
        aspect="auto",
        interpolation="antialiased",
        extent=(x[0] - half, x[-1] + half, bottom, top),
    )
    ax.plot(x, (surface - t0) * dt, "--", color=(0.0, 0.75, 1.0), lw=1, label="surface")
    if layerset is not None:
        for layer in layerset:
            y = np.where(layer.picks >= 0, (layer.picks - t0) * dt, np.nan)
            ax.plot(x, y, color=layer.colour, lw=1.5, label=layer.name or f"layer {layer.id}")
        ax.legend(loc="lower right", fontsize="small")
    ax.set_xlabel(x_label)
    ax.set_ylabel("Two-way time below the surface (ns)")
    velocity = rg.velocity_m_per_ns / 2.0
    depth = ax.secondary_yaxis(
        "right", functions=(lambda t: np.asarray(t) * velocity, lambda z: np.asarray(z) / velocity)
    )
    depth.set_ylabel(f"Depth (m, relative permittivity {rg.permittivity:.3g})")
    ax.set_title(title, fontsize="medium")
    fig.tight_layout()
    return atomic_write(out, lambda tmp: fig.savefig(tmp, format="png"))


def _title(path: Path, rg: Radargram) -> str:
    antenna = f", {rg.frequency_mhz:g} MHz" if rg.frequency_mhz else ""
    steps = ", ".join(s.name for s in rg.history) or "raw"
    return f"{path.name}: {rg.n_traces} traces x {rg.n_samples} samples{antenna} ({steps})"


def _layers_for(session: LayerSet | None, rg: Radargram, path: Path) -> LayerSet | None:
    """The session's layers when they were picked on this file's traces (else a note)."""
    if session is None:
        return None
    if session.n_traces != rg.n_traces:
        print(
            f"alps-cli quicklook: {path.name}: the session's layers cover {session.n_traces} "
            f"traces, the file {rg.n_traces}; drawn without layers",
            file=sys.stderr,
        )
        return None
    return session


def run(args: argparse.Namespace) -> int:
    """Write one PNG per readable input file into ``args.out_dir``."""
    from alps_app.picking.session import load_session
    from alps_app.processing import apply_recipe, load_recipe  # scipy.signal: not on --help

    recipe = load_recipe(args.recipe) if args.recipe else None
    session = load_session(args.layers) if args.layers else None
    out_dir = Path(args.out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    failed = 0
    for path in args.files:
        try:
            rg = read_radargram(path)
            if recipe is not None:
                rg = apply_recipe(rg, recipe)
            out = render_quicklook(
                rg, out_dir / f"{path.stem}.png", _title(path, rg), _layers_for(session, rg, path)
            )
        except (ALPSError, OSError) as exc:
            failed += 1
            print(f"alps-cli quicklook: skipped {path}: {exc}", file=sys.stderr)
            continue
        print(f"wrote {out}", file=sys.stderr)
    if failed:
        print(f"alps-cli quicklook: {failed} of {len(args.files)} file(s) skipped", file=sys.stderr)
    return 1 if failed else 0


def register(parser: argparse.ArgumentParser) -> None:
    """Add the ``quicklook`` sub-command."""
    parser.description = "Write one full-colour PNG per radargram, drawn as the window shows it."
    parser.add_argument("files", nargs="+", type=Path, metavar="FILE", help="radargrams")
    parser.add_argument("--out-dir", type=Path, required=True, help="folder for the PNGs")
    parser.add_argument(
        "--recipe",
        help=f"process first: preset ({', '.join(recipe_presets())}) or TOML/JSON recipe file",
    )
    parser.add_argument(
        "--layers", type=Path, metavar="SESSION", help="draw the layers of this session file"
    )
    parser.set_defaults(func=run)
