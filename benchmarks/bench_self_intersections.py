"""Crossing faces and open edges of the default reconstruction, on the shared data and the shapes.

For each input, ``crustmesh.reconstruct(points)`` with its defaults, then: the pairs of faces that
intersect (``crustmesh.quality.self_intersections``, CGAL), how many of them involve a face that
is not a crust triangle (a hole-filling patch), the boundary edges left, watertight and the genus.
A face is a patch when it is not a triangle of the raw crust (``filter=None``) of the same points.

Inputs: the closed objects of ``../shared/data`` (or ``$CRUSTMESH_DATA``; the vertices of the
meshes, the samples of the point sets) and the built-in ``sphere``, ``torus``, ``knot`` (``--n``
samples, default 20,000), clean and with Gaussian noise of each ``--noise`` fraction of the
bounding-box diagonal (default 0.001).

    python benchmarks/bench_peers_self_intersections.py
    python benchmarks/bench_peers_self_intersections.py --inputs torus,knot --noise 0.001,0.0025
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

REAL = ("spot.obj", "fertility.off", "bunny.ply", "armadillo.obj", "fandisk.off", "knot.mat",
        "block.mat", "hippo.mat", "knot.pts", "hotdogs.pts")
SHAPES = ("sphere", "torus", "knot")


def data_dir() -> Path:
    env = os.environ.get("CRUSTMESH_DATA")
    return Path(env) if env else Path(__file__).resolve().parents[2] / "shared" / "data"


def load(name: str, n: int, noise: float, seed: int) -> np.ndarray:
    import crustmesh

    if name in SHAPES:
        return getattr(crustmesh.datasets, name)(n, noise=noise, rng=seed).points
    path = data_dir() / name
    if path.suffix in (".mat", ".pts"):
        return crustmesh.read_points(path).points
    return crustmesh.read_mesh(path).vertices


def measure(points: np.ndarray) -> dict:
    import crustmesh
    from crustmesh.quality import mesh_topology, self_intersections

    start = time.perf_counter()
    mesh = crustmesh.reconstruct(points)
    seconds = time.perf_counter() - start
    topo = mesh_topology(mesh.faces, len(mesh.vertices))
    out = {"seconds": seconds, "boundary": topo.n_boundary_edges,
           "watertight": topo.is_watertight, "genus": topo.genus, "faces": len(mesh.faces)}
    if topo.is_manifold and topo.is_oriented:
        pairs = self_intersections(mesh.vertices, mesh.faces)
        out["pairs"] = len(pairs)
        raw = crustmesh.reconstruct(points, filter=None)
        patch = ~np.isin(_keys(mesh.faces), _keys(raw.faces))
        out["patch_pairs"] = int(patch[pairs].any(axis=1).sum())
    return out


def _keys(faces: np.ndarray) -> np.ndarray:
    """One integer per face, the same for any order of its corners."""
    f = np.sort(np.asarray(faces, dtype=np.int64), axis=1)
    return (f[:, 0] * (1 << 21) + f[:, 1]) * (1 << 21) + f[:, 2]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--inputs", default=",".join(REAL + SHAPES),
                        help="comma-separated shared files and shapes (default: all)")
    parser.add_argument("--n", type=int, default=20_000, help="samples per shape")
    parser.add_argument("--noise", default="0.001",
                        help="comma-separated noise levels for the shapes besides 0")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    names = [s.strip() for s in args.inputs.split(",") if s.strip()]
    levels = [0.0] + [float(x) for x in args.noise.split(",") if x.strip()]
    header = (f"{'input':<16} {'noise':>6} {'faces':>8} {'crossing pairs':>14} "
              f"{'with a patch':>12} {'boundary edges':>14} {'watertight':>10} {'genus':>5} "
              f"{'time s':>7}")
    print(header)
    print("-" * len(header))
    totals = {"pairs": 0, "boundary": 0}
    for name in names:
        if name not in SHAPES and not (data_dir() / name).is_file():
            print(f"{name:<16} skipped: not found in {data_dir()}", file=sys.stderr)
            continue
        for noise in levels if name in SHAPES else [0.0]:
            r = measure(load(name, args.n, noise, args.seed))
            totals["pairs"] += r.get("pairs", 0)
            totals["boundary"] += r["boundary"]
            print(f"{name:<16} {noise:6.4f} {r['faces']:8d} {r.get('pairs', 'n/a'):>14} "
                  f"{r.get('patch_pairs', 'n/a'):>12} {r['boundary']:14d} "
                  f"{'yes' if r['watertight'] else 'no':>10} {str(r['genus']):>5} "
                  f"{r['seconds']:7.2f}", flush=True)
    print(f"{'total':<16} {'':6} {'':8} {totals['pairs']:14d} {'':12} {totals['boundary']:14d}")


if __name__ == "__main__":
    main()
