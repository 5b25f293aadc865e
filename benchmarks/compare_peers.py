"""crustmesh against the peers a user would reach for, on the same inputs, in one table.

Methods (each peer only where its package is installed; otherwise a "not installed" row):

- ``crustmesh``: ``crustmesh.reconstruct(points)`` with its defaults (crust + umbrella filter).
  No normals, no radii.
- ``crustmesh-denoise``: the same with ``denoise=2`` (two moving-least-squares steps first).
- ``crustmesh-powercrust``: ``crustmesh.reconstruct(points, "powercrust")`` with its defaults.
- ``o3d-bpa``: Open3D ball pivoting (pip ``open3d``). Normals the way a user gets them:
  ``estimate_normals()`` (its default, 30 nearest neighbours) then
  ``orient_normals_consistent_tangent_plane(30)``; radii = mean nearest-neighbour spacing
  x [1, 2, 4], as Open3D's documentation suggests.
- ``o3d-poisson``: Open3D screened Poisson, depth 9, with the same normals. The low-density
  vertices are NOT trimmed (no density quantile cut), so what is measured is what the call
  returns. Poisson makes new vertices: its "samples used" cell gives its vertex count instead,
  as for the power crust (its vertices are power-diagram vertices).
- ``cgal-afsr``: CGAL's advancing front surface reconstruction through the ``cgal`` SWIG
  bindings on PyPI (module ``CGAL.CGAL_Advancing_front_surface_reconstruction``), default
  parameters (radius ratio bound 5, beta 0.52), indexed-triangle output. If the installed
  bindings do not expose it, its rows say so.

Inputs: the built-in ``sphere``, ``torus`` and ``knot`` (``--n`` random samples, default 20,000;
the truth is the shape's exact distance function; ``--noise F`` adds Gaussian noise of F times
the diagonal) and, when ``../shared/data`` exists beside the
repository (or ``$CRUSTMESH_DATA`` is set), ``spot``, ``fertility``, ``armadillo``, ``fandisk``
(the mesh's vertices are the cloud, the mesh is the truth).

Columns: wall time of the reconstruction call (median of ``--repeats``; for Open3D it includes
the normal estimation and orientation the method needs, for CGAL the copy into its point set;
imports, file I/O and one untimed warm-up call on a 500-point sphere are excluded);
watertight / manifold / genus / boundary edges from ``crustmesh.quality.mesh_topology`` on the
returned faces, the same code for every method; the share of input samples that are vertices of
some face; the symmetric Hausdorff distance to the truth divided by the truth's bounding-box
diagonal (``crustmesh.quality.mesh_distance``: the mesh's used vertices plus
``--hausdorff-samples`` area samples each way, exact distances to the truth).

Every method runs in its own subprocess with ``--timeout``, so a segfault or a hang in a peer
becomes a "failed: ..." row, never a crash of this script.

    python benchmarks/compare_peers.py                          # all inputs, all methods
    python benchmarks/compare_peers.py --inputs knot,fertility --repeats 3 --markdown peers.md
"""

from __future__ import annotations

import argparse
import csv
import importlib.metadata
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

BUILTIN = ("sphere", "torus", "knot")
REAL = {
    "spot": "spot.obj",
    "fertility": "fertility.off",
    "armadillo": "armadillo.obj",
    "fandisk": "fandisk.off",
}
METHODS = (
    "crustmesh", "crustmesh-denoise", "crustmesh-powercrust", "o3d-bpa", "o3d-poisson", "cgal-afsr"
)
# Methods whose vertices are not the input samples.
NEW_VERTICES = ("crustmesh-powercrust", "o3d-poisson")
AFSR_MODULE = "CGAL.CGAL_Advancing_front_surface_reconstruction"
O3D_KNN = 30  # estimate_normals' default neighbourhood, reused for the orientation graph
BPA_FACTORS = (1.0, 2.0, 4.0)
POISSON_DEPTH = 9


# --------------------------------------------------------------------------------------------
# Child side: one method on one cloud, in a fresh interpreter.


def _run_crustmesh(points: np.ndarray, **options):
    import crustmesh

    mesh = crustmesh.reconstruct(points, **options)
    return mesh.vertices, mesh.faces


def _run_crustmesh_denoise(points: np.ndarray):
    return _run_crustmesh(points, denoise=2)


