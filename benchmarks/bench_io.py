"""Reading and writing large files with the installed `crustmesh.io`.

Usage: python benchmarks/bench_io.py [--size 1M] [--repeats 3] [--libraries]

Writes, in a temporary folder, N random points (with uchar colours) as binary PLY and as XYZ,
and a mesh of N vertices and 2 N random triangles as ASCII PLY, binary PLY, binary STL, OFF and
OBJ, then reads each file back; prints the median seconds of `repeats` runs of each operation
and checks that the file reads back as written. To compare two versions, run it with each
one's interpreter (for example the main checkout's ``.venv/bin/python`` and this checkout's)
and put the two tables side by side: the script imports whichever crustmesh is installed.
With --libraries it also times meshio writing and reading the same STL, OFF and OBJ meshes
(plain calls, no validation): the reason crustmesh keeps its own vectorised paths there.
"""

from __future__ import annotations

import argparse
import tempfile
from functools import partial
from pathlib import Path

import numpy as np
from _common import median_time, parse_sizes

import crustmesh
from crustmesh import Mesh
from crustmesh.io import read_mesh, read_points, write_mesh, write_points

CASES = [  # label, file name, binary, mesh (else points with colours)
    ("PLY binary points", "points.ply", True, False),
    ("XYZ points", "points.xyz", False, False),
    ("PLY ASCII mesh", "ascii.ply", False, True),
    ("PLY binary mesh", "binary.ply", True, True),
    ("STL binary mesh", "mesh.stl", True, True),
    ("OFF mesh", "mesh.off", False, True),
    ("OBJ mesh", "mesh.obj", False, True),
]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="1M")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--libraries", action="store_true", help="also time meshio")
    args = parser.parse_args()
    (n,) = parse_sizes(args.size)
    rng = np.random.default_rng(0)
    # Distinct float32-exact vertices, all used: STL (float32, merged on reading) reads back
    # exactly the same vertices and faces.
    vertices = rng.random((n, 3)).astype(np.float32).astype(np.float64)
    faces = np.concatenate([np.arange(n), rng.integers(0, n, 5 * n)]).reshape(-1, 3)
    mesh = Mesh(vertices, faces)
    colors = rng.integers(0, 256, (n, 3)).astype(np.uint8)
    print(f"crustmesh {crustmesh.__version__} from {Path(crustmesh.__file__).parent}")
    print(f"{n} points / vertices, {len(faces)} triangles; median of {args.repeats} runs")
    print(f"{'case':<18} {'write s':>8} {'read s':>8}"
          + (f" {'meshio write':>12} {'meshio read':>11}" if args.libraries else ""))
    with tempfile.TemporaryDirectory() as tmp:
        for label, name, binary, is_mesh in CASES:
            path = Path(tmp) / name
            if is_mesh:
                write = partial(write_mesh, path, mesh, binary=binary)
                read = partial(read_mesh, path)
            else:
                data = {"color": colors} if name.endswith(".ply") else None
                write = partial(write_points, path, vertices, binary=binary, point_data=data)
                read = partial(read_points, path)
            write_s = median_time(write, args.repeats)
            read_s = median_time(read, args.repeats)
            back = read()
            got = back.vertices if is_mesh else back.points
            if not np.array_equal(got, vertices) or (
                    is_mesh and not np.array_equal(back.vertices[back.faces], vertices[faces])):
                raise SystemExit(f"{label}: {path.name} does not read back as written")
            extra = ""
            if args.libraries and path.suffix in (".stl", ".off", ".obj"):
                import meshio

                theirs = meshio.Mesh(vertices, [("triangle", faces)])
                other = Path(tmp) / f"meshio{path.suffix}"
                options = {"binary": True} if path.suffix == ".stl" else {}
                write_m = median_time(partial(meshio.write, other, theirs, **options), args.repeats)
                read_m = median_time(partial(meshio.read, path), args.repeats)
                extra = f" {write_m:>12.2f} {read_m:>11.2f}"
                other.unlink()
            print(f"{label:<18} {write_s:>8.2f} {read_s:>8.2f}{extra}", flush=True)
            path.unlink()


if __name__ == "__main__":
    main()
