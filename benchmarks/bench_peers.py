"""Every crustmesh method against two native CGAL peers, on the built-in shapes, in one run.

Peers (compiled at benchmark time from ``benchmarks/native/peers.cpp`` with the system CGAL,
``g++ -O3 -DNDEBUG -std=c++17 ... -lgmp -lmpfr``, cached by the source's hash):

- ``cgal-delaunay``: one sequential ``Delaunay_triangulation_3`` (EPICK) built from the whole
  point range, CGAL's default (spatial sort, then insertion). The yardstick: every crust method
  needs at least one such triangulation.
- ``cgal-afsr``: CGAL's ``advancing_front_surface_reconstruction`` with its default parameters.

crustmesh: ``crustmesh.reconstruct(points, method=M)`` for every M in
``crustmesh.methods.METHODS``, read at run time.

Every run is its own process (a crash or a run past ``--timeout`` becomes a "failed: ..." row).
Columns: time = median of ``--repeats`` wall-clock seconds of the call alone (imports, reading
the input and one untimed warm-up on a small sphere excluded); the ratios to the plain Delaunay
and to the advancing front of the same input; peak resident memory of the process (VmHWM, GB);
watertight and genus from ``crustmesh.quality.mesh_topology`` on the returned faces (the same
code for every method; the Delaunay has no faces).

    python benchmarks/bench_peers.py                          # 100k and 1M: torus, knot, sphere
    python benchmarks/bench_peers.py --sizes 20k --repeats 3
    python benchmarks/bench_peers.py --sizes 1M --torus-3m    # and 3M torus samples
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _common import HERE, exit_reason, parse_sizes, run_child

SOURCE = HERE / "native" / "peers.cpp"
COMPILE = ["g++", "-O3", "-DNDEBUG", "-std=c++17", "-DCGAL_NO_GMP_NO_MPFR_DIAGNOSTIC"]
LINK = ["-lgmp", "-lmpfr"]
PEERS = ("cgal-delaunay", "cgal-afsr")
SHAPES = ("torus", "knot", "sphere")

CHILD = """
import json, numpy as np
import crustmesh
from _common import median_time
points = np.load({points!r})
crustmesh.reconstruct(crustmesh.datasets.sphere(2000, rng=1).points, method={method!r})
meshes = []
seconds = median_time(lambda: meshes.append(crustmesh.reconstruct(points, method={method!r})),
                      {repeats})
np.save({faces!r}, np.asarray(meshes[-1].faces, dtype=np.int64))
print(json.dumps({{"seconds": seconds, "n_vertices": len(meshes[-1].vertices)}}))
"""


def crustmesh_methods() -> tuple[str, ...]:
    """The methods `crustmesh.reconstruct` accepts, as the installed package lists them."""
    import importlib

    return tuple(importlib.import_module("crustmesh.methods").METHODS)


def build_peers(cache: Path) -> Path:
    """Compile peers.cpp (once per source and flags) and return the executable's path."""
    digest = hashlib.sha256(SOURCE.read_bytes() + " ".join(COMPILE + LINK).encode()).hexdigest()
    binary = cache / f"peers-{digest[:16]}"
    if binary.exists():
        return binary
    cache.mkdir(parents=True, exist_ok=True)
    partial = binary.with_suffix(".partial")
    print(f"compiling {SOURCE.name} with the system CGAL ...", file=sys.stderr, flush=True)
    done = subprocess.run(
        [*COMPILE, str(SOURCE), "-o", str(partial), *LINK], capture_output=True, text=True
    )
    if done.returncode != 0:
        sys.exit(f"compiling {SOURCE} failed:\n{done.stderr[-4000:]}")
    partial.rename(binary)
    return binary


