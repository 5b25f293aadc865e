"""Peak memory of `reconstruct` per input point, the figures behind the memory guard.

Each measurement runs in a fresh process (`_common.run_child`): its peak resident memory
(VmHWM) minus that of a process that only imported crustmesh and drew the same points, divided
by the point count, for the default crust and the power crust.

    python benchmarks/bench_memory.py --sizes 50k,100k,200k [--shapes knot,torus,sphere]

`crustmesh._memory.BYTES_PER_POINT` holds the largest figure per method measured this way.
"""

from __future__ import annotations

import argparse

from _common import parse_sizes, run_child

CHILD = """
import json
from crustmesh import datasets, reconstruct
points = getattr(datasets, "{shape}")({n}, rng=0).points
if "{method}" != "baseline":
    reconstruct(points, "{method}")
print(json.dumps({{}}))
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="50k,100k,200k")
    parser.add_argument("--shapes", default="knot,torus,sphere")
    parser.add_argument("--methods", default="crust,powercrust")
    args = parser.parse_args()
    print(f"{'shape':<7} {'points':>8} {'method':<11} {'peak GB':>8} {'bytes/point':>12}")
    for shape in args.shapes.split(","):
        for n in parse_sizes(args.sizes):
            base = run_child(CHILD.format(shape=shape, n=n, method="baseline"))["peak_gb"]
            for method in args.methods.split(","):
                got = run_child(CHILD.format(shape=shape, n=n, method=method))
                if "error" in got:
                    print(f"{shape:<7} {n:>8} {method:<11} {got['error']}")
                    continue
                per_point = (got["peak_gb"] - base) * 1e9 / n
                print(f"{shape:<7} {n:>8} {method:<11} {got['peak_gb']:>8.3f} {per_point:>12.0f}",
                      flush=True)


if __name__ == "__main__":
    main()
