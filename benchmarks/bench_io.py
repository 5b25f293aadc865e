"""Reading and writing large files with the installed `crustmesh.io`, and another version's.

Usage: python benchmarks/bench_io.py [--size 1M] [--repeats 3] [--against PYTHON] [--libraries]

Writes, in a temporary folder, N random points (with uchar colours) as binary PLY and as XYZ,
and a mesh of N vertices and 2 N random triangles as ASCII PLY, binary PLY, binary STL, OFF and
OBJ, then reads each file back; prints the median seconds of `repeats` runs of each operation
and checks that the file reads back as written. Each case runs in a fresh interpreter: this
one, and with --against also PYTHON (another checkout's ``.venv/bin/python``: the crustmesh
that interpreter imports), one after the other case by case so that both see the same load on
a shared machine, side by side with their ratio (this / other; below 1 is faster). With
--libraries this interpreter also times meshio writing and reading the same STL, OFF and OBJ
meshes (plain calls, no validation): the reason crustmesh keeps its own vectorised paths there.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from functools import partial
from pathlib import Path

import numpy as np
from _common import median_time, parse_sizes

CASES = {  # label: file name, binary, mesh (else points with colours)
    "PLY binary points": ("points.ply", True, False),
    "XYZ points": ("points.xyz", False, False),
    "PLY ASCII mesh": ("ascii.ply", False, True),
    "PLY binary mesh": ("binary.ply", True, True),
    "STL binary mesh": ("mesh.stl", True, True),
    "OFF mesh": ("mesh.off", False, True),
    "OBJ mesh": ("mesh.obj", False, True),
}


def data(n: int):
    """Distinct float32-exact vertices, used in order: STL (float32, merged on reading) reads
    back the same vertices and faces as the indexed formats."""
    rng = np.random.default_rng(0)
    vertices = rng.random((n, 3)).astype(np.float32).astype(np.float64)
    faces = np.concatenate([np.arange(n), rng.integers(0, n, 5 * n)]).reshape(-1, 3)
    return vertices, faces, rng.integers(0, 256, (n, 3)).astype(np.uint8)


def run_case(label: str, n: int, repeats: int, libraries: bool) -> dict:
    """Time one case with the crustmesh this interpreter imports; check the round trip."""
    import crustmesh
    from crustmesh import Mesh
    from crustmesh.io import read_mesh, read_points, write_mesh, write_points

    name, binary, is_mesh = CASES[label]
    vertices, faces, colors = data(n)
    times = {"crustmesh": str(Path(crustmesh.__file__).parent)}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / name
        if is_mesh:
            write = partial(write_mesh, path, Mesh(vertices, faces), binary=binary)
            read = partial(read_mesh, path)
        else:
            point_data = {"color": colors} if name.endswith(".ply") else None
            write = partial(write_points, path, vertices, binary=binary, point_data=point_data)
            read = partial(read_points, path)
        times["write"] = median_time(write, repeats)
        times["read"] = median_time(read, repeats)
        back = read()
        got = back.vertices if is_mesh else back.points
        if not np.array_equal(got, vertices) or (
                is_mesh and not np.array_equal(back.vertices[back.faces], vertices[faces])):
            raise SystemExit(f"{label}: {name} does not read back as written")
        if libraries and path.suffix in (".stl", ".off", ".obj"):
            import meshio

            other = Path(tmp) / f"meshio{path.suffix}"
            options = {"binary": True} if path.suffix == ".stl" else {}
            mesh = meshio.Mesh(vertices, [("triangle", faces)])
            times["meshio write"] = median_time(partial(meshio.write, other, mesh, **options),
                                                repeats)
            times["meshio read"] = median_time(partial(meshio.read, path), repeats)
    return times


def child(python: str, label: str, args, libraries: bool) -> dict:
    command = [python, "-W", "ignore", __file__, "--case", label, "--size", args.size,
               "--repeats", str(args.repeats)] + (["--libraries"] if libraries else [])
    env = dict(os.environ)
    if python != sys.executable:
        env.pop("PYTHONPATH", None)  # the other interpreter imports its own crustmesh
    done = subprocess.run(command, capture_output=True, text=True, env=env, check=False)
    if done.returncode:
        raise SystemExit(f"{label} with {python} failed:\n{done.stderr}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="1M")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--against", metavar="PYTHON", help="another version's interpreter")
    parser.add_argument("--libraries", action="store_true", help="also time meshio")
    parser.add_argument("--case", choices=CASES, help=argparse.SUPPRESS)
    args = parser.parse_args()
    (n,) = parse_sizes(args.size)
    if args.case:
        print(json.dumps(run_case(args.case, n, args.repeats, args.libraries)))
        return
    print(f"{n} points / vertices, {2 * n} triangles; median of {args.repeats} runs; seconds")
    header = f"{'case':<18} {'op':<5} {'this':>7}"
    if args.against:
        header += f" {'other':>7} {'ratio':>6}"
    print(header + (f" {'meshio':>7}" if args.libraries else ""), flush=True)
    for label in CASES:
        other = child(args.against, label, args, False) if args.against else None
        this = child(sys.executable, label, args, args.libraries)
        if label == next(iter(CASES)):
            print(f"this: {this['crustmesh']}" + (f"; other: {other['crustmesh']}" if other
                                                  else ""), flush=True)
        for op in ("write", "read"):
            row = f"{label:<18} {op:<5} {this[op]:>7.2f}"
            if other:
                row += f" {other[op]:>7.2f} {this[op] / other[op]:>6.2f}"
            if f"meshio {op}" in this:
                row += f" {this[f'meshio {op}']:>7.2f}"
            print(row, flush=True)


if __name__ == "__main__":
    main()