def run_peer(
    binary: Path, peer: str, points_path: Path, faces_path: Path, repeats: int,
    timeout: float, memory_gb: float,
) -> dict:
    """Run one peer `repeats` times; median seconds, the largest peak, and the faces (afsr)."""
    limit = int(memory_gb * 1e9)

    def limit_memory() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    mode = {"cgal-delaunay": ["delaunay"], "cgal-afsr": ["afsr"]}[peer]
    cmd = [str(binary), *mode, str(points_path)]
    if peer == "cgal-afsr":
        cmd.append(str(faces_path))
    runs = []
    for _ in range(repeats):
        try:
            done = subprocess.run(
                cmd, capture_output=True, text=True, timeout=timeout, preexec_fn=limit_memory
            )
        except subprocess.TimeoutExpired:
            return {"error": f"timed out after {timeout:g} s"}
        if done.returncode != 0:
            lines = done.stderr.strip().splitlines()
            reason = lines[-1] if lines else exit_reason(done.returncode)
            if "bad_alloc" in done.stderr:
                reason = f"out of memory (limit {memory_gb:g} GB of address space)"
            return {"error": reason[:160]}
        runs.append(json.loads(done.stdout.strip().splitlines()[-1]))
    out = {
        "seconds": statistics.median(r["seconds"] for r in runs),
        "peak_gb": max(r["peak_gb"] for r in runs),
    }
    if peer == "cgal-afsr":
        out["faces"] = np.fromfile(faces_path, dtype=np.int64).reshape(-1, 3)
    return out


def run_crustmesh(
    method: str, points_path: Path, faces_path: Path, repeats: int, timeout: float,
    memory_gb: float,
) -> dict:
    code = CHILD.format(
        points=str(points_path), faces=str(faces_path), method=method, repeats=repeats
    )
    out = run_child(code, memory_gb, timeout=timeout)
    if "error" not in out:
        out["faces"] = np.load(faces_path)
    return out


def topology_cells(result: dict, n_vertices: int, truth_genus: int) -> tuple[str, str]:
    """(watertight, genus) cells: "-" without faces, genus "n/a" where it is undefined."""
    from crustmesh.quality import mesh_topology

    faces = result.get("faces")
    if faces is None:
        return "-", "-"
    if len(faces) == 0:
        return "no faces", "-"
    topo = mesh_topology(faces, result.get("n_vertices", n_vertices))
    genus = "n/a" if topo.genus is None else str(topo.genus)
    mark = "" if topo.genus is None else (" ok" if topo.genus == truth_genus else " WRONG")
    return ("yes" if topo.is_watertight else "no"), f"{genus} ({truth_genus}){mark}"


def ratio(value: float | None, base: dict) -> str:
    if value is None or "error" in base:
        return "-"
    return f"{value / base['seconds']:.2f}"


