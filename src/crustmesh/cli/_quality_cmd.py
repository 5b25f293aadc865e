"""`crustmesh quality MESH`: topology, triangle quality and distances to a reference."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from ..errors import InputError

_MESH_EXTENSIONS = (".ply", ".obj", ".off", ".stl")
_SHAPES = ("sphere", "torus", "knot")


def register(subparsers) -> None:
    """Add the `quality` subcommand."""
    parser = subparsers.add_parser(
        "quality",
        help="measure a mesh: topology, triangle quality, distance to a reference",
        description="Print the quality table of a mesh file (topology, area, volume, triangle "
        "shape) and, with --reference, its distances to a true surface.",
    )
    parser.add_argument("mesh", metavar="MESH", help="mesh file (.ply .obj .off .stl)")
    add_reference_argument(parser)
    parser.add_argument(
        "--json",
        metavar="FILE",
        help="also write the report as JSON to FILE ('-' for standard output, then the table "
        "is not printed)",
    )
    parser.add_argument(
        "--samples",
        type=int,
        default=100_000,
        metavar="N",
        help="area-weighted surface samples for the distances (default: %(default)s)",
    )
    parser.set_defaults(run=run)


def add_reference_argument(parser) -> None:
    """Add ``--reference FILE_OR_SHAPE`` (shared with the `report` subcommand)."""
    parser.add_argument(
        "--reference",
        metavar="FILE_OR_SHAPE",
        help="true surface: a mesh file, a point file, or a built-in shape name "
        f"({', '.join(_SHAPES)})",
    )


def resolve_reference(spec: str | None) -> Any:
    """Turn a ``--reference`` value into something `crustmesh.quality.mesh_distance` accepts.

    Parameters
    ----------
    spec : str or None
        An existing file (a mesh file with faces is used as a mesh, any other readable file as
        points) or a built-in shape name.

    Returns
    -------
    None, Mesh, PointCloud or a shape with ``.distance``

    Raises
    ------
    ValueError
        If `spec` is neither an existing file nor a built-in shape name.
    """
    if spec is None:
        return None
    path = Path(spec)
    if path.exists():
        from crustmesh.io import read_mesh, read_points

        if path.suffix.lower() in _MESH_EXTENSIONS:
            mesh = read_mesh(path)
            if mesh.n_faces:
                return mesh
        return read_points(path)
    if spec.lower() in _SHAPES:
        from crustmesh.datasets import shape_by_name

        return shape_by_name(spec.lower())
    raise InputError(
        f"--reference must be an existing mesh or point file, or one of the built-in shapes "
        f"{', '.join(repr(s) for s in _SHAPES)}; got {spec!r} (no such file)"
    )


def run(args) -> int:
    """Measure the mesh and print the table (and the JSON when asked)."""
    from crustmesh.io import check_writable, read_mesh, write_text_atomic
    from crustmesh.quality import mesh_quality

    if args.json and args.json != "-":
        check_writable(args.json, "file")

    if args.samples < 0:
        raise InputError(f"--samples must be >= 0; got {args.samples}")
    mesh = read_mesh(args.mesh)
    reference = resolve_reference(args.reference)
    pole_vectors = mesh.vertex_data.get("pole_vector")
    report = mesh_quality(
        mesh.vertices,
        mesh.faces,
        reference=reference,
        pole_vectors=pole_vectors if pole_vectors is not None and pole_vectors.ndim == 2 else None,
        n_samples=args.samples,
    )
    to_stdout = args.json == "-"
    if not to_stdout and not getattr(args, "quiet", False):
        print(f"{args.mesh}")
        print(report.to_table(), end="")
    if args.json:
        payload = {"mesh": str(args.mesh), "reference": args.reference, **report.as_dict()}
        text = json.dumps(payload, indent=2)
        if to_stdout:
            sys.stdout.write(text + "\n")
        else:
            write_text_atomic(args.json, text + "\n")
    return 0
