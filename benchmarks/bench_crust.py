"""Delaunay (CGAL vs SciPy) and the crust on uniform torus (or sphere, knot) samples.

Prints, per size: the median native and SciPy Delaunay times and their ratio, the crust's total
time (raw crust: Delaunay, poles, second Delaunay, extraction) as a multiple of one native
Delaunay of the same input, and the crust's peak resident memory. Each measurement runs in a
fresh process so peak memory is its own.

    python benchmarks/bench_crust.py --sizes 10k,100k,1M [--shape torus] [--merge-tolerance T]

"tets/pt" is the first triangulation's tetrahedra per point. "poles in" is the number of
poles the crust inserts into its second triangulation after merging, per point: without merging
(``--merge-tolerance 0``) tubes (torus, knot) put about one pole per sample along a medial
circle and an axis, whose Delaunay triangulation is of super-linear size.
"""

from __future__ import annotations

import argparse

from _common import parse_sizes, run_child

CHILD = """
import json, numpy as np
from _common import median_time
from crustmesh import datasets, reconstruct
from crustmesh.delaunay import delaunay_tetrahedra
points = getattr(datasets, "{shape}")({n}, rng=0).points
out = {{}}
if "{what}" == "native":
    out["delaunay"] = median_time(lambda: delaunay_tetrahedra(points, backend="cgal"), {repeats})
    mesh = []
    run = lambda: mesh.append(reconstruct(points, filter=None, merge_tolerance={tol}))
    out["crust"] = median_time(run, {repeats})
    out["stages"] = mesh[-1].diagnostics.timings
    out["tetrahedra"] = mesh[-1].diagnostics.n_tetrahedra
    out["poles_in"] = mesh[-1].diagnostics.n_poles - mesh[-1].diagnostics.n_merged_poles
else:
    out["delaunay"] = median_time(lambda: delaunay_tetrahedra(points, backend="scipy"), {repeats})
print(json.dumps(out))
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="10k,100k,1M")
    parser.add_argument("--repeats", type=int, default=3, help="repeats below 1M points")
    parser.add_argument("--scipy-max", default="1M", help="largest size timed with SciPy")
    parser.add_argument(
        "--memory-gb",
        type=float,
        default=16.0,
        help="address-space limit per measurement (default: 16)",
    )
    parser.add_argument("--shape", choices=("torus", "sphere", "knot"), default="torus")
    parser.add_argument(
        "--merge-tolerance", type=float, default=None, help="crust pole merging (default: 0.1)"
    )
    args = parser.parse_args()
    scipy_max = parse_sizes(args.scipy_max)[0]
    header = (
        f"{'points':>9} {'tets/pt':>7} {'poles in/pt':>11} {'cgal s':>8} {'scipy s':>8} "
        f"{'scipy/cgal':>10} {'crust s':>8} {'crust/cgal':>10} {'crust peak GB':>13}"
    )
    print(header)
    print("-" * len(header))
    for n in parse_sizes(args.sizes):
        repeats = args.repeats if n < 1_000_000 else 1
        child = CHILD.format(
            n=n, shape=args.shape, what="native", repeats=repeats, tol=args.merge_tolerance
        )
        native = run_child(child, args.memory_gb)
        if "error" in native:
            print(f"{n:9d} crustmesh failed: {native['error']}", flush=True)
            continue
        scipy = None
        if n <= scipy_max:
            child = CHILD.format(
                n=n, shape=args.shape, what="scipy", repeats=repeats, tol=None
            )
            scipy = run_child(child, args.memory_gb)
            if "error" in scipy:
                print(f"{'':9} scipy failed: {scipy['error']}", flush=True)
                scipy = None
        scipy_s = f"{scipy['delaunay']:8.2f}" if scipy else f"{'-':>8}"
        ratio = f"{scipy['delaunay'] / native['delaunay']:10.1f}" if scipy else f"{'-':>10}"
        print(
            f"{n:9d} {native['tetrahedra'] / n:7.1f} {native['poles_in'] / n:11.3f} "
            f"{native['delaunay']:8.2f} {scipy_s} {ratio} "
            f"{native['crust']:8.2f} {native['crust'] / native['delaunay']:10.2f} "
            f"{native['peak_gb']:13.2f}",
            flush=True,
        )
        stages = ", ".join(f"{k} {v:.2f}" for k, v in native["stages"].items())
        print(f"{'':9} stages (s): {stages}", flush=True)


if __name__ == "__main__":
    main()
