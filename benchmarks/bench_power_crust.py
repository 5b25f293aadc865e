"""The power crust on uniform torus (or sphere, knot) samples, against one native Delaunay.

Prints, per size: the median time of one native Delaunay of the input
(``crustmesh.delaunay.delaunay_tetrahedra``, CGAL, parallel as ``use_parallel()`` says), the
median power crust time (``power_crust``: everything from the points to the two meshes and their
topology) as a multiple of it, the power crust's own first stage (its sequential Delaunay of the
samples and 8 box corners) for a second, machine-independent reference, the surface size and
topology, the full ``reconstruct(points, "powercrust")`` ("rec": it adds the pole tests, a
Delaunay of the samples for the bad poles and the noise estimate for the small poles) as a
multiple of the Delaunay, and the peak resident memory (VmHWM) of each measurement. Every
measurement runs in a fresh process so its peak memory is its own (tracemalloc would miss the
native allocations).

    python benchmarks/bench_power_crust.py --sizes 100k,1M [--shape torus] [--repeats 3]

Both insert sequentially or both in parallel (crustmesh's policy, see
``crustmesh.delaunay.use_parallel``), so "pc/dt" compares like with like.
"""

from __future__ import annotations

import argparse

from _common import parse_sizes, run_child

CHILD = """
import json
from _common import median_time
from crustmesh import datasets
from crustmesh.delaunay import delaunay_tetrahedra
from crustmesh.methods._power_crust import power_crust
points = getattr(datasets, "{shape}")({n}, rng=0).points
out = {{}}
if "{what}" == "delaunay":
    out["seconds"] = median_time(lambda: delaunay_tetrahedra(points, backend="cgal"), {repeats})
elif "{what}" == "reconstruct":
    from crustmesh import reconstruct
    runs = []
    out["seconds"] = median_time(lambda: runs.append(reconstruct(points, "powercrust")), {repeats})
    out["stages"] = runs[-1].diagnostics.timings
else:
    runs = []
    out["seconds"] = median_time(lambda: runs.append(power_crust(points)), {repeats})
    result = runs[-1]
    d = result.surface.diagnostics
    out["stages"] = result.timings
    out["faces"] = d.n_faces
    out["vertices"] = result.surface.n_vertices
    out["poles"] = d.n_poles
    out["watertight"] = d.is_watertight
    out["manifold"] = d.is_manifold
    out["genus"] = d.genus
print(json.dumps(out))
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="100k,1M")
    parser.add_argument("--repeats", type=int, default=3, help="repeats per measurement")
    parser.add_argument(
        "--memory-gb", type=float, default=16.0,
        help="address-space limit per measurement (default: 16)",
    )
    parser.add_argument("--shape", choices=("torus", "sphere", "knot"), default="torus")
    args = parser.parse_args()
    header = (
        f"{'points':>9} {'dt s':>7} {'dt GB':>6} {'pc s':>7} {'pc/dt':>6} {'own dt s':>8} "
        f"{'pc/own dt':>9} {'pc GB':>6} {'rec/dt':>6} {'rec GB':>6} {'poles':>8} {'faces':>9} "
        f"{'closed':>6} {'genus':>5}"
    )
    print(header)
    print("-" * len(header))
    for n in parse_sizes(args.sizes):
        kw = dict(n=n, shape=args.shape, repeats=args.repeats)
        dt = run_child(CHILD.format(what="delaunay", **kw), args.memory_gb)
        pc = run_child(CHILD.format(what="powercrust", **kw), args.memory_gb)
        rec = run_child(CHILD.format(what="reconstruct", **kw), args.memory_gb)
        if "error" in dt or "error" in pc or "error" in rec:
            print(f"{n:9d} failed: {dt.get('error') or pc.get('error') or rec.get('error')}",
                  flush=True)
            continue
        own = pc["stages"]["delaunay"]
        closed = "yes" if pc["watertight"] and pc["manifold"] else "no"
        print(
            f"{n:9d} {dt['seconds']:7.2f} {dt['peak_gb']:6.2f} {pc['seconds']:7.2f} "
            f"{pc['seconds'] / dt['seconds']:6.2f} {own:8.2f} {pc['seconds'] / own:9.2f} "
            f"{pc['peak_gb']:6.2f} {rec['seconds'] / dt['seconds']:6.2f} {rec['peak_gb']:6.2f} "
            f"{pc['poles']:8d} {pc['faces']:9d} {closed:>6} "
            f"{pc['genus']!s:>5}",
            flush=True,
        )
        stages = ", ".join(f"{k} {v:.2f}" for k, v in pc["stages"].items())
        print(f"{'':9} power crust stages (s, last run): {stages}", flush=True)
        stages = ", ".join(f"{k} {v:.2f}" for k, v in rec["stages"].items())
        print(f"{'':9} reconstruct stages (s, last run): {stages}", flush=True)


if __name__ == "__main__":
    main()