def _run_crustmesh_powercrust(points: np.ndarray):
    return _run_crustmesh(points, method="powercrust")


def _open3d_cloud(points: np.ndarray):
    import open3d as o3d

    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    pcd.estimate_normals(search_param=o3d.geometry.KDTreeSearchParamKNN(knn=O3D_KNN))
    pcd.orient_normals_consistent_tangent_plane(O3D_KNN)
    return o3d, pcd


def _run_bpa(points: np.ndarray):
    o3d, pcd = _open3d_cloud(points)
    spacing = float(np.mean(np.asarray(pcd.compute_nearest_neighbor_distance())))
    radii = o3d.utility.DoubleVector([spacing * f for f in BPA_FACTORS])
    mesh = o3d.geometry.TriangleMesh.create_from_point_cloud_ball_pivoting(pcd, radii)
    return np.asarray(mesh.vertices), np.asarray(mesh.triangles)


def _run_poisson(points: np.ndarray):
    o3d, pcd = _open3d_cloud(points)
    mesh, _densities = o3d.geometry.TriangleMesh.create_from_point_cloud_poisson(
        pcd, depth=POISSON_DEPTH
    )  # densities deliberately not used to trim
    return np.asarray(mesh.vertices), np.asarray(mesh.triangles)


def _run_afsr(points: np.ndarray):
    import importlib

    from CGAL.CGAL_Kernel import Point_3
    from CGAL.CGAL_Point_set_3 import Point_set_3

    afsr = importlib.import_module(AFSR_MODULE)
    cloud = Point_set_3()
    for x, y, z in points.tolist():
        cloud.insert(Point_3(x, y, z))
    flat: list[int] = []  # filled with i, j, k, i, j, k, ...
    afsr.advancing_front_surface_reconstruction(cloud, flat)
    return points, np.asarray(flat, dtype=np.int64).reshape(-1, 3)


RUNNERS = {
    "crustmesh": _run_crustmesh,
    "crustmesh-denoise": _run_crustmesh_denoise,
    "crustmesh-powercrust": _run_crustmesh_powercrust,
    "o3d-bpa": _run_bpa,
    "o3d-poisson": _run_poisson,
    "cgal-afsr": _run_afsr,
}


IMPORTS = {
    "crustmesh": ("crustmesh",),
    "crustmesh-denoise": ("crustmesh",),
    "crustmesh-powercrust": ("crustmesh",),
    "o3d-bpa": ("open3d",),
    "o3d-poisson": ("open3d",),
    "cgal-afsr": ("CGAL.CGAL_Kernel", "CGAL.CGAL_Point_set_3", AFSR_MODULE),
}


def _child(method: str, in_path: str, out_path: str, repeats: int) -> None:
    import importlib

    points = np.load(in_path)
    run = RUNNERS[method]
    for module in IMPORTS[method]:  # imports are not part of the timing
        importlib.import_module(module)
    # One untimed call on a small sphere first, so one-off start-up costs (lazy imports,
    # thread pools) do not land in the first timed run.
    from crustmesh.datasets import sphere

    try:
        run(np.asarray(sphere(500, rng=1).points, dtype=np.float64))
    except Exception:  # the real input decides the row
        pass
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        vertices, faces = run(points)
        times.append(time.perf_counter() - start)
    np.savez(
        out_path,
        vertices=np.asarray(vertices, dtype=np.float64),
        faces=np.asarray(faces, dtype=np.int64).reshape(-1, 3),
        times=np.asarray(times),
    )


# --------------------------------------------------------------------------------------------
# Parent side.

PROBE = {
    "crustmesh": "import crustmesh._native",
    "crustmesh-denoise": "import crustmesh._native",
    "crustmesh-powercrust": "import crustmesh._native",
    "o3d-bpa": "import open3d",
    "o3d-poisson": "import open3d",
    "cgal-afsr": (
        "import importlib.util, sys\n"
        "if importlib.util.find_spec('CGAL') is None: sys.exit(3)\n"
        f"if importlib.util.find_spec('{AFSR_MODULE}') is None: sys.exit(4)\n"
        f"import {AFSR_MODULE} as m\n"
        "sys.exit(0 if hasattr(m, 'advancing_front_surface_reconstruction') else 4)\n"
    ),
}


