"""Cost of depth through a firn density profile, against the constant-permittivity formula.

Run with ``python benchmarks/bench_depth.py``. Every figure is printed with the ratio to a
baseline measured in the same run:

* ``DensityDepthModel.depth_m`` (Herron-Langway profile, Kovacs) of the picks of one layer of a
  20,000-trace file, and of the 10 ticks of the GUI's depth axis (one call per redraw), against
  ``ConstantPermittivity.depth_m`` of the same times;
* the CSV export of a 9-layer x 20,000-trace layer set (formatted column by column) against the
  per-cell path it replaced (a ``csv.writer`` row per pick, each cell through ``csv_cell``),
  rebuilt here as the baseline;
* the GeoPackage export of the same layer set against its CSV export;
* the crossovers of the GUI's Crossovers panel on two crossing 20,000-trace files with 9
  layers each: finding the crossing (when another file is shown) and the table rows after an
  edit (every edit), against the depth of one layer's picks.
"""

from __future__ import annotations

import csv
import tempfile
import time
from pathlib import Path

import numpy as np

from alps_app.depth import ConstantPermittivity, DensityDepthModel
from alps_app.depth.density import HerronLangwayDensity
from alps_app.io.radargram import Radargram
from alps_app.picking.crossovers import crossovers_with
from alps_app.picking.export import csv_cell, export_layers, layer_table, table_columns
from alps_app.picking.layers import Layer, LayerSet

N_TRACES = 20_000


def best_of(fn, repeat: int = 5) -> float:
    """Smallest wall time (s) of ``repeat`` calls of ``fn``."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def report(name: str, seconds: float, baseline: float) -> None:
    print(f"{name:<48} {seconds * 1e3:9.3f} ms   x{seconds / baseline:7.1f} of the baseline")


def per_cell_csv(path: Path, layerset: LayerSet) -> None:
    """The CSV export as it was written before: one ``csv_cell`` call per cell (baseline)."""
    columns = table_columns(layerset)
    with open(path, "w", newline="", encoding="utf-8") as fh:
        out = csv.writer(fh)
        out.writerow(columns)
        for layer in layerset:
            table = layer_table(layer, layerset)
            for values in zip(*(table[c] for c in columns)):
                out.writerow([csv_cell(v) for v in values])


def main() -> None:
    rng = np.random.default_rng(1)
    model = DensityDepthModel(HerronLangwayDensity(330.0, 244.0, 0.35))
    constant = ConstantPermittivity(2.0)
    picks = np.sort(rng.uniform(0, 800, N_TRACES))
    ticks = np.linspace(0, 800, 10)
    base = best_of(lambda: constant.depth_m(picks))
    report("constant permittivity, 20,000 picks", base, base)
    report("Herron-Langway profile, 20,000 picks", best_of(lambda: model.depth_m(picks)), base)
    tick_base = best_of(lambda: constant.depth_m(ticks))
    report("constant permittivity, 10 axis ticks", tick_base, tick_base)
    report(
        "Herron-Langway profile, 10 axis ticks", best_of(lambda: model.depth_m(ticks)), tick_base
    )

    lat = 72.5 + 1e-4 * np.arange(N_TRACES)
    rg = Radargram(np.zeros((4, N_TRACES), np.float32), 0.2, lat=lat, lon=np.full(N_TRACES, -38.0))
    layerset = LayerSet(radargram=rg, depth_model=model)
    for i in range(9):
        layerset.insert(Layer(id=i + 1, picks=np.full(N_TRACES, 1 + i % 3), name=f"L{i}"))
    with tempfile.TemporaryDirectory() as tmp:
        old = best_of(lambda: per_cell_csv(Path(tmp) / "old.csv", layerset), 1)
        report("CSV export per cell (old path), 9 x 20,000", old, old)
        csv_time = best_of(lambda: export_layers(Path(tmp) / "l.csv", layerset), 2)
        report("CSV export by columns, same layers", csv_time, old)
        print(f"{'  speed-up of the column-wise export':<48} {old / csv_time:9.1f} x")
        same = (Path(tmp) / "old.csv").read_bytes() == (Path(tmp) / "l.csv").read_bytes()
        print(f"{'  the two files are byte-identical':<48} {same}")
        gpkg = best_of(lambda: export_layers(Path(tmp) / "l.gpkg", layerset, "auto"), 2)
        report("GeoPackage export (EPSG:3413), same layers", gpkg, csv_time)

    # B runs east-west across A (north-south), crossing at A's trace 10,000
    lon = -38.0 + 3.3e-4 * (np.arange(N_TRACES) - N_TRACES // 2)
    other_rg = Radargram(np.zeros((4, N_TRACES), np.float32), 0.2, lat=lat[N_TRACES // 2] + 0 * lon,
                         lon=lon)  # fmt: skip
    other = LayerSet(radargram=other_rg, depth_model=model, layers=layerset.snapshot())
    depth_one = best_of(lambda: layerset.depth_m(layerset[1].picks, np.arange(N_TRACES)))
    report("depth of one layer's picks (baseline)", depth_one, depth_one)
    find = best_of(lambda: crossovers_with(layerset, [("a", layerset), ("b", other)]), 3)
    report("crossings with itself and a crossing file", find, depth_one)
    (found,) = crossovers_with(layerset, [("b", other)])
    rows = best_of(lambda: found.rows(layerset, "a"))
    report("crossover rows of 9 layers (after each edit)", rows, depth_one)


if __name__ == "__main__":
    main()