def print_table(n: int, rows: list[tuple[str, str, dict, int, int]]) -> None:
    """One fixed-width table for one size; rows are (shape, method, result, n points, genus)."""
    header = ["shape", "method", "time s", "x delaunay", "x afsr", "peak GB", "watertight",
              "genus (truth)"]
    base = {(shape, method): result for shape, method, result, _, _ in rows}
    table = []
    for shape, method, result, n_points, genus in rows:
        if "error" in result:
            table.append([shape, method, f"failed: {result['error']}"])
            continue
        seconds = result["seconds"]
        table.append([
            shape,
            method,
            f"{seconds:.2f}",
            ratio(seconds, base[(shape, "cgal-delaunay")]),
            ratio(seconds, base[(shape, "cgal-afsr")]),
            f"{result['peak_gb']:.2f}",
            *topology_cells(result, n_points, genus),
        ])
    full = [header] + [r for r in table if len(r) == len(header)]
    widths = [max(len(r[i]) for r in full) for i in range(len(header))]
    print(f"\n{n:,} points")
    line = "  ".join(h.rjust(w) if 2 <= i <= 5 else h.ljust(w)
                     for i, (h, w) in enumerate(zip(header, widths, strict=True)))
    print(line.rstrip())
    print("-" * len(line.rstrip()))
    for r in table:
        if len(r) < len(header):  # a failed row: its reason across the result columns
            print(f"{r[0].ljust(widths[0])}  {r[1].ljust(widths[1])}  {r[2]}")
            continue
        print("  ".join(c.rjust(w) if 2 <= i <= 5 else c.ljust(w)
                        for i, (c, w) in enumerate(zip(r, widths, strict=True))).rstrip())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="100k,1M", help="comma-separated (default: 100k,1M)")
    parser.add_argument("--shapes", default=",".join(SHAPES),
                        help=f"comma-separated from {','.join(SHAPES)} (default: all)")
    parser.add_argument("--torus-3m", action="store_true", help="also run 3M torus samples")
    parser.add_argument("--repeats", type=int, default=1, help="timed runs per cell (median)")
    parser.add_argument("--methods", default=None,
                        help="crustmesh methods, comma-separated (default: all of METHODS)")
    parser.add_argument("--seed", type=int, default=0, help="rng of the samples (default: 0)")
    parser.add_argument("--timeout", type=float, default=1800.0,
                        help="seconds per method and input, all repeats (default: 1800)")
    parser.add_argument("--memory-gb", type=float, default=16.0,
                        help="address-space limit per process (default: 16)")
    parser.add_argument(
        "--cache", type=Path,
        default=Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "crustmesh-bench",
        help="where the compiled peer program is kept (default: ~/.cache/crustmesh-bench)",
    )
    args = parser.parse_args()
    if args.repeats < 1:
        parser.error("--repeats must be at least 1")
    shapes = [s.strip() for s in args.shapes.split(",") if s.strip()]
    bad = [s for s in shapes if s not in SHAPES]
    if bad:
        parser.error(f"unknown shape(s) {', '.join(bad)}; choose from {', '.join(SHAPES)}")
    known = crustmesh_methods()
    methods = known if args.methods is None else tuple(
        m.strip() for m in args.methods.split(",") if m.strip()
    )
    bad = [m for m in methods if m not in known]
    if bad:
        parser.error(f"unknown method(s) {', '.join(bad)}; crustmesh has {', '.join(known)}")
    runs = [(n, shapes) for n in parse_sizes(args.sizes)]
    if args.torus_3m:
        runs.append((3_000_000, ["torus"]))

    import crustmesh

    binary = build_peers(args.cache)
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="crustmesh-bench-peers-") as tmp:
        workdir = Path(tmp)
        for n, size_shapes in runs:
            rows = []
            for shape in size_shapes:
                sample = getattr(crustmesh.datasets, shape)(n, rng=args.seed)
                points_path = workdir / f"{shape}-{n}.npy"
                np.save(points_path, np.ascontiguousarray(sample.points, dtype=np.float64))
                for method in (*PEERS, *methods):
                    faces_path = workdir / f"{shape}-{n}-{method}-faces"
                    if method in PEERS:
                        result = run_peer(binary, method, points_path, faces_path.with_suffix(
                            ".bin"), args.repeats, args.timeout, args.memory_gb)
                    else:
                        result = run_crustmesh(method, points_path, faces_path.with_suffix(
                            ".npy"), args.repeats, args.timeout, args.memory_gb)
                    rows.append((shape, method, result, n, sample.shape.genus))
                    print(f"[{time.perf_counter() - start:6.0f} s] {n:>9,} {shape:<7} "
                          f"{method:<14} {result.get('error', 'done')}",
                          file=sys.stderr, flush=True)
            print_table(n, rows)
    print(f"\n* time = median of {args.repeats} run(s), wall clock, this machine's load "
          f"included; crustmesh {crustmesh.__version__}, CGAL {cgal_version()}; "
          f"samples rng {args.seed}.")


def cgal_version() -> str:
    from crustmesh.delaunay import native_module

    native = native_module()
    return "?" if native is None else native.cgal_version


if __name__ == "__main__":
    main()
