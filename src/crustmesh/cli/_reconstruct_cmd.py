"""`crustmesh reconstruct INPUT -o OUTPUT`: a point file in, a mesh file out, a summary printed."""

from __future__ import annotations

import json
import time
from pathlib import Path

from ..delaunay import BACKENDS
from ..reconstruct import METHODS


def register(subparsers) -> None:
    """Add the `reconstruct` subcommand."""
    parser = subparsers.add_parser(
        "reconstruct", help="reconstruct a mesh from a point file",
        description="Reconstruct a triangle mesh from a point file (.pts .xyz .txt .csv .ply "
        ".off .obj .pcd .mat .npy .las/.laz) and write it (.ply .obj .off .stl).",
    )
    parser.add_argument("input", type=Path, help="point file")
    parser.add_argument("-o", "--output", type=Path, required=True, help="mesh file to write")
    add_reconstruction_options(parser)
    parser.set_defaults(run=run)


def add_reconstruction_options(parser) -> None:
    """Options shared by `reconstruct` and `demo`."""
    parser.add_argument("--method", choices=METHODS, default="crust", help="default: crust")
    parser.add_argument("--backend", choices=BACKENDS, default="auto", help="default: auto")
    parser.add_argument("--raw", action="store_true", help="write the unfiltered crust")
    parser.add_argument("--json", metavar="FILE", help="write the diagnostics as JSON ('-': stdout)")


def run(args) -> int:
    """Read, reconstruct, write, summarise."""
    from ..io import read_points

    cloud = read_points(args.input)
    return reconstruct_and_write(cloud.points, args, source=str(args.input),
                                 n_dropped=cloud.n_dropped)


def reconstruct_and_write(points, args, *, source: str, n_dropped: int = 0) -> int:
    """Reconstruct `points` with the options in `args`, write `args.output`, print a summary."""
    from .. import reconstruct
    from ..io import write_mesh

    start = time.perf_counter()
    mesh = reconstruct(points, args.method, filter=None if args.raw else "none",
                       backend=args.backend)
    write_mesh(args.output, mesh)
    elapsed = time.perf_counter() - start
    d = mesh.diagnostics
    if args.json:
        text = json.dumps(d.as_dict(), indent=2)
        if args.json == "-":
            print(text)
        else:
            Path(args.json).write_text(text + "\n")
    if not args.quiet:
        lines = [
            f"input      {source}: {d.n_points} points"
            + (f" ({n_dropped} non-finite dropped)" if n_dropped else ""),
            f"duplicates {d.n_duplicates} merged",
            f"method     {d.method} on {d.backend}",
            f"triangles  {d.n_faces}",
        ]
        if d.is_watertight is not None:
            lines.append(f"watertight {'yes' if d.is_watertight else 'no'}"
                         f" (manifold {'yes' if d.is_manifold else 'no'}, "
                         f"{d.n_boundary_edges} boundary edges, genus {d.genus})")
        lines.append(f"time       {elapsed:.2f} s")
        lines.append(f"written    {args.output}")
        print("\n".join(lines))
    return 0
