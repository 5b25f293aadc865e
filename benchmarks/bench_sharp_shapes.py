"""Sharp-edged and thin closed shapes: the crust filter with and without its Delaunay patches.

Uniform random samples of a unit cube, a cylinder (radius 0.5, height 1), a thin box
(1 x 1 x 0.05) and a thin disk (radius 0.5, height 0.03), none used by the tests. For each
shape, point count and seed the raw crust is filtered twice: with ``max_delaunay_edges=0`` (no
Delaunay patches) and by default. A run succeeds when the mesh is watertight, in one component
and of genus 0. Prints one line per run (boundary loops and edges, components, genus, crossing
face pairs, samples in no face, loops the Delaunay patches closed), then the failure counts.

    python benchmarks/bench_sharp_shapes.py --sizes 3000,10000,20000 --seeds 3
"""

from __future__ import annotations

import argparse

import numpy as np

import crustmesh
from crustmesh.filtering import filter_crust
from crustmesh.quality import mesh_topology, self_intersections


def box(n, size, rng):
    """(n, 3) uniform samples of the surface of the box [0, size]."""
    size = np.asarray(size, dtype=float)
    areas = np.array([size[1] * size[2], size[0] * size[2], size[0] * size[1]]).repeat(2)
    face = rng.choice(6, n, p=areas / areas.sum())
    points = rng.random((n, 3)) * size
    axis = face // 2
    points[np.arange(n), axis] = np.where(face % 2, size[axis], 0.0)
    return points


def cylinder(n, radius, height, rng):
    """(n, 3) uniform samples of the closed cylinder's surface (side and both caps)."""
    side, cap = 2 * np.pi * radius * height, np.pi * radius * radius
    kind = rng.choice(3, n, p=np.array([side, cap, cap]) / (side + 2 * cap))
    angle = rng.random(n) * 2 * np.pi
    r = np.where(kind == 0, radius, radius * np.sqrt(rng.random(n)))
    z = np.where(kind == 0, rng.random(n) * height, np.where(kind == 1, 0.0, height))
    return np.c_[r * np.cos(angle), r * np.sin(angle), z]


SHAPES = {
    "cube": lambda n, rng: box(n, (1, 1, 1), rng),
    "cylinder": lambda n, rng: cylinder(n, 0.5, 1.0, rng),
    "thin_box": lambda n, rng: box(n, (1, 1, 0.05), rng),
    "thin_disk": lambda n, rng: cylinder(n, 0.5, 0.03, rng),
}
VARIANTS = {"without": {"max_delaunay_edges": 0}, "with": {}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="3000,10000,20000")
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args()
    failures = dict.fromkeys(VARIANTS, 0)
    runs = 0
    for name, make in SHAPES.items():
        for n in (int(s) for s in args.sizes.split(",")):
            for seed in range(args.seeds):
                points = make(n, np.random.default_rng(seed))
                crust = crustmesh.reconstruct(points, "crust", filter=None)
                vertices = crust.vertices
                row = []
                for label, options in VARIANTS.items():
                    result = filter_crust(vertices, crust.faces,
                                          crust.vertex_data["pole_vector"], **options)
                    topo = mesh_topology(result.faces, len(vertices))
                    ok = topo.is_watertight and topo.n_components == 1 and topo.genus == 0
                    failures[label] += not ok
                    row.append(
                        f"{label}: {'ok' if ok else 'FAIL'} loops {topo.n_boundary_loops} "
                        f"({topo.n_boundary_edges} edges) components {topo.n_components} "
                        f"genus {topo.genus} crossings "
                        f"{len(self_intersections(vertices, result.faces))} unused "
                        f"{len(vertices) - topo.n_vertices_used} delaunay "
                        f"{result.n_holes_delaunay}")
                runs += 1
                print(f"{name:9s} {n:6d} seed {seed}  " + " | ".join(row), flush=True)
    for label, count in failures.items():
        print(f"{label} Delaunay patches: {count} of {runs} runs fail")


if __name__ == "__main__":
    main()
