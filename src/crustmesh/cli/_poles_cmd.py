r"""`crustmesh poles INPUT`: bad and total poles at one noise threshold or over a sweep.

Examples
--------
The seed's Table 1, exactly as the Power Crust program prints it, compared with the paper::

    crustmesh poles knot.pts --compat powercrust --sweep 0.5,0.55,0.58,0.6,0.62,0.65 \\
        --reference seed --csv table1.csv --plot table1

A regular grid (STOP is included when it lies on the grid)::

    crustmesh poles scan.ply --sweep 0.5:1.0:0.05 --json sweep.json
"""

from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path

from .._choices import BACKENDS
from ..errors import InputError

REFERENCES = ("seed", "none")
# Steps are rounded to this many decimals so that 0.5:1.0:0.05 gives 0.55, not 0.5500000001.
_DIGITS = 10
_MAX_THRESHOLDS = 10000


def register(subparsers) -> None:
    """Add the `poles` subcommand."""
    parser = subparsers.add_parser(
        "poles", help="count bad and total poles under a noise threshold (the seed's Table 1)",
        description="Count the poles and the bad poles of a point file at one noise "
        "threshold or over a sweep, optionally in the Power Crust compatible mode that "
        "reproduces the seed paper's Table 1, and write the table as CSV/JSON and plots.",
        epilog="The seed's Table 1 (knot.pts from the Power Crust distribution): "
        "crustmesh poles knot.pts --compat powercrust --sweep 0.5,0.55,0.58,0.6,0.62,0.65 "
        "--reference seed",
    )
    parser.add_argument("input", type=Path, help="point file (.pts .xyz .ply .off .obj ...)")
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--threshold", "-R", type=float, metavar="R",
                       help="one noise threshold r > 0 (default: 0.6; r >= 1 turns the test off)")
    which.add_argument("--sweep", metavar="SPEC",
                       help="thresholds as START:STOP:STEP (STOP included when on the grid) or "
                       "a comma-separated list R1,R2,...")
    parser.add_argument("--compat", choices=("powercrust",), default=None,
                        help="count exactly as the Power Crust program prints "
                        "(default: crustmesh's own poles)")
    parser.add_argument("--reference", choices=REFERENCES, default="none",
                        help="'seed': compare with the seed paper's Table 1 (meant for knot.pts "
                        "with --compat powercrust); default: none")
    parser.add_argument("--backend", choices=BACKENDS, default="auto", help="default: auto")
    parser.add_argument("--mesh-outcome", action="store_true",
                        help="also reconstruct at each threshold and report faces, watertight "
                        "and boundary edges (slower)")
    parser.add_argument("--csv", metavar="FILE", help="write the table as CSV ('-': stdout)")
    parser.add_argument("--json", metavar="FILE", help="write the table as JSON ('-': stdout)")
    parser.add_argument("--plot", metavar="PREFIX",
                        help="write PREFIX_bad_poles.png/.svg and PREFIX_total_poles.png/.svg")
    parser.set_defaults(run=run)


def run(args) -> int:
    """Read the points, sweep, print the table and write the requested files."""
    from ..analysis import SEED_TABLE_1, pole_sweep
    from ..io import check_writable, read_points
    from ..poles import check_threshold

    for path in (args.csv, args.json, args.plot and f"{args.plot}_bad_poles.png"):
        if path and path != "-":
            check_writable(path, "file")

    if args.sweep:
        thresholds = parse_thresholds(args.sweep)
    else:
        thresholds = [check_threshold(0.6 if args.threshold is None else args.threshold,
                                      "--threshold")]
    reference = SEED_TABLE_1 if args.reference == "seed" else None
    if reference is not None and (args.compat != "powercrust" or args.input.name != "knot.pts"):
        print("crustmesh poles: note: the seed's Table 1 is for knot.pts with --compat "
              "powercrust; comparing anyway", file=sys.stderr)
    cloud = read_points(args.input)
    sweep = pole_sweep(
        cloud.points, thresholds, compat=args.compat, backend=args.backend,
        reconstruct=_reconstructor(args.backend) if args.mesh_outcome else None,
        reference=reference, source=args.input.name,
    )

    to_stdout = "-" in (args.csv, args.json)
    if not args.quiet and not to_stdout:
        mode = "Power Crust compatible" if args.compat else "crustmesh poles"
        print(f"{args.input}: {sweep.n_points} points, {mode}, backend {sweep.backend}")
        print(sweep.to_table())
        matches = sweep.matches_reference()
        if matches is not None:
            known = [sweep.reference_at(r) is not None for r in sweep.thresholds]
            print(f"seed's Table 1: {int(matches.sum())} of the {sum(known)} rows at these "
                  "thresholds match")
    written = []
    if args.csv:
        written.append(_write_or_print(args.csv, sweep.to_csv, lambda: sweep.csv_text().rstrip()))
    if args.json:
        written.append(_write_or_print(args.json, sweep.to_json,
                                       lambda: json.dumps(sweep.as_dict(), indent=2)))
    if args.plot:
        written += write_plots(sweep, args.plot)
    if not args.quiet and not to_stdout:
        for path in filter(None, written):
            print(f"written {path}")
    return 0


