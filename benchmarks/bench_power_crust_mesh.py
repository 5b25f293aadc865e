"""The power crust's triangles before and after its clean-up (and with ``decimate=True``).

For each input, the power crust of the poles ``reconstruct(points, "powercrust")`` keeps (bad
poles at r = 0.6, poles under 4 x the measured noise left out) three ways: raw (``cleanup=False``,
each power face fanned from one vertex), cleaned (the default) and cleaned + decimated to the
sample count. Prints per mesh: vertices (and per sample), faces, zero-area faces, the 0.1st, 1st
and 5th percentiles of the smallest angle (degrees), crossing face pairs (CGAL's
``self_intersections``), watertight, genus, components, and the time of the clean-up (and of the
decimation) against the power crust's own run (every native stage before it: the Delaunay, the
poles, the regular triangulation, the labelling and the extraction).

Inputs: ``bunny.ply`` and ``fertility.off`` from ``../shared/data`` (or ``$CRUSTMESH_DATA``; the
vertices of the meshes), the built-in ``torus`` and ``knot`` (``--n`` samples, default 20,000)
clean or with Gaussian noise (``name@sigma``, sigma a fraction of the bounding-box diagonal).

    python benchmarks/bench_power_crust_mesh.py
    python benchmarks/bench_power_crust_mesh.py --inputs bunny.ply,torus,knot@0.005,fertility.off
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import numpy as np

STAGES = ("delaunay", "poles", "regular_triangulation", "labelling", "power_crust",
          "power_shape")


def data_dir() -> Path:
    env = os.environ.get("CRUSTMESH_DATA")
    return Path(env) if env else Path(__file__).resolve().parents[2] / "shared" / "data"


def load(name: str, n: int) -> np.ndarray:
    import crustmesh

    shape, _, sigma = name.partition("@")
    if hasattr(crustmesh.datasets, shape) and "." not in shape:
        return getattr(crustmesh.datasets, shape)(n, noise=float(sigma or 0), rng=0).points
    return crustmesh.read_points(data_dir() / name).points


def measure(label: str, mesh, n_samples: int) -> str:
    from crustmesh.quality import face_quality, mesh_topology, self_intersections

    q = face_quality(mesh.vertices, mesh.faces)
    t = mesh_topology(mesh.faces, mesh.n_vertices)
    p01, p1, p5 = np.percentile(np.nan_to_num(q["min_angle_deg"]), [0.1, 1, 5])
    pairs = len(self_intersections(mesh.vertices, mesh.faces))
    return (f"  {label:<9} {mesh.n_vertices:>8} ({mesh.n_vertices / n_samples:4.2f}/sample) "
            f"{mesh.n_faces:>8} faces  zero-area {int(q['zero_area'].sum()):>6}  "
            f"min angle p0.1/p1/p5 {p01:7.2g} {p1:7.2g} {p5:6.2f}  crossing pairs {pairs:>6}  "
            f"watertight {t.is_watertight!s:<5} genus {t.genus} components {t.n_components}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--inputs", default="bunny.ply,fertility.off,torus,knot@0.005")
    parser.add_argument("--n", type=int, default=20000, help="samples of a built-in shape")
    args = parser.parse_args()

    from crustmesh.analysis import estimate_noise
    from crustmesh.methods._power_crust import power_crust

    for name in args.inputs.split(","):
        points = load(name, args.n)
        options = {"noise_threshold": 0.6, "min_pole_radius": 4.0 * estimate_noise(points).sigma}
        raw = power_crust(points, cleanup=False, **options)
        clean = power_crust(points, **options)
        small = power_crust(points, decimate=True, **options)
        own = sum(clean.timings[s] for s in STAGES)
        cleanup = clean.timings["cleanup"]
        decimated = small.timings["cleanup"]
        print(f"{name}: {len(points)} samples; power crust {own:.2f} s, clean-up {cleanup:.2f} s "
              f"({cleanup / own:.2f} x), clean-up + decimation {decimated:.2f} s "
              f"({decimated / own:.2f} x); clean-up counts {clean.cleanup}")
        for label, result in (("raw", raw), ("cleaned", clean), ("decimated", small)):
            print(measure(label, result.surface, len(points)))


if __name__ == "__main__":
    main()
