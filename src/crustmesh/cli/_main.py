"""Entry point: builds the parser from the subcommand modules and maps errors to exit codes.

Exit codes: 0 success; 2 bad usage or bad input (argparse's errors, `InputError` and its
subclasses such as `ReadError`, `WriteError`, an OSError naming a path); 1 anything else: a
missing backend or too little memory (`CrustmeshError`, with its message), or a bug in crustmesh,
reported in two lines with its type and last frame; 130 after SIGINT (Ctrl-C) and 143 after
SIGTERM. The native stages poll for signals between chunks of work, so either stops a run within
about a second; outputs are written to temporary files, which an interruption removes.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import logging
import signal
import sys
import threading
import traceback
from collections.abc import Sequence
from pathlib import Path

from ..errors import CrustmeshError, InputError, WriteError
from ._progress import install_progress

EXIT_OK, EXIT_INTERNAL, EXIT_USAGE = 0, 1, 2
EXIT_SIGINT, EXIT_SIGTERM = 128 + signal.SIGINT, 128 + signal.SIGTERM


class Terminated(BaseException):
    """SIGTERM arrived: unwind (removing temporary files) and exit 143.

    A BaseException, like KeyboardInterrupt, so that no ``except Exception`` on the way (logging
    swallows those) can stop it.
    """


@contextlib.contextmanager
def _sigterm_raises():
    """Turn SIGTERM into `Terminated` while the command runs (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        raise Terminated()

    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)

_SUBCOMMANDS = (
    "_reconstruct_cmd",
    "_demo_cmd",
    "_poles_cmd",
    "_normals_cmd",
    "_quality_cmd",
    "_report_cmd",
    "_info_cmd",
)


class _Version(argparse.Action):
    """``--version``: print crustmesh's version and exit (looked up only when asked)."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS,
                         help="print the version and exit")

    def __call__(self, parser, namespace, values, option_string=None):
        import crustmesh

        print(f"crustmesh {crustmesh.__version__}")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser with every subcommand registered."""
    parser = argparse.ArgumentParser(
        prog="crustmesh",
        description="Watertight surface reconstruction from point clouds (Voronoi-pole methods).",
    )
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress or summary output")
    parser.add_argument("-v", "--verbose", action="store_true", help="log every stage")
    parser.add_argument("--version", action=_Version)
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
        with _sigterm_raises():
            return int(args.run(args) or EXIT_OK)
    except KeyboardInterrupt:
        print("crustmesh: interrupted", file=sys.stderr)
        return EXIT_SIGINT
    except Terminated:
        print("crustmesh: terminated", file=sys.stderr)
        return EXIT_SIGTERM
    except (InputError, WriteError) as exc:
        print(f"crustmesh {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except OSError as exc:
        if exc.filename is None:  # not about a path the user named: the program's own failure
            return _internal_error(args.command, exc)
        print(f"crustmesh {args.command}: error: {exc.filename}: {exc.strerror or exc}",
              file=sys.stderr)
        return EXIT_USAGE
    except CrustmeshError as exc:  # on purpose, not the input's fault: no backend, no memory
        print(f"crustmesh {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_INTERNAL
    except Exception as exc:
        return _internal_error(args.command, exc)


def _internal_error(command: str, exc: BaseException) -> int:
    """Report a bug in crustmesh in two lines (the traceback with --verbose); return 1."""
    logging.getLogger("crustmesh").debug("internal error", exc_info=exc)
    frames = traceback.extract_tb(exc.__traceback__)
    where = ""
    if frames:
        last = frames[-1]
        where = f" (at {_short_path(last.filename)}:{last.lineno} in {last.name})"
    print(
        f"crustmesh {command}: internal error: {type(exc).__name__}: {exc}{where}\n"
        "This is a bug in crustmesh, please report it with the command line (-v shows the "
        "traceback).",
        file=sys.stderr,
    )
    return EXIT_INTERNAL


def _short_path(filename: str) -> str:
    """`filename` from the package folder on (``crustmesh/io/_ply.py``) when it is inside it."""
    path = Path(filename)
    package = Path(__file__).resolve().parents[1]
    try:
        return str(Path(package.name) / path.resolve().relative_to(package))
    except ValueError:
        return filename
