"""Sharp-edged and thin closed shapes: the crust filter with and without its Delaunay patches.

Uniform random samples of a unit cube, a cylinder (radius 0.5, height 1), a thin box
(1 x 1 x 0.05), a thin disk (radius 0.5, height 0.03), boxes of other aspect ratios (a 2 x 1 x
0.3 slab, a 3 x 0.5 x 0.5 bar), right prisms over triangles with acute angles of 30, 45 and 60
degrees, an L-shaped block (a concave edge), a cone (an apex), and unions of boxes with concave
junctions: a column on a slab, a slab with a column above and a narrower one below (block.mat's
layout), a plus-shaped and a T-shaped profile. For each shape, point count
and seed the raw crust is filtered with ``max_delaunay_edges=0`` (no Delaunay patches, so no
handle repair either) and by default, and the samples go through the default path
(`crustmesh.reconstruct`). A run succeeds when the mesh is watertight, in one component and of
genus 0, and no two faces cross. Prints one line per run (boundary loops and edges,
components, genus, crossing face pairs, samples in no face, loops the Delaunay patches closed,
handles removed, the largest distance to the true surface in % of the diagonal), then the
failure counts.

    python benchmarks/bench_sharp_shapes.py --sizes 3000,10000,20000 --seeds 3
    python benchmarks/bench_sharp_shapes.py --shapes wedge30,cone --sizes 10000
"""

from __future__ import annotations

import argparse

import numpy as np

import crustmesh
from crustmesh.datasets import box_union
from crustmesh.filtering import filter_crust
from crustmesh.quality import mesh_topology, point_mesh_distance, sample_surface, self_intersections


def prism(polygon, height, fan=0):
    """Closed right prism over a simple counter-clockwise `polygon` ((M, 2); its triangle fan
    from vertex `fan` must lie inside it): (vertices (2M, 3), outward faces (4M - 4, 3))."""
    polygon = np.asarray(polygon, dtype=float)
    m = len(polygon)
    vertices = np.r_[np.c_[polygon, np.zeros(m)], np.c_[polygon, np.full(m, float(height))]]
    order = [(fan + k) % m for k in range(m)]
    faces = []
    for k in range(1, m - 1):
        a, b, c = order[0], order[k], order[k + 1]
        faces += [(a, c, b), (a + m, b + m, c + m)]
    for a in range(m):
        b = (a + 1) % m
        faces += [(a, b, b + m), (a, b + m, a + m)]
    return vertices, np.array(faces)


def revolved(profile, segments=128):
    """Closed surface of revolution about z of a profile [(r, z), ...] from the axis at the
    bottom to the axis at the top (r = 0 only at its ends)."""
    angle = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    vertices, rings = [], []
    for r, z in profile:
        start = len(vertices)
        if r == 0:
            vertices.append((0.0, 0.0, z))
            rings.append([start])
        else:
            vertices += list(np.c_[r * np.cos(angle), r * np.sin(angle), np.full(segments, z)])
            rings.append(list(range(start, start + segments)))
    faces = []
    for low, high in zip(rings[:-1], rings[1:], strict=True):
        for k in range(segments):
            j = (k + 1) % segments
            if len(low) == 1:
                faces.append((low[0], high[j], high[k]))
            elif len(high) == 1:
                faces.append((low[k], low[j], high[0]))
            else:
                faces += [(low[k], low[j], high[j]), (low[k], high[j], high[k])]
    return np.array(vertices), np.array(faces)


def box(size):
    return prism([(0, 0), (size[0], 0), (size[0], size[1]), (0, size[1])], size[2])


def wedge(angle_deg, length):
    """Prism over the right triangle with an acute angle of `angle_deg` at the origin."""
    return prism([(0, 0), (1, 0), (1, np.tan(np.radians(angle_deg)))], length)