def probe(method: str) -> str | None:
    """None when `method` can run here, else the reason its rows give."""
    code = PROBE[method]
    try:
        res = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, timeout=120
        )
    except subprocess.TimeoutExpired:
        return "failed: import timed out"
    if res.returncode == 0:
        return None
    if res.returncode == 4:
        return (
            "not exposed: the installed cgal bindings have no "
            "advancing_front_surface_reconstruction"
        )
    if res.returncode == 3 or "ModuleNotFoundError" in res.stderr:
        return "not installed"
    return "failed: import: " + _reason(res)


def _reason(res: subprocess.CompletedProcess) -> str:
    """Why a child failed: the signal that killed it, else the last line of its stderr."""
    if res.returncode < 0:
        try:
            return f"killed by {signal.Signals(-res.returncode).name}"
        except ValueError:
            return f"killed by signal {-res.returncode}"
    lines = [line.strip() for line in res.stderr.strip().splitlines() if line.strip()]
    return lines[-1][:160] if lines else f"exit status {res.returncode}, no message"


def versions() -> str:
    out = []
    for dist in ("crustmesh", "open3d", "cgal"):
        try:
            out.append(f"{dist} {importlib.metadata.version(dist)}")
        except importlib.metadata.PackageNotFoundError:
            out.append(f"{dist} not installed")
    return ", ".join(out)


@dataclass
class Input:
    name: str
    points: np.ndarray
    truth: object  # a datasets Shape (distance function) or a crustmesh Mesh
    truth_genus: int | None
    truth_kind: str


def data_dir() -> Path:
    env = os.environ.get("CRUSTMESH_DATA")
    if env:
        return Path(env)
    return Path(__file__).resolve().parent.parent.parent / "shared" / "data"


def load_input(name: str, n: int, noise: float = 0.0) -> Input:
    import crustmesh
    from crustmesh.quality import mesh_topology

    if name in BUILTIN:
        sample = getattr(crustmesh.datasets, name)(n, noise=noise, rng=0)
        return Input(
            name,
            np.asarray(sample.points, dtype=np.float64),
            sample.shape,
            sample.shape.genus,
            "exact distance function",
        )
    mesh = crustmesh.read_mesh(data_dir() / REAL[name])
    topo = mesh_topology(mesh.faces, len(mesh.vertices))
    return Input(name, np.asarray(mesh.vertices, dtype=np.float64), mesh, topo.genus, "the mesh")


@dataclass
class Row:
    input: str
    method: str
    status: str = ""  # empty when the method produced a mesh
    time: float | None = None
    watertight: bool | None = None
    manifold: bool | None = None
    genus: int | None = None
    truth_genus: int | None = None
    boundary_edges: int | None = None
    components: int | None = None
    share: float | None = None
    n_vertices: int | None = None
    interpolating: bool = True
    hausdorff_rel: float | None = None
    extra: dict = field(default_factory=dict)


def run_method(
    method: str,
    inp: Input,
    in_path: Path,
    workdir: Path,
    repeats: int,
    timeout: float,
    hausdorff_samples: int,
) -> Row:
    from crustmesh.quality import mesh_distance, mesh_topology

    row = Row(inp.name, method, truth_genus=inp.truth_genus,
              interpolating=method not in NEW_VERTICES)
    out_path = workdir / f"{inp.name}-{method}.npz"
    cmd = [
        sys.executable,
        str(Path(__file__).resolve()),
        "--child",
        method,
        str(in_path),
        str(out_path),
        str(repeats),
    ]
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        row.status = f"failed: timed out after {timeout:g} s"
        return row
    if res.returncode != 0:
        row.status = "failed: " + _reason(res)
        return row
    with np.load(out_path) as data:
        vertices, faces, times = data["vertices"], data["faces"], data["times"]
    row.time = statistics.median(times.tolist())
    row.n_vertices = len(vertices)
    if len(faces) == 0:
        row.status = "failed: returned no triangles"
        return row
    topo = mesh_topology(faces, len(vertices))
    row.watertight, row.manifold = topo.is_watertight, topo.is_manifold
    row.genus, row.boundary_edges = topo.genus, topo.n_boundary_edges
    row.components = topo.n_components
    if row.interpolating:
        row.share = topo.n_vertices_used / len(inp.points)
    else:
        row.n_vertices = topo.n_vertices_used
    try:
        report = mesh_distance(vertices, faces, inp.truth, n_samples=hausdorff_samples, rng=0)
        row.hausdorff_rel = report.hausdorff_rel
    except (ValueError, TypeError) as exc:
        row.extra["hausdorff"] = str(exc)
    return row


