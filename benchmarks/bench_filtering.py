"""Crust time against filter time on uniform torus (or sphere, knot) samples.

Usage: python benchmarks/bench_filtering.py [--sizes 100k,1M] [--repeats 3] [--shape torus]

Prints, per size, the median wall-clock seconds of the raw crust (`crustmesh.reconstruct`:
Delaunay, poles, crust) and of `filter_crust` on its output, and their ratio (target <= 0.30).
"""

from __future__ import annotations

import argparse
import statistics
import time

from _common import parse_sizes

import crustmesh
from crustmesh import datasets
from crustmesh.filtering import filter_crust
from crustmesh.quality import mesh_topology


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="100k,1M")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--shape", choices=("torus", "sphere", "knot"), default="torus")
    args = parser.parse_args()
    print(f"{'points':>9} {'crust s':>9} {'filter s':>9} {'ratio':>6}  watertight genus  "
          "steps (s, last run)")
    for n in parse_sizes(args.sizes):
        points = getattr(datasets, args.shape)(n, rng=0).points
        crust_times, filter_times = [], []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            mesh = crustmesh.reconstruct(points, filter=None)
            crust_times.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            result = filter_crust(points, mesh.faces, mesh.vertex_data["pole_vector"])
            filter_times.append(time.perf_counter() - t0)
        crust, filt = statistics.median(crust_times), statistics.median(filter_times)
        topo = mesh_topology(result.faces, len(points))
        steps = ", ".join(f"{k} {v:.2f}" for k, v in result.timings.items() if k != "total")
        print(f"{n:>9} {crust:>9.2f} {filt:>9.2f} {filt / crust:>6.2f}  {topo.is_watertight!s:>10} "
              f"{topo.genus!s:>5}  {steps}", flush=True)


if __name__ == "__main__":
    main()
