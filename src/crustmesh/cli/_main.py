"""Entry point: builds the parser from the subcommand modules and maps errors to exit codes.

Exit codes: 0 success, 2 bad usage or bad input, 1 internal error.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys
from collections.abc import Sequence

from ..errors import CrustmeshError
from ._progress import install_progress

EXIT_OK, EXIT_INTERNAL, EXIT_USAGE = 0, 1, 2

_SUBCOMMANDS = (
    "_reconstruct_cmd",
    "_demo_cmd",
    "_poles_cmd",
    "_quality_cmd",
    "_report_cmd",
    "_info_cmd",
)


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser with every subcommand registered."""
    parser = argparse.ArgumentParser(
        prog="crustmesh",
        description="Watertight surface reconstruction from point clouds (Voronoi-pole methods).",
    )
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress or summary output")
    parser.add_argument("-v", "--verbose", action="store_true", help="log every stage")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in _SUBCOMMANDS:
        importlib.import_module(f"{__package__}.{name}").register(sub)
    # -q and -v also after the subcommand; SUPPRESS keeps a subcommand from resetting them.
    for subparser in sub.choices.values():
        subparser.add_argument("-q", "--quiet", action="store_true", default=argparse.SUPPRESS,
                               help="no progress or summary output")
        subparser.add_argument("-v", "--verbose", action="store_true",
                               default=argparse.SUPPRESS, help="log every stage")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line and return its exit code (the console script exits with it)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse exits 2 on bad usage, 0 on --help
        return int(exc.code or 0)
    install_progress(quiet=args.quiet, verbose=args.verbose)
    try:
        return int(args.run(args) or EXIT_OK)
    except (CrustmeshError, ValueError, TypeError, FileNotFoundError, IsADirectoryError) as exc:
        print(f"crustmesh {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("crustmesh: interrupted", file=sys.stderr)
        return EXIT_INTERNAL
    except Exception as exc:  # an internal error: say so, with the traceback when verbose
        logging.getLogger("crustmesh").debug("internal error", exc_info=True)
        print(
            f"crustmesh {args.command}: internal error: {type(exc).__name__}: {exc}",
            file=sys.stderr,
        )
        return EXIT_INTERNAL
