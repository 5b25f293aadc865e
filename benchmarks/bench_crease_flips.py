"""`recover_creases` after the default path: distance to the true surface before and after.

For each sharp shape of `bench_sharp_shapes.py`, each built-in smooth shape (`crustmesh.datasets`)
and each shared mesh given with ``--meshes`` (its vertices in, the mesh as the truth), point
count and seed: `crustmesh.reconstruct` with ``creases=False``, then `recover_creases` on its
faces. Prints one line per run (whether ``method="auto"`` turns the flips on for these samples,
flips, flips refused for a crossing, CPU seconds of the pass, the largest distance both ways in
% of the diagonal and the 1st percentile of the smallest angle, before -> after, and whether
the topology and the crossing count stayed), then per group the runs that came closer or went
farther and the median distance ratio after/before.

    python benchmarks/bench_crease_flips.py --shapes cube,wedge30,lblock --sizes 3000,10000
    python benchmarks/bench_crease_flips.py --shapes sphere,torus,knot --sizes 3000,30000 \
        --meshes fandisk.off,spot.obj --data /path/to/shared/data
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import defaultdict
from pathlib import Path

import numpy as np
from _common import HERE
from bench_sharp_shapes import SHAPES, _distance

import crustmesh
from crustmesh.filtering import recover_creases
from crustmesh.methods import choose
from crustmesh.quality import (
    mesh_topology,
    point_mesh_distance,
    sample_surface,
    self_intersections,
)

SMOOTH = ("sphere", "torus", "knot")


def smallest_angle_p1(vertices, faces):
    """1st percentile of the faces' smallest angles, degrees."""
    t = vertices[faces]
    angles = []
    for k in range(3):
        u, v = t[:, (k + 1) % 3] - t[:, k], t[:, (k + 2) % 3] - t[:, k]
        angles.append(np.degrees(np.arctan2(np.linalg.norm(np.cross(u, v), axis=1),
                                            np.einsum("ij,ij->i", u, v))))
    return float(np.percentile(np.min(angles, axis=0), 1))


def smooth_distance(sample):
    """Largest distance both ways to `sample`'s exact shape, % of the diagonal."""
    diag = sample.shape.bbox_diagonal()
    dense = sample.shape.sample(20000, rng=11).points

    def distance(vertices, faces):
        ours, _ = sample_surface(vertices, faces, 20000, rng=1)
        return 100 * max(sample.shape.distance(ours).max(),
                         point_mesh_distance(dense, vertices, faces)[0].max()) / diag

    return distance


def truth_distance(truth_vertices, truth_faces):
    """Largest distance both ways to the true mesh, % of its diagonal (bench_sharp_shapes')."""
    return lambda vertices, faces: _distance(vertices, faces, truth_vertices, truth_faces)


def run(label, points, distance, ratios):
    auto = "on " if choose(points).creases else "off"
    mesh = crustmesh.reconstruct(points, creases=False)
    vertices, faces = mesh.vertices, mesh.faces
    started = time.process_time()
    result = recover_creases(vertices, faces)
    cpu = time.process_time() - started
    rows = []
    for f in (faces, result.faces):
        topo = mesh_topology(f, len(vertices))
        rows.append((distance(vertices, f),
                     smallest_angle_p1(vertices, f), len(self_intersections(vertices, f)),
                     (topo.is_watertight, topo.genus, topo.n_components)))
    (d0, a0, x0, t0), (d1, a1, x1, t1) = rows
    ratios[label.split()[0]].append(d1 / d0 if d0 else 1.0)
    print(f"{label:24s} auto {auto} flips {result.n_flips:6d} refused {result.n_crossing:3d} "
          f"cpu {cpu:6.3f} s "
          f"distance {d0:.3f}% -> {d1:.3f}% angle p1 {a0:.2f} -> {a1:.2f} "
          f"crossings {x0} -> {x1} topology {'kept' if t0 == t1 else f'{t0} -> {t1}'}",
          flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shapes", default="cube,wedge30,lblock,cylinder,tri60,sphere,torus,knot")
    parser.add_argument("--sizes", default="3000,10000")
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--meshes", default="", help="shared mesh files, comma separated")
    parser.add_argument("--data", type=Path, default=HERE.parent.parent / "shared" / "data",
                        help="folder of --meshes (default: ../shared/data beside the repository)")
    args = parser.parse_args()
    ratios = defaultdict(list)
    for name in args.shapes.split(","):
        for n in (int(s) for s in args.sizes.split(",")):
            for seed in range(args.seeds):
                label = f"{name} {n} seed {seed}"
                if name in SMOOTH:
                    sample = getattr(crustmesh.datasets, name)(n, rng=seed)
                    run(label, sample.points, smooth_distance(sample), ratios)
                    continue
                truth_vertices, truth_faces = SHAPES[name]()
                points, _ = sample_surface(truth_vertices, truth_faces, n,
                                           rng=np.random.default_rng(seed))
                run(label, points, truth_distance(truth_vertices, truth_faces), ratios)
    for file in filter(None, args.meshes.split(",")):
        truth = crustmesh.read_mesh(Path(args.data) / file)
        run(file, truth.vertices, truth_distance(truth.vertices, truth.faces), ratios)
    for name, values in ratios.items():
        closer = sum(r < 1 - 1e-9 for r in values)
        farther = sum(r > 1 + 1e-9 for r in values)
        print(f"{name}: {len(values)} runs, closer {closer}, farther {farther}, median distance "
              f"after/before {statistics.median(values):.3f}")


if __name__ == "__main__":
    main()
