"""Accuracy of the tracer and its review flags against ground truth (the issue 11 figures).

Usage::

    python benchmarks/accuracy_tracer.py [--mode global|alps] [--hard-seeds 4 | 4:8]
        [--alone | --clicks]

Sample transect: every layer seeded on its true row at trace 500 of ``transect_001.DZT`` with
the GUI defaults (raw data, N/H/P 200/20/4) and propagated through the three files; per file,
the fraction of traces within 2 rows of the truth of the worst resolvable layer and the number
of resolvable layers that ever sit closer to a neighbour's truth than to their own.

Hard synthetic (:func:`alps_app.synthetic.synthetic_close_firn`, 2000 traces; ``--hard-seeds K``
takes seeds ``0..K-1``, ``--hard-seeds A:B`` seeds ``A..B-1``, e.g. ``4:8`` held out from the
seeds ``0..3`` the tracer was tuned on):
every layer seeded on its true peak at the trace nearest trace 1000 where its amplitude is at
least its median (where a user sees it and clicks; a seed inside a fade to 10 % of the layer's
strength starts on noise); over the resolvable layers, the fraction of
traces within 2 samples, and the layers following a neighbour (at least 20 traces within 2
samples of another layer while more than 4 from their own); and the same count over the
traces where the layer is observable, its amplitude at least the RMS of the noise of the
trace (from the radargram less its noise-free twin, ``noise=0``): under the core of a noise
burst (4-8 times the background) a layer is 0.1-0.2 of the noise, and a path across it
cannot follow the true shape of a steep section there. The layers of a file are traced
together (:mod:`alps_app.picking.joint_tracing`); ``--alone`` traces each alone; ``--clicks``
adds them one click at a time from the top, as the window does (each traced with the layers
clicked before it).

Flags: the share of wrong traces (more than 4 off, or untraced) that ``low_confidence`` flags,
and the share of correct traces (within 2) it flags.
"""

from __future__ import annotations

import argparse

import numpy as np

from alps_app.io import read_radargram
from alps_app.picking.commands import AddLayer
from alps_app.picking.flag_score import FlagScore
from alps_app.picking.layers import LayerSet
from alps_app.picking.propagation import propagate_transect
from alps_app.picking.tracer import PreparedRadargram, trace_layers
from alps_app.sample_truth import read_truth, read_truth_layers, sample_files
from alps_app.synthetic import synthetic_close_firn


def sample_transect(mode: str) -> None:
    files = sample_files()
    layers = read_truth_layers()
    radargrams = [read_radargram(p) for p in files]
    truths = [read_truth(p, rg.n_traces).rows for p, rg in zip(files, radargrams)]
    first = LayerSet(radargram=radargrams[0])
    for layer in layers:
        AddLayer(first, (500, int(truths[0][layer.id][500])), mode=mode, name=layer.name).do()
    sets = [first, *propagate_transect(first, radargrams[1:])]
    flags = FlagScore()
    for f, (ls, truth) in enumerate(zip(sets, truths)):
        by_name = {layer.name: layer for layer in ls}
        worst, jumps = 1.0, 0
        for layer in layers:
            if not layer.resolvable:
                continue
            picked = by_name[layer.name]
            own = np.abs(picked.picks - truth[layer.id])
            others = np.array([truth[o.id] for o in layers if o.id != layer.id])
            worst = min(worst, float(np.mean(own <= 2)))
            jumps += bool(np.any(np.abs(others - picked.picks).min(axis=0) < own))
            flags.add(picked.picks, truth[layer.id], picked.low_confidence)
        print(f"  file {f + 1}: worst resolvable layer {worst:.1%} within 2 rows, "
              f"{jumps} layer(s) nearer a neighbour")  # fmt: skip
    print(f"  resolvable layers: {flags}")


def seed_range(text: str) -> range:
    """Seeds of ``--hard-seeds``: ``K`` for ``0..K-1``, ``A:B`` for ``A..B-1``."""
    first, sep, stop = text.partition(":")
    try:
        seeds = range(int(first), int(stop)) if sep else range(int(first))
    except ValueError:
        raise argparse.ArgumentTypeError(f"not K or A:B: {text!r}") from None
    if not seeds:
        raise argparse.ArgumentTypeError(f"no seeds in {text!r}")
    return seeds


def clicked_one_by_one(rg, starts: list[tuple[int, int]], mode: str) -> list:
    """The layers added one click at a time at ``starts``, in their order, as the window adds
    them (:class:`~alps_app.picking.commands.AddLayer`: each traced with the layers clicked
    before it as its stack)."""
    layerset = LayerSet(radargram=rg)
    for start in starts:
        AddLayer(layerset, start, mode=mode).do()
    return list(layerset)


def hard_synthetic(mode: str, seeds: range, joint: bool = True, clicks: bool = False) -> None:
    within, n_layers, following, observed = [], 0, 0, 0
    flags = FlagScore()
    for seed in seeds:
        rg, truth = synthetic_close_firn(seed=seed)
        noise = rg.data - synthetic_close_firn(seed=seed, noise=0.0)[0].data
        noise_rms = np.sqrt(np.mean(noise.astype(float) ** 2, axis=0))
        starts = [truth.visible_seed(k, rg.n_traces // 2) for k in range(truth.n_layers)]
        if clicks:
            results = clicked_one_by_one(rg, starts, mode)
        else:
            results = trace_layers(PreparedRadargram(rg.data), starts, mode=mode, joint=joint)
        for k in np.flatnonzero(truth.resolvable):
            picks, own = results[k].picks, truth.peak_rows[k]
            err = np.abs(picks - own)
            others = np.delete(truth.peak_rows, k, axis=0)
            on_neighbour = (np.abs(others - picks).min(axis=0) <= 2) & (err > 4)
            within.append(float(np.mean((picks >= 0) & (err <= 2))))
            following += int(on_neighbour.sum() >= 20)
            observed += int(np.sum(on_neighbour & (truth.amplitude[k] >= noise_rms)) >= 20)
            n_layers += 1
            flags.add(picks, own, results[k].low_confidence)
    print(f"  {n_layers} resolvable layers: {np.mean(within):.1%} of traces within 2 samples "
          f"(worst layer {min(within):.1%}), {following} follow a neighbour "
          f"({following / n_layers:.1%}); {observed} counting only the traces where the "
          f"layer is observable")  # fmt: skip
    print(f"  {flags}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mode", default="global", choices=("global", "alps"))
    ap.add_argument("--hard-seeds", type=seed_range, default=range(4), metavar="K|A:B")
    ap.add_argument("--alone", action="store_true", help="hard synthetic: each layer alone")
    ap.add_argument(
        "--clicks", action="store_true", help="hard synthetic: one click per layer, top to bottom"
    )
    args = ap.parse_args(argv)
    print(f"sample transect, mode {args.mode}, GUI defaults, seeded at trace 500:")
    sample_transect(args.mode)
    seeds = args.hard_seeds
    print(f"hard synthetic (synthetic_close_firn seeds {seeds[0]}..{seeds[-1]}), {args.mode}:")
    hard_synthetic(args.mode, args.hard_seeds, joint=not args.alone, clicks=args.clicks)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
