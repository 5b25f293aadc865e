"""The cloud's convex hull as the tiles compute it, against one Qhull call on the whole cloud.

Prints, per shape and size: the hull's share of the points, the CPU seconds of one Qhull call
on the whole cloud (what the driver would run), of the tiles' candidates (each core's Qhull:
the sum over the tiles, and the largest, which is what one worker waits for), of the hull of
the candidates (one worker), the candidates' share of the points, the ratio whole / (largest
core + final hull) and whether both give the same vertex set. CPU times, one run each in this
process (the machine is shared).

    python benchmarks/bench_tile_hull.py --sizes 1M,3M [--shapes torus,knot] [--tiles 16]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
from _common import parse_sizes
from scipy.spatial import ConvexHull

from crustmesh import datasets
from crustmesh._normalise import Frame
from crustmesh.tiles import split_points
from crustmesh.tiles._hull import HULL_FILES, cloud_hull, core_hull_candidates


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1M")
    parser.add_argument("--shapes", default="torus,knot")
    parser.add_argument("--tiles", type=int, default=16)
    parser.add_argument("--no-whole", action="store_true", help="skip the whole-cloud Qhull")
    args = parser.parse_args()
    print(f"{'shape':6} {'points':>9} {'tiles':>5} {'hull/N':>7} {'whole s':>8} {'cand s':>7} "
          f"{'max s':>6} {'final s':>8} {'cand/N':>7} {'ratio':>6} {'same':>5}")
    for shape in args.shapes.split(","):
        for n in parse_sizes(args.sizes):
            points = getattr(datasets, shape)(n, rng=0).points
            work = Frame.of(points).forward(points)
            layout = split_points(work, args.tiles)
            with tempfile.TemporaryDirectory() as tmp:
                path = Path(tmp) / "points.npy"
                np.save(path, work[layout.order])
                seconds, candidates = [], []
                offsets = layout.offsets.tolist()
                for a, b in zip(offsets[:-1], offsets[1:], strict=True):
                    start = time.process_time()
                    candidates.append(core_hull_candidates(str(path), a, b))
                    seconds.append(time.process_time() - start)
                start = time.process_time()
                count = cloud_hull(str(path), tmp, *candidates)
                final = time.process_time() - start
                tiled = np.sort(layout.order[np.load(Path(tmp) / HULL_FILES[0])])
            whole_s, same = float("nan"), "-"
            if not args.no_whole:
                start = time.process_time()
                whole = np.sort(ConvexHull(work).vertices)
                whole_s = time.process_time() - start
                same = "yes" if np.array_equal(whole, tiled) else "NO"
            ratio = whole_s / (max(seconds) + final)
            print(f"{shape:6} {n:>9} {args.tiles:>5} {count / n:7.3f} {whole_s:8.1f} "
                  f"{sum(seconds):7.1f} {max(seconds):6.1f} {final:8.1f} "
                  f"{sum(map(len, candidates)) / n:7.3f} {ratio:6.2f} {same:>5}", flush=True)


if __name__ == "__main__":
    main()