def parse_thresholds(spec: str) -> list[float]:
    """Parse "START:STOP:STEP" (STOP included when on the grid) or "R1,R2,..." into floats.

    Raises
    ------
    ValueError
        If the text is not of either form, STEP <= 0, STOP < START, or a threshold <= 0.
    """
    from ..poles import check_threshold

    text = spec.strip()
    parts = text.split(":") if ":" in text else None
    try:
        if parts is None:
            values = [float(p) for p in text.split(",") if p.strip()]
            if not values:
                raise InputError("empty")
        else:
            start, stop, step = (float(p) for p in parts)
    except ValueError:  # also a wrong number of parts
        raise InputError(
            f"--sweep must be START:STOP:STEP or a list R1,R2,...; got {spec!r}"
        ) from None
    if parts is not None:
        if not all(math.isfinite(v) for v in (start, stop, step)) or step <= 0 or stop < start:
            raise InputError(
                f"--sweep START:STOP:STEP needs finite values, STEP > 0 and STOP >= START; "
                f"got {spec!r}"
            )
        count = math.floor((stop - start) / step + 1e-9) + 1
        if count > _MAX_THRESHOLDS:
            raise InputError(
                f"--sweep gives {count} thresholds, more than {_MAX_THRESHOLDS}; got {spec!r}"
            )
        values = [round(start + k * step, _DIGITS) for k in range(count)]
    return [check_threshold(v, "--sweep thresholds") for v in values]


def write_plots(sweep, prefix: str) -> list[Path]:
    """Write PREFIX_bad_poles.png/.svg and PREFIX_total_poles.png/.svg; return the paths."""
    from ..io import atomic_output
    from ..report import plot_pole_sweep

    # Raises BackendUnavailableError (exit 2, with the install hint) without matplotlib.
    figures = dict(zip(("bad_poles", "total_poles"), plot_pole_sweep(sweep), strict=True))
    import matplotlib

    paths = []
    # A fixed SVG id salt and no date: regenerating unchanged figures gives identical files.
    with matplotlib.rc_context({"svg.hashsalt": "crustmesh"}):
        for name, fig in figures.items():
            for ext in ("png", "svg"):
                path = Path(f"{prefix}_{name}.{ext}")
                metadata = {"Date": None} if ext == "svg" else {"Software": None}
                with atomic_output(path) as handle:
                    fig.savefig(handle, format=ext, dpi=150, metadata=metadata)
                paths.append(path)
    return paths


def _reconstructor(backend: str):
    """``(points, threshold) -> Mesh`` through `crustmesh.reconstruct`'s noise threshold."""
    from .. import reconstruct

    def run_one(points, threshold):
        return reconstruct(points, noise_threshold=threshold, backend=backend)

    return run_one


def _write_or_print(target: str, write, text) -> Path | None:
    if target == "-":
        print(text())
        return None
    return write(os.fspath(target))


def standalone_main(argv=None) -> int:
    """Run `poles` on its own (``python -m crustmesh.cli._poles_cmd INPUT ...``).

    The same options and exit codes as ``crustmesh poles``: 0 success, 2 bad usage or input.
    """
    import argparse

    from ..errors import CrustmeshError

    parser = argparse.ArgumentParser(prog="crustmesh")
    parser.add_argument("-q", "--quiet", action="store_true", help="no summary output")
    parser.add_argument("-v", "--verbose", action="store_true", help="log every stage")
    register(parser.add_subparsers(dest="command", required=True))
    try:
        args = parser.parse_args(["poles", *(sys.argv[1:] if argv is None else argv)])
    except SystemExit as exc:
        return int(exc.code or 0)
    try:
        return int(args.run(args) or 0)
    except (CrustmeshError, ValueError, TypeError, FileNotFoundError, IsADirectoryError) as exc:
        print(f"crustmesh poles: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(standalone_main())
