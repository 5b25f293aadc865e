"""Tiled cocone (`crustmesh.tiles`) against the whole run, on 1 and 2 local worker processes.

Prints, per size, shape and tile count: wall time of the whole run and of the tiled run on each
worker count (and the speed-up of 2 workers over 1), the CPU seconds of the tiled run (the
driver's outside the tiles stage plus all workers'), its CPU lower bound on dedicated cores (the
driver's outside the tiles stage plus the busiest worker's) and the speed-up by that bound, the
1-minute load average at the end of the run, peak resident memory during `reconstruct` (with the
input points resident; making them is not counted) of the whole run and of the tiled run's
driver, and of the tiled run's largest worker (all its tasks, the hull included), points per
second per worker, the halo overhead (points triangulated over all tiles / points; 1 would be no
halo), the largest tile (core and halo) over the points and over its share N / tiles, the most
rounds a tile needed, the decisions the tiles left uncertain, the share of the whole run's faces
the tiled run has, and a linear projection of the time for 100M and 1,000M points on N workers
at the measured rate. Each run is a fresh process; the tiled runs start their own
`LocalCluster`. With ``--repeats R`` every configuration runs R times, the worker counts
interleaved, and the medians are printed. `--no-whole` skips the whole run (for sizes one
machine cannot run whole).

    python benchmarks/bench_tiles.py --sizes 500k,1M,10M [--shapes torus,knot] [--tiles 8,27]
                                     [--workers 1,2] [--repeats 3] [--project-workers 16]

The CPU figures matter on a shared machine: there the wall time measures the other jobs too.
The lower bound leaves out the time a worker waits for the other (the cloud's hull is one task),
so its speed-up is an upper bound of what dedicated cores would give.
The projection assumes the per-point rate and the halo overhead stay as measured (the halo is a
few spacings plus cubes around the samples a tile cannot certify, so it shrinks against the
core as tiles grow).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from pathlib import Path

import numpy as np
from _common import parse_sizes, run_child

WHOLE = """
import json, os, time, numpy as np
from crustmesh import datasets, reconstruct
from _common import reset_peak_memory, peak_memory_gb
points = getattr(datasets, "{shape}")({n}, rng=0).points
reset_peak_memory()
start, cpu_start = time.perf_counter(), time.process_time()
mesh = reconstruct(points, "cocone")
seconds, cpu = time.perf_counter() - start, time.process_time() - cpu_start
peak = peak_memory_gb()
np.save("{faces}", np.sort(mesh.faces, axis=1))
d = mesh.diagnostics
print(json.dumps({{"seconds": seconds, "cpu": cpu, "watertight": bool(d.is_watertight),
                  "genus": d.genus, "load": os.getloadavg()[0], "run_gb": peak}}))
"""

TILED = """
import json, logging, os, resource, time, numpy as np
os.environ["CRUSTMESH_MEMORY_CHECK"] = "0"
from distributed import Client, LocalCluster
from crustmesh import datasets, reconstruct
from _common import reset_peak_memory, peak_memory_gb

def worker_usage():
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime, usage.ru_maxrss * 1024

class TilesStage(logging.Handler):
    cpu = {{}}
    def emit(self, record):
        if getattr(record, "stage", None) == "tiles":
            self.cpu[getattr(record, "event", "")] = time.process_time()

if __name__ == "__main__":
    stages = logging.getLogger("crustmesh.stages")
    stages.setLevel(logging.INFO)
    stages.addHandler(TilesStage())
    points = getattr(datasets, "{shape}")({n}, rng=0).points
    with LocalCluster(n_workers={workers}, threads_per_worker=1, processes=True,
                      dashboard_address=":0") as cluster, Client(cluster) as client:
        before = client.run(worker_usage)
        reset_peak_memory()
        start, cpu_start = time.perf_counter(), time.process_time()
        mesh = reconstruct(points, "cocone", tiles={tiles!r}, scheduler=client)
        seconds, driver_cpu = time.perf_counter() - start, time.process_time() - cpu_start
        driver_gb = peak_memory_gb()
        after = client.run(worker_usage)
    driver_cpu -= TilesStage.cpu["end"] - TilesStage.cpu["start"]
    worker_cpu = [after[w][0] - before[w][0] for w in after]
    np.save("{faces}", np.sort(mesh.faces, axis=1))
    d = mesh.diagnostics
    print(json.dumps({{"seconds": seconds, "watertight": bool(d.is_watertight),
                      "genus": d.genus, "tiling": d.tiling, "driver_gb": driver_gb,
                      "driver_cpu": driver_cpu, "worker_cpu": worker_cpu,
                      "worker_gb": max(a[1] for a in after.values()) / 1e9,
                      "load": os.getloadavg()[0]}}))
"""


def identical_share(whole: Path, tiled: Path) -> float:
    """Share of the whole run's faces (rows of sorted vertex ids) that the tiled run has."""
    a, b = np.load(whole), np.load(tiled)
    if not len(a):
        return float("nan")
    both = np.concatenate([np.unique(a, axis=0), np.unique(b, axis=0)])
    _, counts = np.unique(both, axis=0, return_counts=True)
    return float((counts == 2).sum()) / len(np.unique(a, axis=0))


def tiled_figures(run: dict) -> dict:
    """Add a tiled run's CPU seconds (all) and CPU lower bound on dedicated cores to `run`."""
    run["cpu"] = run["driver_cpu"] + sum(run["worker_cpu"])
    run["cpu_bound"] = run["driver_cpu"] + max(run["worker_cpu"])
    return run


