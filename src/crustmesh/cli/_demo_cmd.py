"""`crustmesh demo`: reconstruct the built-in trefoil-knot sample and write it here."""

from __future__ import annotations

from pathlib import Path

from ._reconstruct_cmd import add_reconstruction_options, check_outputs, reconstruct_and_write


def register(subparsers) -> None:
    """Add the `demo` subcommand."""
    parser = subparsers.add_parser(
        "demo",
        help="reconstruct the built-in knot sample",
        description="Sample a trefoil-knot tube (20,000 random points, seed 0), reconstruct it "
        "and write the mesh to the current folder.",
    )
    parser.add_argument(
        "-o",
        "--output",
        type=Path,
        default=Path("crustmesh-demo-knot.ply"),
        help="default: crustmesh-demo-knot.ply",
    )
    parser.add_argument("-n", "--points", type=int, default=20000, help="default: 20000")
    add_reconstruction_options(parser)
    parser.set_defaults(run=run)


def run(args) -> int:
    """Sample the knot and reconstruct it."""
    from ..datasets import knot

    check_outputs(args)
    sample = knot(args.points, rng=0)
    return reconstruct_and_write(
        sample.points, args, source=f"built-in knot ({args.points} points)"
    )