COLUMNS = (
    "input",
    "method",
    "time s",
    "watertight",
    "manifold",
    "genus (truth)",
    "boundary edges",
    "components",
    "samples used",
    "Hausdorff / diag",
)
NUMERIC = {2, 6, 7, 9}  # right-aligned columns


def cells(row: Row) -> list[str]:
    if row.status:
        return [
            row.input,
            row.method,
            "" if row.time is None else f"{row.time:.2f}",
            row.status,
        ] + [""] * (len(COLUMNS) - 4)
    yes = {True: "yes", False: "no", None: "-"}
    genus = "-" if row.genus is None else str(row.genus)
    truth = "?" if row.truth_genus is None else str(row.truth_genus)
    mark = (
        ""
        if row.genus is None or row.truth_genus is None
        else (" ok" if row.genus == row.truth_genus else " WRONG")
    )
    share = (
        f"{100 * row.share:.1f}%" if row.interpolating else f"n/a ({row.n_vertices:,} new vertices)"
    )
    hd = "-" if row.hausdorff_rel is None else f"{row.hausdorff_rel:.2e}"
    return [
        row.input,
        row.method,
        f"{row.time:.2f}",
        yes[row.watertight],
        yes[row.manifold],
        f"{genus} ({truth}){mark}",
        f"{row.boundary_edges:,}",
        str(row.components),
        share,
        hd,
    ]


def format_table(rows: list[Row]) -> str:
    """Fixed-width text; a row without a mesh prints its reason across the result columns."""
    header = list(COLUMNS)
    table = [(r, cells(r)) for r in rows]
    full = [header] + [c for r, c in table if not r.status]
    widths = [max(len(t[i]) for t in full) for i in range(len(COLUMNS))]
    for r, c in table:  # input, method, time of status rows
        if r.status:
            widths[:3] = [max(w, len(x)) for w, x in zip(widths[:3], c[:3], strict=True)]

    def join(values):
        return "  ".join(
            v.rjust(w) if i in NUMERIC else v.ljust(w)
            for i, (v, w) in enumerate(zip(values, widths, strict=False))
        )

    lines = [join(header).rstrip()]
    lines.append("-" * len(lines[0]))
    for r, c in table:
        lines.append(f"{join(c[:3])}  {r.status}" if r.status else join(c).rstrip())
    return "\n".join(lines)


