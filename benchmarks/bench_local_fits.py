"""CPU seconds of one denoising step's neighbour query and local fits, native and NumPy.

One `denoise_points` step at `--k` neighbours, taken apart as `crustmesh.analysis._noise` runs
it: SciPy's cKDTree (built, then queried in chunks of 65,536 samples), the native quadric fits
of each chunk and, with ``--numpy``, the NumPy oracle of tests/analysis/_numpy_fits.py on the
same chunks (with the largest difference between the two, relative to each sample's reach).
The parts run interleaved ``--repeats`` times; CPU seconds (process time, every thread),
medians.

    python benchmarks/bench_local_fits.py --numpy armadillo.obj
    python benchmarks/bench_local_fits.py --numpy torus:1000000
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np
from _common import HERE
from _shapes import MeshTruth
from scipy.spatial import cKDTree

from crustmesh import datasets
from crustmesh.delaunay import require_native

CHUNK = 1 << 16


def load(spec: str, noise: float) -> np.ndarray:
    """A shared mesh's vertices (a file name) or a built-in shape ("torus:1000000"), noisy."""
    if ":" in spec:
        name, n = spec.split(":")
        return getattr(datasets, name)(int(n), noise=noise, rng=0).points
    return MeshTruth(HERE.parent.parent / "shared" / "data" / spec).sample(
        noise=noise, rng=1).points


def cpu(func):
    start = time.process_time()
    out = func()
    return time.process_time() - start, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("points", help="a file in /work/shared/data or shape:count")
    parser.add_argument("--noise", type=float, default=0.005, help="of the diagonal")
    parser.add_argument("--k", type=int, default=128)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--numpy", action="store_true", help="also time the NumPy oracle")
    args = parser.parse_args()
    native = require_native("bench_local_fits")
    if args.numpy:
        sys.path.insert(0, str(HERE.parent / "tests" / "analysis"))
        from _numpy_fits import quadric_fits
    pts = np.unique(load(args.points, args.noise), axis=0)
    times = {"kd-tree": [], "native fits": [], "numpy fits": []}
    worst = 0.0
    for _ in range(args.repeats):
        parts = dict.fromkeys(times, 0.0)
        parts["kd-tree"], tree = cpu(lambda: cKDTree(pts))
        for start in range(0, len(pts), CHUNK):
            seconds, (dist, index) = cpu(
                lambda: tree.query(pts[start:start + CHUNK], k=args.k, workers=-1))  # noqa: B023
            parts["kd-tree"] += seconds
            index = np.ascontiguousarray(index, dtype=np.int64)
            reach = np.ascontiguousarray(dist[:, -1])
            seconds, (_, offset) = cpu(lambda: native.quadric_fits(pts, index, reach))  # noqa: B023
            parts["native fits"] += seconds
            if args.numpy:
                seconds, (_, expected) = cpu(lambda: quadric_fits(pts, index, reach))  # noqa: B023
                parts["numpy fits"] += seconds
                worst = max(worst, float(np.max(np.abs(offset - expected) / reach[:, None])))
        for name, seconds in parts.items():
            times[name].append(seconds)
    print(f"{args.points}: {len(pts)} samples, noise {args.noise:g} x diagonal, k={args.k}, "
          f"median CPU s of {args.repeats}")
    for name, values in times.items():
        if values and (args.numpy or name != "numpy fits"):
            print(f"  {name:12s} {statistics.median(values):8.3f}   "
                  + " ".join(f"{v:.3f}" for v in values))
    if args.numpy:
        ratio = statistics.median(times["numpy fits"]) / statistics.median(times["native fits"])
        print(f"  numpy / native fits: {ratio:.1f} x; largest offset difference {worst:.2g} x "
              "reach")


if __name__ == "__main__":
    main()