SHAPES = {
    "cube": lambda: box((1, 1, 1)),
    "cylinder": lambda: revolved([(0, 0), (0.5, 0), (0.5, 1), (0, 1)]),
    "thin_box": lambda: box((1, 1, 0.05)),
    "thin_disk": lambda: revolved([(0, 0), (0.5, 0), (0.5, 0.03), (0, 0.03)]),
    "slab": lambda: box((2, 1, 0.3)),
    "bar": lambda: box((3, 0.5, 0.5)),
    "wedge30": lambda: wedge(30, 1.0),
    "wedge45": lambda: wedge(45, 0.6),
    "tri60": lambda: prism([(0, 0), (1, 0), (0.5, np.sqrt(3) / 2)], 0.4),
    "lblock": lambda: prism([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)], 0.7, fan=3),
    "cone": lambda: revolved([(0, 0), (0.5, 0), (0, 1)]),
    "column_slab": lambda: box_union([[(0, 0, 0), (2, 2, 0.5)],
                                      [(0.6, 0.6, 0.5), (1.4, 1.4, 1.2)]]),
    "two_columns": lambda: box_union([[(0, 0, 0), (2, 2, 0.6)], [(0.5, 0.5, 0.6), (1.5, 1.5, 1.3)],
                                      [(0.7, 0.5, -0.7), (1.5, 1.3, 0)]]),
    "plus": lambda: box_union([[(0, 0.8, 0), (2.4, 1.6, 0.6)], [(0.8, 0, 0), (1.6, 2.4, 0.6)]]),
    "tee": lambda: box_union([[(0, 1.4, 0), (2, 2, 0.8)], [(0.7, 0, 0), (1.3, 1.4, 0.8)]]),
}
VARIANTS = ("without", "with", "reconstruct")


def _distance(vertices, faces, truth_vertices, truth_faces):
    """Largest distance both ways between the mesh and the true surface, % of the diagonal."""
    ours, _ = sample_surface(vertices, faces, 5000, rng=0)
    ours = np.r_[ours, vertices[np.unique(faces)]]
    theirs, _ = sample_surface(truth_vertices, truth_faces, 5000, rng=1)
    worst = max(point_mesh_distance(ours, truth_vertices, truth_faces)[0].max(),
                point_mesh_distance(theirs, vertices, faces)[0].max())
    return 100 * worst / np.linalg.norm(truth_vertices.max(0) - truth_vertices.min(0))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shapes", default=",".join(SHAPES))
    parser.add_argument("--sizes", default="3000,10000,20000")
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args()
    failures = dict.fromkeys(VARIANTS, 0)
    runs = 0
    for name in args.shapes.split(","):
        truth_vertices, truth_faces = SHAPES[name]()
        for n in (int(s) for s in args.sizes.split(",")):
            for seed in range(args.seeds):
                points, _ = sample_surface(truth_vertices, truth_faces, n,
                                           rng=np.random.default_rng(seed))
                crust = crustmesh.reconstruct(points, "crust", filter=None)
                row = []
                for label in VARIANTS:
                    vertices = crust.vertices
                    if label == "reconstruct":
                        mesh = crustmesh.reconstruct(points)
                        vertices, faces = mesh.vertices, mesh.faces  # denoised ones may move
                        closed = mesh.diagnostics.n_holes_delaunay
                        handles = mesh.diagnostics.n_handles_removed
                    else:
                        options = {"max_delaunay_edges": 0} if label == "without" else {}
                        result = filter_crust(vertices, crust.faces,
                                              crust.vertex_data["pole_vector"], **options)
                        faces, closed = result.faces, result.n_holes_delaunay
                        handles = result.n_handles_removed
                    topo = mesh_topology(faces, len(vertices))
                    crossings = len(self_intersections(vertices, faces))
                    ok = (topo.is_watertight and topo.n_components == 1 and topo.genus == 0
                          and crossings == 0)
                    failures[label] += not ok
                    row.append(
                        f"{label}: {'ok' if ok else 'FAIL'} loops {topo.n_boundary_loops} "
                        f"({topo.n_boundary_edges} edges) components {topo.n_components} "
                        f"genus {topo.genus} crossings {crossings} unused "
                        f"{len(vertices) - topo.n_vertices_used} delaunay {closed} handles "
                        f"{handles} distance "
                        f"{_distance(vertices, faces, truth_vertices, truth_faces):.2f}%")
                runs += 1
                print(f"{name:9s} {n:6d} seed {seed}  " + " | ".join(row), flush=True)
    for label, count in failures.items():
        print(f"{label}: {count} of {runs} runs fail")


if __name__ == "__main__":
    main()
