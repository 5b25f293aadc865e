"""`crustmesh report INPUT -o report.html`: the HTML report (and PNG snapshots) of a mesh file."""

from __future__ import annotations

from pathlib import Path

from ._quality_cmd import add_reference_argument, resolve_reference


def register(subparsers) -> None:
    """Add the `report` subcommand."""
    parser = subparsers.add_parser(
        "report",
        help="write a self-contained HTML report of a mesh (3D view, quality, histograms)",
        description="Write one offline HTML page for a mesh file: an interactive 3D view, the "
        "quality table and histograms, and distances when --reference is given.",
    )
    parser.add_argument("input", metavar="INPUT", help="mesh file (.ply .obj .off .stl)")
    parser.add_argument(
        "-o", "--output", required=True, metavar="FILE", help="the HTML file to write"
    )
    parser.add_argument(
        "--png", metavar="DIR", help="also write a PNG montage (front, side, top, iso) into DIR"
    )
    add_reference_argument(parser)
    parser.add_argument(
        "--points", metavar="FILE", help="input point file to show as a layer of the 3D view"
    )
    parser.add_argument("--title", help="page title (default: built from the mesh)")
    parser.add_argument(
        "--max-view-faces",
        type=int,
        default=200_000,
        metavar="N",
        help="decimate the 3D view (only) above N faces (default: %(default)s)",
    )
    parser.set_defaults(run=run)


def run(args) -> int:
    """Read the mesh, write the report, print where it went."""
    from crustmesh.io import read_mesh, read_points
    from crustmesh.report import render_png, write_report

    mesh = read_mesh(args.input)
    reference = resolve_reference(args.reference)
    points = read_points(args.points) if args.points else None
    out = write_report(
        args.output,
        mesh,
        points=points,
        reference=reference,
        title=args.title,
        max_view_faces=args.max_view_faces,
    )
    quiet = getattr(args, "quiet", False)
    if not quiet:
        print(f"wrote {out}")
    if args.png:
        png = render_png(mesh, Path(args.png) / f"{Path(args.input).stem}.png")
        if not quiet:
            print(f"wrote {png}")
    return 0
