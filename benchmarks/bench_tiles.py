"""Tiled cocone (`crustmesh.tiles`) against the whole run, on 1 and 2 local worker processes.

Prints, per size, shape and tile count: wall time of the whole run and of the tiled run on each
worker count (and the speed-up of 2 workers over 1), peak resident memory of the whole run, of
the tiled run's driver and of its largest worker, points per second per worker, the halo
overhead (points triangulated over all tiles / points; 1 would be no halo), the largest tile
(core and halo) over the points and over its share N / tiles, the most rounds a tile needed,
the decisions the tiles left uncertain, the share of the whole run's faces the tiled run has,
and a linear projection of the time for 100M and 1,000M points on N workers at the measured
rate. Each run is a fresh process; the tiled runs start their own `LocalCluster`.
`--no-whole` skips the whole run (for sizes one machine cannot run whole).

    python benchmarks/bench_tiles.py --sizes 500k,1M,10M [--shapes torus,knot] [--tiles 8,27]
                                     [--workers 1,2] [--project-workers 16]

The projection assumes the per-point rate and the halo overhead stay as measured (the halo is a
few spacings plus cubes around the samples a tile cannot certify, so it shrinks against the
core as tiles grow).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np
from _common import parse_sizes, run_child

WHOLE = """
import json, time, numpy as np
from crustmesh import datasets, reconstruct
points = getattr(datasets, "{shape}")({n}, rng=0).points
start = time.perf_counter()
mesh = reconstruct(points, "cocone")
seconds = time.perf_counter() - start
np.save("{faces}", np.sort(mesh.faces, axis=1))
d = mesh.diagnostics
print(json.dumps({{"seconds": seconds, "watertight": bool(d.is_watertight), "genus": d.genus}}))
"""

TILED = """
import json, os, time, numpy as np
os.environ["CRUSTMESH_MEMORY_CHECK"] = "0"
from distributed import Client, LocalCluster
from crustmesh import datasets, reconstruct
points = getattr(datasets, "{shape}")({n}, rng=0).points
with LocalCluster(n_workers={workers}, threads_per_worker=1, processes=True,
                  dashboard_address=":0") as cluster, Client(cluster) as client:
    start = time.perf_counter()
    mesh = reconstruct(points, "cocone", tiles={tiles!r}, scheduler=client)
    seconds = time.perf_counter() - start
np.save("{faces}", np.sort(mesh.faces, axis=1))
d = mesh.diagnostics
print(json.dumps({{"seconds": seconds, "watertight": bool(d.is_watertight), "genus": d.genus,
                  "tiling": d.tiling, "tiles_s": d.timings.get("tiles", 0.0)}}))
"""


def identical_share(whole: Path, tiled: Path) -> float:
    """Share of the whole run's faces (rows of sorted vertex ids) that the tiled run has."""
    a, b = np.load(whole), np.load(tiled)
    if not len(a):
        return float("nan")
    both = np.concatenate([np.unique(a, axis=0), np.unique(b, axis=0)])
    _, counts = np.unique(both, axis=0, return_counts=True)
    return float((counts == 2).sum()) / len(np.unique(a, axis=0))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="200k")
    parser.add_argument("--shapes", default="torus,knot")
    parser.add_argument("--tiles", default="8", help="tile counts, or 'auto' (default: 8)")
    parser.add_argument("--workers", default="1,2", help="worker process counts (default: 1,2)")
    parser.add_argument("--project-workers", type=int, default=16,
                        help="N for the 100M and 1,000M projection (default: 16)")
    parser.add_argument("--memory-gb", type=float, default=64.0,
                        help="address-space limit of each run's driver (default: 64)")
    parser.add_argument("--no-whole", action="store_true",
                        help="skip the whole run (no 'same %%' then)")
    args = parser.parse_args()
    workers = [int(w) for w in args.workers.split(",")]
    tile_counts = [t if t == "auto" else int(t) for t in args.tiles.split(",")]
    print(f"{'shape':6} {'points':>9} {'tiles':>5} {'wk':>3} {'time s':>8} {'x1 wk':>6} "
          f"{'peak GB':>8} {'drv GB':>7} {'wk GB':>6} {'pt/s/wk':>9} {'halo x':>7} "
          f"{'tile/N':>7} {'tile/sh':>7} {'rnd':>4} {'unc':>6} {'same %':>8} {'closed':>6} "
          f"{'genus':>5} {'100M s':>8} {'1000M s':>9}")
    with tempfile.TemporaryDirectory() as tmp:
        for shape in args.shapes.split(","):
            for n in parse_sizes(args.sizes):
                whole_faces = Path(tmp) / f"whole-{shape}-{n}.npy"
                if not args.no_whole:
                    whole = run_child(WHOLE.format(shape=shape, n=n, faces=whole_faces),
                                      args.memory_gb)
                    if "error" in whole:
                        print(f"{shape:6} {n:>9} whole run failed: {whole['error']}")
                        continue
                    print(f"{shape:6} {n:>9} {'-':>5} {'-':>3} {whole['seconds']:8.1f} "
                          f"{'':>6} {whole['peak_gb']:8.2f} {'':>7} {'':>6} "
                          f"{n / whole['seconds']:9.0f} {'':>7} {'':>7} {'':>7} {'':>4} "
                          f"{'':>6} {'100':>8} {'yes' if whole['watertight'] else 'no':>6} "
                          f"{whole['genus']!s:>5}", flush=True)
                for tiles in tile_counts:
                    single = None
                    for w in workers:
                        faces = Path(tmp) / f"tiled-{shape}-{n}-{tiles}-{w}.npy"
                        run = run_child(TILED.format(shape=shape, n=n, tiles=tiles, workers=w,
                                                     faces=faces), args.memory_gb)
                        if "error" in run:
                            print(f"{shape:6} {n:>9} {tiles!s:>5} {w:>3} failed: {run['error']}")
                            continue
                        seconds = run["seconds"]
                        single = seconds if w == 1 else single
                        speedup = f"{single / seconds:6.2f}" if single and w > 1 else f"{'':>6}"
                        rate = n / seconds / w
                        tiling = run["tiling"]
                        halo = tiling["points_triangulated"] / n
                        largest = tiling["largest_tile"]
                        share = largest / (n / tiling["n_tiles"])
                        same = (float("nan") if args.no_whole
                                else 100 * identical_share(whole_faces, faces))
                        big = [size / (rate * args.project_workers) for size in (1e8, 1e9)]
                        print(f"{shape:6} {n:>9} {tiling['n_tiles']:>5} {w:>3} {seconds:8.1f} "
                              f"{speedup} {'':>8} {run['peak_gb']:7.2f} "
                              f"{tiling['peak_worker_rss'] / 1e9:6.2f} {rate:9.0f} {halo:7.2f} "
                              f"{largest / n:7.3f} {share:7.2f} {tiling['max_rounds']:>4} "
                              f"{tiling['n_uncertain']:>6} {same:8.3f} "
                              f"{'yes' if run['watertight'] else 'no':>6} {run['genus']!s:>5} "
                              f"{big[0]:8.0f} {big[1]:9.0f}", flush=True)
    print(f"(projection: points / (measured points per second per worker x "
          f"{args.project_workers} workers), at the measured halo overhead)")


if __name__ == "__main__":
    main()
