"""Reading and writing large files: today's `crustmesh.io` against an earlier revision of it.

Usage: python benchmarks/bench_io.py [--size 1M] [--baseline REV] [--repeats 1] [--libraries]

Writes, in a temporary folder, a mesh of N random vertices and 2 N triangles as binary PLY,
ASCII PLY, OBJ and OFF, and the N points as XYZ, with the io package of git revision REV
(default: c0c85b7, the io package before it moved to plyfile and python-lzf) and with the
current one, then reads the files back with both. Prints the median seconds of each side by
side with their ratio (current / baseline; below 1 is faster), and checks that both read the
same vertices. With --libraries it also times plyfile, meshio and trimesh (where installed)
reading and writing the same files (plain calls, no validation): the reason crustmesh keeps its
own vectorised paths for ASCII PLY, OBJ and OFF (plyfile's ASCII writer takes minutes at 1M).
"""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import tempfile
from functools import partial
from pathlib import Path

import numpy as np
from _common import median_time, parse_sizes

import crustmesh
import crustmesh.io as current
from crustmesh import Mesh

ROOT = Path(__file__).resolve().parents[1]
CASES = [  # label, extension, binary, mesh (else points only)
    ("PLY binary", ".ply", True, True),
    ("PLY ASCII", ".ply", False, True),
    ("OBJ", ".obj", False, True),
    ("OFF", ".off", False, True),
    ("XYZ", ".xyz", False, False),
]


def load_baseline(rev: str, folder: Path):
    """Import `crustmesh/io` as it was at `rev`, as the package ``crustmesh._io_baseline``."""
    names = subprocess.run(
        ["git", "-C", str(ROOT), "ls-tree", "--name-only", f"{rev}:src/crustmesh/io"],
        check=True, capture_output=True, text=True,
    ).stdout.split()
    target = folder / "io_baseline"
    target.mkdir()
    for name in names:
        text = subprocess.run(
            ["git", "-C", str(ROOT), "show", f"{rev}:src/crustmesh/io/{name}"],
            check=True, capture_output=True, text=True,
        ).stdout
        (target / name).write_text(text)
    name = "crustmesh._io_baseline"
    spec = importlib.util.spec_from_file_location(
        name, target / "__init__.py", submodule_search_locations=[str(target)]
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def library_calls(label: str, mesh: Mesh, read_path: Path, folder: Path) -> dict:
    """Name -> (read, write) callables of the installed libraries for one format."""
    calls = {}
    ext = read_path.suffix
    if ext == ".ply":
        try:
            import plyfile
        except ImportError:
            return calls
        text = label.endswith("ASCII")
        vertex = np.empty(len(mesh.vertices), [("x", "f8"), ("y", "f8"), ("z", "f8")])
        for i, axis in enumerate("xyz"):
            vertex[axis] = mesh.vertices[:, i]
        face = np.empty(len(mesh.faces), [("vertex_indices", "i4", (3,))])
        face["vertex_indices"] = mesh.faces
        ply = plyfile.PlyData([plyfile.PlyElement.describe(vertex, "vertex"),
                               plyfile.PlyElement.describe(face, "face")], text=text)
        known = {"face": {"vertex_indices": 3}}
        calls["plyfile"] = (partial(plyfile.PlyData.read, str(read_path), known_list_len=known),
                            partial(ply.write, str(folder / f"plyfile{ext}")))
        return calls
    if ext not in (".obj", ".off"):
        return calls
    try:
        import meshio
    except ImportError:
        pass
    else:
        m = meshio.Mesh(mesh.vertices, [("triangle", mesh.faces)])
        calls["meshio"] = (partial(meshio.read, str(read_path)),
                           partial(meshio.write, str(folder / f"meshio{ext}"), m))
    try:
        import trimesh
    except ImportError:
        pass
    else:
        t = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
        calls["trimesh"] = (partial(trimesh.load, str(read_path), process=False, force="mesh"),
                            partial(t.export, str(folder / f"trimesh{ext}")))
    return calls


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="1M")
    parser.add_argument("--baseline", default="c0c85b7")
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--libraries", action="store_true", help="time plyfile/meshio/trimesh")
    args = parser.parse_args()
    (n,) = parse_sizes(args.size)
    rng = np.random.default_rng(0)
    mesh = Mesh(rng.random((n, 3)), rng.integers(0, n, (2 * n, 3)))
    print(f"crustmesh {crustmesh.__version__}: {n} vertices, {2 * n} triangles; baseline "
          f"{args.baseline}; median of {args.repeats}")
    print(f"{'format':<11} {'op':<6} {'baseline s':>10} {'current s':>10} {'ratio':>6}")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        old = load_baseline(args.baseline, folder)
        for label, ext, binary, is_mesh in CASES:
            paths = {side: folder / f"{side}{ext}" for side in ("old", "new")}
            row = {}
            for side, io in (("old", old), ("new", current)):
                write = (partial(io.write_mesh, paths[side], mesh, binary=binary) if is_mesh
                         else partial(io.write_points, paths[side], mesh.vertices))
                row[side, "write"] = median_time(write, args.repeats)
            vertices = {}
            for side, io in (("old", old), ("new", current)):  # both read the baseline's file
                read = partial(io.read_mesh if is_mesh else io.read_points, paths["old"])
                row[side, "read"] = median_time(read, args.repeats)
                result = read()
                vertices[side] = result.vertices if is_mesh else result.points
            if not np.array_equal(vertices["old"], vertices["new"]):
                raise SystemExit(f"{label}: the two readers disagree")
            others = {}
            if is_mesh and args.libraries:
                for name, (read, write) in library_calls(label, mesh, paths["old"],
                                                         folder).items():
                    others[name] = (median_time(write, args.repeats),
                                    median_time(read, args.repeats))
            for op in ("write", "read"):
                before, after = row["old", op], row["new", op]
                extra = "".join(f"  {name} {times[op == 'read']:.2f} s"
                                for name, times in others.items())
                print(f"{label:<11} {op:<6} {before:>10.2f} {after:>10.2f} "
                      f"{after / before:>6.2f}{extra}")


if __name__ == "__main__":
    main()
