"""Oriented normals: crustmesh.normals against Open3D's estimate-and-orient, side by side.

Usage: python benchmarks/bench_normals.py [--sizes 100k,1M] [--shapes sphere,torus,knot]
       [--methods crust,cocone,open3d] [--k 30] [--timeout 1800]

For each built-in shape (``crustmesh.datasets``, ``rng=0``) and size, every method runs in its
own interpreter (so a crash, a hang past ``--timeout`` or running out of memory becomes a row,
not the end of the run) on the same samples:

- ``crust``: ``crustmesh.normals(points, "crust")`` (the crust + umbrella filter orients them);
- ``cocone``: ``crustmesh.normals(points)`` (its default: the cocone + umbrella filter);
- ``open3d``: ``estimate_normals(KDTreeSearchParamKNN(k))`` then
  ``orient_normals_consistent_tangent_plane(k)``, the way Open3D's documentation orients a
  cloud without a viewpoint (``k`` = ``--k``, default 30, estimate_normals' own default).

Columns: wall-clock seconds of the call (imports and sampling excluded), the share of normals
pointing outward (positive dot product with the shape's analytic outward normal; Open3D's
orientation has no notion of outside, so its share is also given flipped as a whole, "best
sign", which is what a user could get by flipping everything), the median angle to the true
normal (degrees, of the unflipped normals; "best sign" median in brackets), and the peak resident
memory of the child. Targets from the issue: >= 99.9% outward and a median under 3 degrees.
"""

from __future__ import annotations

import argparse
import json

from _common import parse_sizes, run_child

CHILD = """
import json, time
import numpy as np
from crustmesh import datasets
sample = getattr(datasets, {shape!r})({n}, rng=0)
points, truth = sample.points, sample.normals
method = {method!r}
if method == "open3d":
    import open3d as o3d
    start = time.perf_counter()
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    cloud.estimate_normals(search_param=o3d.geometry.KDTreeSearchParamKNN(knn={k}))
    cloud.orient_normals_consistent_tangent_plane({k})
    normals = np.asarray(cloud.normals)
    seconds = time.perf_counter() - start
else:
    import crustmesh
    start = time.perf_counter()
    normals = crustmesh.normals(points, method)
    seconds = time.perf_counter() - start
cos = np.clip(np.einsum("ij,ij->i", normals, truth) / np.linalg.norm(normals, axis=1), -1, 1)
angle = np.degrees(np.arccos(cos))
flip = np.mean(cos > 0) < 0.5
best = 180 - angle if flip else angle
print(json.dumps({{"seconds": seconds, "outward": float(np.mean(cos > 0)),
                  "best_outward": float(np.mean(best < 90)), "median": float(np.median(angle)),
                  "best_median": float(np.median(best))}}))
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="100k")
    parser.add_argument("--shapes", default="sphere,torus,knot")
    parser.add_argument("--methods", default="crust,cocone,open3d")
    parser.add_argument("--k", type=int, default=30, help="Open3D's neighbourhood (default 30)")
    parser.add_argument("--timeout", type=float, default=1800.0, help="seconds per run")
    parser.add_argument("--json", help="also write the rows as JSON to this file")
    args = parser.parse_args()
    methods = [m.strip() for m in args.methods.split(",")]
    print(f"{'shape':>7} {'points':>9} {'method':>7} {'time s':>8} {'outward %':>10} "
          f"{'median deg':>10} {'best-sign % (median)':>21} {'peak GB':>8}  vs crust")
    rows = []
    for n in parse_sizes(args.sizes):
        for shape in (s.strip() for s in args.shapes.split(",")):
            crust_time = None
            for method in methods:
                code = CHILD.format(shape=shape, n=n, method=method, k=args.k)
                result = run_child(code, memory_limit_gb=20.0, timeout=args.timeout)
                rows.append({"shape": shape, "n": n, "method": method, **result})
                if "error" in result:
                    print(f"{shape:>7} {n:>9} {method:>7}  failed: {result['error']}", flush=True)
                    continue
                if method == "crust":
                    crust_time = result["seconds"]
                ratio = (f"{result['seconds'] / crust_time:.2f}x"
                         if crust_time and method != "crust" else "")
                print(f"{shape:>7} {n:>9} {method:>7} {result['seconds']:>8.2f} "
                      f"{100 * result['outward']:>10.3f} {result['median']:>10.2f} "
                      f"{100 * result['best_outward']:>12.3f} ({result['best_median']:>5.2f}) "
                      f"{result['peak_gb']:>8.2f}  {ratio}", flush=True)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=2)


if __name__ == "__main__":
    main()
