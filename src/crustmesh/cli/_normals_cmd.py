"""`crustmesh normals INPUT -o OUT.ply`: the samples with outward normals, as PLY ``nx ny nz``."""

from __future__ import annotations

import time
from pathlib import Path

from .._choices import BACKENDS
from ..errors import InputError

#: Point formats whose writer stores a ``"normal"`` entry of ``point_data`` (PLY: nx, ny, nz).
NORMAL_FORMATS = (".ply",)


def register(subparsers) -> None:
    """Add the `normals` subcommand."""
    parser = subparsers.add_parser(
        "normals",
        help="write the points with outward normals (PLY nx ny nz)",
        description="Estimate outward, consistently oriented unit normals of a point file "
        "(.pts .xyz .txt .csv .ply .off .obj .pcd .mat .npy .las/.laz) from its reconstruction "
        "and write the points with them as a PLY file (properties nx, ny, nz; the input's "
        "other per-point attributes, such as colours, are kept).",
    )
    parser.add_argument("input", type=Path, help="point file")
    parser.add_argument("-o", "--output", type=Path, required=True,
                        help="point file to write (.ply)")
    parser.add_argument("--method", choices=("crust", "cocone"), default="cocone",
                        help="the reconstruction that orients them (default: cocone, about "
                        "half the crust's time)")
    parser.add_argument("--backend", choices=BACKENDS, default="auto", help="default: auto")
    parser.add_argument("--ascii", action="store_true", help="write ASCII PLY (default: binary)")
    parser.set_defaults(run=run)


def run(args) -> int:
    """Read, estimate the normals, write, summarise."""
    from .. import normals
    from ..io import check_writable, read_points, write_points

    if args.output.suffix.lower() not in NORMAL_FORMATS:
        raise InputError(
            f"{args.output}: normals are written to {', '.join(NORMAL_FORMATS)} files (the "
            f"point formats that store them); got {args.output.suffix or 'no extension'}"
        )
    check_writable(args.output, "points")
    start = time.perf_counter()
    cloud = read_points(args.input)
    estimated = normals(cloud.points, args.method, backend=args.backend)
    write_points(args.output, cloud.points, binary=not args.ascii,
                 point_data={**cloud.point_data, "normal": estimated})
    if not args.quiet:
        replaced = " (replacing the file's own)" if "normal" in cloud.point_data else ""
        print(f"input      {args.input}: {cloud.n_points} points"
              + (f" ({cloud.n_dropped} non-finite dropped)" if cloud.n_dropped else ""))
        print(f"normals    {len(estimated)} outward unit normals from the {args.method}"
              f"{replaced}")
        print(f"time       {time.perf_counter() - start:.2f} s")
        print(f"written    {args.output}")
    return 0
