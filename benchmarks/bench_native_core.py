"""crustmesh's native Delaunay and cocone stages against one plain sequential CGAL Delaunay.

Per size, ``--rounds`` interleaved rounds (so that load on a shared machine hits both alike) of:

- ``cgal-delaunay``: the peer of ``bench_peers.py`` (``benchmarks/native/peers.cpp``), one
  sequential ``Delaunay_triangulation_3`` (EPICK) from the whole point range;
- ``SampleTriangulation``: crustmesh's native triangulation of the same points, as
  ``reconstruct`` builds it (``native.SampleTriangulation(points, rows, None, parallel)``);
- with ``--stages``: ``reconstruct(points, method="cocone")`` and its stage timings.

Each run is its own process. Printed: the median CPU seconds (user + system of that process's
work, measured inside it; robust to other jobs on the machine) and wall seconds of each, and the
ratios to the peer's. The target of issue 9 is cocone <= 1.5 x the peer.

    python benchmarks/bench_native_core.py --sizes 300k,1M --rounds 2 [--stages]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from _common import parse_sizes, run_child
from bench_peers import build_peers

TRIANGULATION = """
import json, time, numpy as np
from crustmesh.delaunay import native_module, use_parallel
native = native_module()
points = np.load({points!r})
cpu, wall = time.process_time(), time.perf_counter()
st = native.SampleTriangulation(points, np.arange(len(points)), None, use_parallel())
print(json.dumps({{"cpu": time.process_time() - cpu, "wall": time.perf_counter() - wall,
                   "cells": st.n_cells}}))
"""

COCONE = """
import json, time, numpy as np
import crustmesh
points = np.load({points!r})
cpu, wall = time.process_time(), time.perf_counter()
mesh = crustmesh.reconstruct(points, method="cocone")
print(json.dumps({{"cpu": time.process_time() - cpu, "wall": time.perf_counter() - wall,
                   "stages": mesh.diagnostics.timings}}))
"""


def run_peer(binary: Path, points: Path) -> dict:
    """The peer's CPU seconds (the whole process: reading 24 bytes a point is negligible)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    done = subprocess.run([str(binary), "delaunay", str(points)], capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        return {"error": (done.stderr.strip().splitlines() or ["failed"])[-1]}
    out = json.loads(done.stdout.strip().splitlines()[-1])
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"cpu": cpu, "wall": out["seconds"], "cells": out["tetrahedra"]}


def median(runs: list[dict], key: str) -> float:
    return statistics.median(r[key] for r in runs)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="300k,1M")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--shape", default="torus")
    parser.add_argument("--stages", action="store_true", help="also time reconstruct(cocone)")
    parser.add_argument(
        "--cache", type=Path,
        default=Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "crustmesh-bench",
    )
    args = parser.parse_args()
    from crustmesh import datasets

    binary = build_peers(args.cache)
    for n in parse_sizes(args.sizes):
        with tempfile.TemporaryDirectory() as tmp:
            points = Path(tmp) / "points.npy"
            np.save(points, getattr(datasets, args.shape)(n, rng=0).points)
            runs: dict[str, list[dict]] = {"cgal-delaunay": [], "SampleTriangulation": []}
            if args.stages:
                runs["reconstruct cocone"] = []
            for _ in range(args.rounds):
                runs["cgal-delaunay"].append(run_peer(binary, points))
                runs["SampleTriangulation"].append(run_child(TRIANGULATION.format(points=str(points))))
                if args.stages:
                    runs["reconstruct cocone"].append(run_child(COCONE.format(points=str(points))))
        failed = {k: r["error"] for k, rs in runs.items() for r in rs if "error" in r}
        if failed:
            sys.exit(f"{args.shape} {n}: {failed}")
        peer = runs["cgal-delaunay"]
        peer_cpu, peer_wall = median(peer, "cpu"), median(peer, "wall")
        print(f"{args.shape} n={n:,} ({args.rounds} rounds, medians)")
        print(f"  {'':22s} {'cpu s':>8s} {'x peer':>7s} {'wall s':>8s} {'x peer':>7s}")
        for name, rs in runs.items():
            cpu, wall = median(rs, "cpu"), median(rs, "wall")
            print(f"  {name:22s} {cpu:8.2f} {cpu / peer_cpu:7.2f} "
                  f"{wall:8.2f} {wall / peer_wall:7.2f}")
        if args.stages:
            stages = {k: statistics.median(r["stages"][k] for r in runs["reconstruct cocone"])
                      for k in runs["reconstruct cocone"][0]["stages"]}
            print("  cocone stages (wall s, x peer wall): " + ", ".join(
                f"{k} {v:.2f} ({v / peer_wall:.2f})" for k, v in stages.items()))


if __name__ == "__main__":
    main()
