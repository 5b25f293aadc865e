"""`crustmesh reconstruct INPUT -o OUTPUT`: a point file in, a mesh file out, a summary printed."""

from __future__ import annotations

import json
import time
from pathlib import Path

from .._choices import BACKENDS, HOLES, METHODS
from ..errors import InputError


def register(subparsers) -> None:
    """Add the `reconstruct` subcommand."""
    parser = subparsers.add_parser(
        "reconstruct",
        help="reconstruct a mesh from a point file",
        description="Reconstruct a triangle mesh from a point file (.pts .xyz .txt .csv .ply "
        ".off .obj .pcd .mat .npy .las/.laz) and write it (.ply .obj .off .stl).",
    )
    parser.add_argument("input", type=Path, help="point file")
    parser.add_argument("-o", "--output", type=Path, required=True, help="mesh file to write")
    add_reconstruction_options(parser)
    parser.set_defaults(run=run)


def add_reconstruction_options(parser) -> None:
    """Options shared by `reconstruct` and `demo`."""
    parser.add_argument(
        "--method",
        choices=METHODS,
        default="auto",
        help="auto measures the noise and chooses (default: auto)",
    )
    parser.add_argument(
        "--holes",
        choices=HOLES,
        default=None,
        help="crust and cocone: fill the small openings the filter leaves, or keep every "
        "opening open (a range scan, a scene); larger ones are kept and reported either way "
        "(default: fill, but where Delaunay triangles many sample spacings long span openings "
        "they are refused and those openings kept)",
    )
    parser.add_argument("--backend", choices=BACKENDS, default="auto", help="default: auto")
    parser.add_argument(
        "--raw",
        action="store_true",
        help="write the raw crust (no umbrella filtering; may be non-manifold)",
    )
    parser.add_argument(
        "--noise-threshold",
        type=float,
        default=0.6,
        metavar="R",
        help="bad-pole threshold r (Power Crust's -R); r >= 1 turns it off (default: 0.6)",
    )
    parser.add_argument(
        "--max-angle",
        type=float,
        default=60.0,
        metavar="DEG",
        help="umbrella filter's normal angle in degrees (default: 60)",
    )
    parser.add_argument(
        "--merge-tolerance",
        type=float,
        default=None,
        metavar="T",
        help="merge poles within T times the local feature size; 0 keeps every pole "
        "(default: 0.1 for the crust, 0.25 for the power crust)",
    )
    parser.add_argument(
        "--small-pole-ratio",
        type=float,
        default=4.0,
        metavar="C",
        help="power crust: leave out poles smaller than C times the estimated noise; 0 keeps "
        "them (default: 4)",
    )
    parser.add_argument(
        "--denoise",
        type=int,
        default=None,
        metavar="N",
        help="move the samples onto local quadric fits N times first, N from 0 to 100 (noisy "
        "scans; rounds sharp edges; default: chosen by --method auto from the noise, else 0)",
    )
    parser.add_argument(
        "--creases",
        choices=("on", "off"),
        default=None,
        help="crust and cocone: flip edges onto sharp creases after the filter (CAD parts; "
        "default: chosen by --method auto, on when the samples fit exactly except along "
        "creases, else off)",
    )
    parser.add_argument(
        "--decimate",
        nargs="?",
        const=True,
        default=False,
        type=int,
        metavar="N",
        help="with --method powercrust: decimate the surface to about N vertices (without N: "
        "the number of distinct samples)",
    )
    parser.add_argument(
        "--medial-axis",
        type=Path,
        metavar="FILE.ply",
        help="with --method powercrust: write the power shape (medial axis): its triangles, "
        "and its curves as edges in .ply and .obj",
    )
    parser.add_argument(
        "--report",
        type=Path,
        metavar="FILE.html",
        help="write a self-contained HTML report of the result",
    )
    parser.add_argument(
        "--json", metavar="FILE", help="write the diagnostics as JSON ('-': stdout)"
    )
    parser.add_argument(
        "--tiles",
        type=_tile_count,
        metavar="N|auto",
        help="cocone only: reconstruct in N tiles on Dask ('auto': enough for the memory of a "
        "worker), with the same faces as in one piece; needs crustmesh[distributed]",
    )
    parser.add_argument(
        "--scheduler",
        metavar="threads|processes|ADDRESS",
        help="with --tiles: local threads, local worker processes (default), or a running Dask "
        "scheduler's address (tcp://host:8786) whose workers share the temporary folder",
    )


def _tile_count(text: str):
    """Parse --tiles: a positive integer or 'auto'."""
    import argparse

    if text == "auto":
        return text
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer or 'auto'; got {text!r}")
    return value


def run(args) -> int:
    """Read, reconstruct, write, summarise."""
    from ..io import read_points

    check_outputs(args)
    cloud = read_points(args.input)
    return reconstruct_and_write(cloud, args, source=str(args.input), n_dropped=cloud.n_dropped)


def check_outputs(args) -> None:
    """Refuse unwritable output paths and formats before any work (the report makes its folder)."""
    from ..io import check_writable

    if args.medial_axis is not None and args.method != "powercrust":
        raise InputError("--medial-axis needs --method powercrust")
    if args.creases == "on" and (args.raw or args.method == "powercrust"):
        raise InputError("--creases on needs --method auto, crust or cocone without --raw (its "
                         "flips work on the filtered surface)")
    for path, kind in ((args.output, "mesh"), (args.medial_axis, "mesh"),
                       (None if args.json in (None, "-") else args.json, "file")):
        if path is not None:
            check_writable(path, kind)


