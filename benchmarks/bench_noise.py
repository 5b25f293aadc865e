"""Noisy built-in shapes through the default path: topology failure rates and distances.

For every built-in shape, noise level (a fraction of the bounding-box diagonal, the standard
deviation of each coordinate) and seed, reconstruct with ``method="auto"`` (and, with
``--methods``, other methods), then check what the issue asks of the default path: watertight,
one component, the true genus. Prints one line per run, then per method and noise level the
failure rate, the median of the mean vertex distance to the true surface over sigma, the
largest vertex distance over the diagonal and over sigma, and the time of the auto run over
the time of the method it chose run directly (same options), the median over runs. Shapes:
the built-in ones and `_shapes.py`'s (an ellipsoid with axes 1, 0.6, 0.3 and a thin torus),
which no test uses; with ``--meshes``, also closed shared models (their vertices, with noise
added, are the samples; the mesh is the truth).

A run's distance fails when, clean, the Hausdorff distance between the result and the truth
(both ways, 20,000 points of each surface) exceeds 1% of the diagonal or a sample is not a
vertex; noisy, when a vertex lies farther than 1.5 sigma from the truth.

With ``--estimate``, instead: the noise estimates against the true sigma, for noise of 0.05-5 x
the sample spacing (the clean samples' median nearest-neighbour distance), at each of
``--sizes``: ``estimate_noise``'s median per-sample residual (16 neighbours) and
``measure_noise``'s sigma, both over the true sigma, with the neighbours measure_noise chose
and its CPU seconds.

    python benchmarks/bench_noise.py --points 10000 --noise 0,0.001,0.0025,0.005,0.01 --seeds 5
    python benchmarks/bench_noise.py --shapes "" --seeds 5 \
        --meshes fandisk.off,fertility.off,spot.obj,armadillo.obj
    python benchmarks/bench_noise.py --estimate --sizes 6000,20000,100000 \
        --shapes sphere,torus,knot,ellipsoid,thin_torus
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import defaultdict
from pathlib import Path

import numpy as np
from _common import HERE
from _shapes import MeshTruth, make
from scipy.spatial import cKDTree

import crustmesh
from crustmesh.analysis import denoise_points, estimate_noise, measure_noise
from crustmesh.methods import choose
from crustmesh.quality import point_mesh_distance, sample_surface

#: Noise levels of the --estimate table, in sample spacings.
RELATIVE = (0.05, 0.2, 0.5, 1.0, 2.0, 3.3, 5.0)


def estimate_table(shapes: list[str], sizes: list[int]) -> None:
    """Print estimated over true sigma per shape, size and noise level (see the module notes)."""
    print("shape       points  sigma/spacing  sigma/feature  16-nbr fit  measure_noise  "
          "neighbours  CPU s")
    for name in shapes:
        for n in sizes:
            clean = make(name)(n, rng=1)
            spacing = float(np.median(cKDTree(clean.points).query(clean.points, k=2)[0][:, 1]))
            diag = clean.shape.bbox_diagonal()
            for rel in RELATIVE:
                sample = make(name)(n, noise=rel * spacing / diag, rng=1)
                truth = rel * spacing
                rows = np.arange(0, n, max(1, n // 4000))
                old = float(np.median(estimate_noise(sample.points, at=rows).sigma))
                start = time.process_time()
                level = measure_noise(sample.points)
                seconds = time.process_time() - start
                feature = truth / _feature_size(clean.shape)
                print(f"{name:10s} {n:7d}  {rel:13.2f}  {feature:13.2f}  {old / truth:10.2f}  "
                      f"{level.sigma / truth:13.2f}  {level.neighbours:10d}  {seconds:5.2f}",
                      flush=True)


def _feature_size(shape) -> float:
    """The smallest radius of curvature of the shapes here (tube radius, smallest axis^2/a)."""
    for attribute in ("minor_radius", "tube_radius", "radius"):
        if hasattr(shape, attribute):
            return float(getattr(shape, attribute))
    axes = np.sort(shape.axes)
    return float(axes[0] ** 2 / axes[-1])


def truth_points(shape, n: int = 20000) -> np.ndarray:
    """(n, 3) points spread over the true surface."""
    if isinstance(shape, MeshTruth):
        return sample_surface(shape.vertices, shape.faces, n, rng=11)[0]
    return shape.sample(n, rng=11).points


def distance_ok(sample, mesh, noise: float, diag: float, dense: np.ndarray) -> bool:
    """The issue's distance bound (see the module notes)."""
    if noise:
        return bool(sample.shape.distance(mesh.vertices).max() <= 1.5 * noise * diag)
    ours = sample_surface(mesh.vertices, mesh.faces, len(dense), rng=1)[0]
    hausdorff = max(sample.shape.distance(ours).max(),
                    point_mesh_distance(dense, mesh.vertices, mesh.faces)[0].max())
    every_sample = len(np.unique(mesh.faces)) == len(np.unique(sample.points, axis=0))
    return bool(hausdorff <= 0.01 * diag and every_sample)