def write_file(path: Path, rows: list[Row], notes: list[str]) -> None:
    table = [list(COLUMNS)] + [cells(r) for r in rows]
    if path.suffix.lower() == ".csv":
        with open(path, "w", newline="") as fh:
            csv.writer(fh).writerows(table)
        return
    esc = [[c.replace("|", "\\|") for c in t] for t in table]
    md = [
        "| " + " | ".join(esc[0]) + " |",
        "|" + "|".join("---:" if i in NUMERIC else "---" for i in range(len(COLUMNS))) + "|",
    ]
    md += ["| " + " | ".join(t) + " |" for t in esc[1:]]
    path.write_text("\n".join(md) + "\n\n" + "\n".join(f"- {n}" for n in notes) + "\n")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--inputs",
        default="all",
        help="comma-separated from "
        + ",".join(BUILTIN + tuple(REAL))
        + " (default all; the real ones only when their data folder exists)",
    )
    parser.add_argument(
        "--methods", default=",".join(METHODS), help="comma-separated from " + ",".join(METHODS)
    )
    parser.add_argument("--repeats", type=int, default=1, help="timed runs per cell (median)")
    parser.add_argument("--n", type=int, default=20_000, help="samples of the built-in shapes")
    parser.add_argument(
        "--noise", type=float, default=0.0,
        help="Gaussian noise on the built-in shapes, as a fraction of the diagonal (default: 0)",
    )
    parser.add_argument(
        "--timeout",
        type=float,
        default=300.0,
        help="seconds per method and input (all repeats) before it is failed",
    )
    parser.add_argument(
        "--hausdorff-samples",
        type=int,
        default=30_000,
        help="area samples per surface for the Hausdorff distance",
    )
    parser.add_argument(
        "--markdown",
        type=Path,
        metavar="FILE",
        help="also write the table (Markdown; CSV when FILE ends in .csv)",
    )
    parser.add_argument("--child", nargs=4, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        method, in_path, out_path, repeats = args.child
        _child(method, in_path, out_path, int(repeats))
        return
    if args.repeats < 1:
        parser.error("--repeats must be at least 1")

    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    bad = [m for m in methods if m not in METHODS]
    if bad:
        parser.error(f"unknown method(s) {', '.join(bad)}; choose from {', '.join(METHODS)}")
    have_data = data_dir().is_dir()
    if args.inputs == "all":
        names = list(BUILTIN) + (list(REAL) if have_data else [])
    else:
        names = [s.strip() for s in args.inputs.split(",") if s.strip()]
        bad = [s for s in names if s not in BUILTIN and s not in REAL]
        if bad:
            parser.error(
                f"unknown input(s) {', '.join(bad)}; choose from {', '.join(BUILTIN + tuple(REAL))}"
            )
    notes = []
    if not have_data:
        notes.append(f"real data sets skipped: {data_dir()} not found (set CRUSTMESH_DATA)")
        missing = [s for s in names if s in REAL]
        names = [s for s in names if s not in REAL]
        if missing:
            print(
                f"note: {', '.join(missing)} skipped, no data folder at {data_dir()}",
                file=sys.stderr,
            )

    unavailable = {m: probe(m) for m in methods}
    rows: list[Row] = []
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="crustmesh-peers-") as tmp:
        workdir = Path(tmp)
        for name in names:
            inp = load_input(name, args.n, args.noise)
            in_path = workdir / f"{name}.npy"
            np.save(in_path, inp.points)
            for method in methods:
                if unavailable[method]:
                    row = Row(name, method, status=unavailable[method])
                else:
                    row = run_method(
                        method,
                        inp,
                        in_path,
                        workdir,
                        args.repeats,
                        args.timeout,
                        args.hausdorff_samples,
                    )
                rows.append(row)
                print(
                    f"[{time.perf_counter() - start:6.0f} s] {name:<10} {method:<12} "
                    + (row.status or "done"),
                    file=sys.stderr,
                    flush=True,
                )
            print(
                f"{'':11}{name}: {len(inp.points):,} points, truth = {inp.truth_kind}, "
                f"genus {inp.truth_genus}",
                file=sys.stderr,
                flush=True,
            )

    notes += [
        f"versions: {versions()}; time = median of {args.repeats} run(s) after one untimed "
        "warm-up, wall clock, this machine's load included.",
        "samples used = input points that are a vertex of some triangle; Poisson makes new "
        "vertices, so its count of used vertices is given instead.",
        f"Open3D normals: estimate_normals(KNN {O3D_KNN}) + "
        f"orient_normals_consistent_tangent_plane({O3D_KNN}), inside the timed call; "
        "ball-pivoting radii = mean NN spacing x "
        + "/".join(f"{f:g}" for f in BPA_FACTORS)
        + f"; Poisson depth {POISSON_DEPTH}, densities not trimmed.",
        "cgal-afsr: CGAL advancing front surface reconstruction (cgal bindings from PyPI), "
        "default radius_ratio_bound 5 and beta 0.52.",
        f"Hausdorff: symmetric, {args.hausdorff_samples:,} area samples plus the used vertices "
        "each way, divided by the truth's bounding-box diagonal; built-in shapes use their "
        "exact distance function, the real inputs their mesh.",
        "genus is - where the result is not a manifold (undefined); 'WRONG' marks a genus "
        "other than the truth's.",
    ]
    if args.noise:
        notes.append(f"built-in shapes: Gaussian noise of {args.noise:g} x the bounding-box "
                     "diagonal per coordinate (rng 0); the Hausdorff truth is the noise-free "
                     "shape.")
    print(format_table(rows))
    print()
    for note in notes:
        print(f"* {note}")
    if args.markdown:
        write_file(args.markdown, rows, notes)
        print(f"\nwrote {args.markdown}", file=sys.stderr)


if __name__ == "__main__":
    main()