def reconstruct_and_write(points, args, *, source: str, n_dropped: int = 0) -> int:
    """Reconstruct `points` with the options in `args`, write `args.output`, print a summary.

    A `PointCloud`'s ``point_data`` reaches the mesh's ``vertex_data`` (crust and cocone) and
    is written with it.
    """
    from .. import reconstruct
    from ..io import write_mesh, write_text_atomic

    start = time.perf_counter()
    mesh = reconstruct(
        points,
        args.method,
        holes=args.holes,
        filter=None if args.raw else "umbrella",
        noise_threshold=args.noise_threshold,
        max_angle_deg=args.max_angle,
        merge_tolerance=args.merge_tolerance,
        small_pole_ratio=args.small_pole_ratio,
        denoise=args.denoise,
        creases=None if args.creases is None else args.creases == "on",
        decimate=args.decimate,
        backend=args.backend,
        tiles=args.tiles,
        scheduler=args.scheduler,
    )
    write_mesh(args.output, mesh)
    medial_axis = getattr(mesh, "medial_axis", None)
    if args.medial_axis is not None:
        write_mesh(args.medial_axis, medial_axis)
    if args.report is not None:
        from ..report import write_report

        write_report(
            args.report, mesh, points=points, medial_axis=medial_axis, title=f"crustmesh: {source}"
        )
    elapsed = time.perf_counter() - start
    d = mesh.diagnostics
    if args.json:
        text = json.dumps(d.as_dict(), indent=2)
        if args.json == "-":
            print(text)
        else:
            write_text_atomic(args.json, text + "\n")
    if not args.quiet:
        lines = [
            f"input      {source}: {d.n_points} points"
            + (f" ({n_dropped} non-finite dropped)" if n_dropped else ""),
            f"duplicates {d.n_duplicates} merged"
            + (f" ({d.n_near_duplicates} of them near copies, not exact)" if d.n_near_duplicates
               else ""),
            f"method     {d.method} on {d.backend}"
            + (f" (auto: {d.auto_reason})" if d.auto_reason else ""),
            f"triangles  {d.n_faces}"
            + (
                f" (from {d.n_candidates} candidate triangles)"
                if d.n_candidates not in (None, d.n_faces)
                else ""
            ),
        ]
        if d.n_poles is not None:  # the cocone reads pole vectors only and counts no pole
            lines.insert(3, f"poles      {d.n_poles} ({d.n_bad_poles} bad"
                         + (f", {d.n_small_poles} below the noise" if d.n_small_poles else "")
                         + f" left out, {d.n_merged_poles} merged into nearby larger ones)")
        if d.is_watertight is not None:
            lines.append(
                f"watertight {'yes' if d.is_watertight else 'no'}"
                f" (manifold {'yes' if d.is_manifold else 'no'}, "
                f"{d.n_boundary_edges} boundary edges, {d.n_components} component(s), "
                f"genus {d.genus})"
            )
        if d.openings:
            shown = ", ".join(str(n) for n in d.openings[:5]) + (", ..." if len(d.openings) > 5
                                                                  else "")
            lines.append(f"openings   {len(d.openings)} ({shown} edges)"
                         + (", kept as asked" if args.holes == "keep" else
                            ", kept: triangles spanning them refused" if d.holes == "keep"
                            and d.removed.get("opening") else
                            ", kept: wide loops with no sample across, not patched"
                            if d.holes == "keep" else ""))
        if d.n_holes_filled or d.n_handles_removed:
            lines.append(f"repaired   {d.n_holes_filled or 0} hole(s) filled "
                         f"({d.n_holes_delaunay or 0} with Delaunay faces, "
                         f"{d.n_loops_joined or 0} joined in facing pairs), "
                         f"{d.n_handles_removed or 0} spurious handle(s) cut")
        if d.n_crease_flips is not None:
            lines.append(f"creases    {d.n_crease_flips} edge(s) flipped onto sharp creases")
        if d.n_stray_components or d.n_samples_inserted:
            lines.append(f"strays     {d.n_stray_components or 0} small piece(s) merged into the "
                         f"sheet, {d.n_samples_inserted or 0} skipped sample(s) inserted")
        if d.n_vertices_unused:
            lines.append(f"left out   {d.n_vertices_unused} sample(s) in no face")
        if d.tiling:
            lines.append(f"tiles      {d.tiling['n_tiles']} ({d.tiling['points_triangulated']} "
                         f"points triangulated with their halos, up to "
                         f"{d.tiling['max_rounds']} round(s) per tile)")
        if d.denoise_steps:
            lines.append(f"denoised   {d.denoise_steps} step(s): vertices are the moved samples")
        if d.noise_level is not None:
            lines.append(f"noise      about {d.noise_level:.2f} x the sample spacing")
        lines.extend(f"warning    {message}" for message in d.warnings)
        lines.append(f"time       {elapsed:.2f} s")
        lines.append(f"written    {args.output}")
        for extra in (args.medial_axis, args.report):
            if extra is not None:
                lines.append(f"written    {extra}")
        print("\n".join(lines))
    return 0