def run_case(points, method):
    start = time.perf_counter()
    mesh = crustmesh.reconstruct(points, method)
    return mesh, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=10000)
    parser.add_argument("--noise", default="0,0.001,0.0025,0.005,0.01")
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--shapes", default="sphere,torus,knot")
    parser.add_argument("--meshes", default="",
                        help="closed shared mesh files, comma separated (their vertices are "
                             "the samples; --points is ignored for them)")
    parser.add_argument("--data", type=Path, default=HERE.parent.parent / "shared" / "data",
                        help="folder of --meshes (default: ../shared/data beside the repository)")
    parser.add_argument("--methods", default="auto", help="comma-separated, e.g. auto,powercrust")
    parser.add_argument("--estimate", action="store_true",
                        help="print the noise estimates against the truth instead")
    parser.add_argument("--sizes", default="6000,20000,100000", help="with --estimate")
    args = parser.parse_args()
    if args.estimate:
        estimate_table(args.shapes.split(","), [int(x) for x in args.sizes.split(",")])
        return
    noises = [float(x) for x in args.noise.split(",")]
    summary: dict = defaultdict(lambda: {"fail": 0, "far": 0, "runs": 0, "mean": [], "max": [],
                                         "max_sigma": [], "ratio": []})
    samplers = {name: make(name) for name in filter(None, args.shapes.split(","))}
    for file in filter(None, args.meshes.split(",")):
        samplers[Path(file).stem] = MeshTruth(args.data / file).sample
    for name, sampler in samplers.items():
        shape = sampler(args.points, rng=0).shape
        dense = truth_points(shape)
        for noise in noises:
            fixed = not noise and isinstance(shape, MeshTruth)  # one clean run: no randomness
            for seed in range(1 if fixed else args.seeds):
                sample = sampler(args.points, noise=noise, rng=seed)
                diag = sample.shape.bbox_diagonal()
                for method in args.methods.split(","):
                    mesh, seconds = run_case(sample.points, method)
                    d = mesh.diagnostics
                    ratio = float("nan")
                    if method == "auto":  # against the chosen method and schedule, run directly
                        start = time.perf_counter()
                        moved = sample.points
                        if d.method != "powercrust":  # auto's second try takes the samples as
                            for k, steps in choose(sample.points).schedule:  # they are
                                moved = denoise_points(moved, steps, k=k)
                        crustmesh.reconstruct(moved, d.method, denoise=0)
                        ratio = seconds / (time.perf_counter() - start)
                    distance = sample.shape.distance(mesh.vertices)
                    ok = d.is_watertight and d.n_components == 1 and d.genus == sample.shape.genus
                    near = distance_ok(sample, mesh, noise, diag, dense)
                    sigma = noise * diag
                    row = summary[(method, noise)]
                    row["runs"] += 1
                    row["fail"] += not ok
                    row["far"] += not near
                    row["mean"].append(distance.mean() / sigma if sigma else 0.0)
                    row["max"].append(distance.max() / diag)
                    row["max_sigma"].append(distance.max() / sigma if sigma else 0.0)
                    row["ratio"].append(ratio)
                    print(f"{name:6s} noise {noise:.4f} seed {seed} {method:10s} "
                          f"{'ok  ' if ok else 'FAIL'} distance {'ok  ' if near else 'FAR '} "
                          f"chose {d.method}/{d.denoise_steps or 0} "
                          f"watertight {d.is_watertight} components {d.n_components} "
                          f"genus {d.genus} boundary {d.n_boundary_edges} "
                          f"mean/sigma {row['mean'][-1]:.2f} max/diag {row['max'][-1]:.4f} "
                          f"{seconds:.2f} s (x{ratio:.2f} of the chosen method)", flush=True)
    print("\nmethod     noise   topology  distance  median mean/sigma  max max/diag  "
          "max max/sigma  median time ratio")
    for (method, noise), row in summary.items():
        ratios = [r for r in row["ratio"] if not np.isnan(r)]
        print(f"{method:10s} {noise:.4f}  {row['fail']:2d}/{row['runs']:<3d}    "
              f"{row['far']:2d}/{row['runs']:<3d}   "
              f"{statistics.median(row['mean']):8.2f}          {max(row['max']):.4f}      "
              f"{max(row['max_sigma']):8.2f}       "
              f"{statistics.median(ratios) if ratios else float('nan'):.2f}")


if __name__ == "__main__":
    main()