def median_of(runs: list[dict], key: str) -> float:
    """Median of `key` over `runs`."""
    return statistics.median(run[key] for run in runs)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="200k")
    parser.add_argument("--shapes", default="torus,knot")
    parser.add_argument("--tiles", default="8", help="tile counts, or 'auto' (default: 8)")
    parser.add_argument("--workers", default="1,2", help="worker process counts (default: 1,2)")
    parser.add_argument("--repeats", type=int, default=1,
                        help="runs of each configuration, worker counts interleaved; medians "
                             "are printed (default: 1)")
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
          f"{'cpu s':>8} {'cpu LB':>8} {'x1 cpu':>6} {'load':>5} "
          f"{'peak GB':>8} {'drv GB':>7} {'wk GB':>6} {'pt/s/wk':>9} {'halo x':>7} "
          f"{'tile/N':>7} {'tile/sh':>7} {'rnd':>4} {'unc':>6} {'same %':>8} {'closed':>6} "
          f"{'genus':>5} {'100M s':>8} {'1000M s':>9}")
    with tempfile.TemporaryDirectory() as tmp:
        for shape in args.shapes.split(","):
            for n in parse_sizes(args.sizes):
                whole_faces = Path(tmp) / f"whole-{shape}-{n}.npy"
                if not args.no_whole:
                    wholes = [run_child(WHOLE.format(shape=shape, n=n, faces=whole_faces),
                                        args.memory_gb) for _ in range(args.repeats)]
                    failed = [w["error"] for w in wholes if "error" in w]
                    if failed:
                        print(f"{shape:6} {n:>9} whole run failed: {failed[0]}")
                        continue
                    seconds = median_of(wholes, "seconds")
                    whole = wholes[-1]
                    print(f"{shape:6} {n:>9} {'-':>5} {'-':>3} {seconds:8.1f} "
                          f"{'':>6} {median_of(wholes, 'cpu'):8.1f} {'':>8} {'':>6} "
                          f"{median_of(wholes, 'load'):5.1f} {median_of(wholes, 'run_gb'):8.2f} "
                          f"{'':>7} {'':>6} {n / seconds:9.0f} {'':>7} {'':>7} {'':>7} {'':>4} "
                          f"{'':>6} {'100':>8} {'yes' if whole['watertight'] else 'no':>6} "
                          f"{whole['genus']!s:>5}", flush=True)
                for tiles in tile_counts:
                    runs: dict[int, list[dict]] = {w: [] for w in workers}
                    for _ in range(args.repeats):
                        for w in workers:
                            faces = Path(tmp) / f"tiled-{shape}-{n}-{tiles}-{w}.npy"
                            run = run_child(TILED.format(shape=shape, n=n, tiles=tiles,
                                                         workers=w, faces=faces),
                                            args.memory_gb)
                            if "error" in run:
                                print(f"{shape:6} {n:>9} {tiles!s:>5} {w:>3} failed: "
                                      f"{run['error']}", flush=True)
                                continue
                            runs[w].append(tiled_figures(run))
                    single = runs[workers[0]] if workers[0] == 1 else []
                    for w in workers:
                        if not runs[w]:
                            continue
                        seconds = median_of(runs[w], "seconds")
                        bound = median_of(runs[w], "cpu_bound")
                        speedup, cpu_speedup = f"{'':>6}", f"{'':>6}"
                        if single and w > 1:
                            speedup = f"{median_of(single, 'seconds') / seconds:6.2f}"
                            cpu_speedup = f"{median_of(single, 'cpu_bound') / bound:6.2f}"
                        rate = n / seconds / w
                        run = runs[w][-1]
                        faces = Path(tmp) / f"tiled-{shape}-{n}-{tiles}-{w}.npy"
                        tiling = run["tiling"]
                        halo = tiling["points_triangulated"] / n
                        largest = tiling["largest_tile"]
                        share = largest / (n / tiling["n_tiles"])
                        same = (float("nan") if args.no_whole
                                else 100 * identical_share(whole_faces, faces))
                        big = [size / (rate * args.project_workers) for size in (1e8, 1e9)]
                        print(f"{shape:6} {n:>9} {tiling['n_tiles']:>5} {w:>3} {seconds:8.1f} "
                              f"{speedup} {median_of(runs[w], 'cpu'):8.1f} {bound:8.1f} "
                              f"{cpu_speedup} {median_of(runs[w], 'load'):5.1f} {'':>8} "
                              f"{median_of(runs[w], 'driver_gb'):7.2f} "
                              f"{median_of(runs[w], 'worker_gb'):6.2f} {rate:9.0f} {halo:7.2f} "
                              f"{largest / n:7.3f} {share:7.2f} {tiling['max_rounds']:>4} "
                              f"{tiling['n_uncertain']:>6} {same:8.3f} "
                              f"{'yes' if run['watertight'] else 'no':>6} {run['genus']!s:>5} "
                              f"{big[0]:8.0f} {big[1]:9.0f}", flush=True)
    print(f"(medians of {args.repeats} run(s); cpu s: the driver outside the tiles stage plus "
          "all workers; cpu LB: the driver outside the tiles stage plus the busiest worker; "
          "drv GB: the driver's peak during reconstruct; projection: points / (measured points "
          f"per second per worker x {args.project_workers} workers), at the measured halo "
          "overhead)")


if __name__ == "__main__":
    main()
