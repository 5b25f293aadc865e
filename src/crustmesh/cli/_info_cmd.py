"""`crustmesh info`: versions, the active backend, whether TBB is on, and what is missing."""

from __future__ import annotations

import platform
import sys


def register(subparsers) -> None:
    """Add the `info` subcommand."""
    parser = subparsers.add_parser(
        "info", help="print versions and the active backend (exit 1 if the native module is "
                     "missing)")
    parser.set_defaults(run=run)


def run(args) -> int:
    """Print the versions and backends; return 1 when the native module is missing."""
    import numpy
    import scipy

    import crustmesh
    from crustmesh.delaunay import (
        BUILD_REQUIREMENTS,
        native_missing_reason,
        native_module,
        resolve_backend,
    )

    native = native_module()
    missing = None if native is not None else native_missing_reason() or "it cannot be loaded"
    rows = [
        ("crustmesh", crustmesh.__version__),
        ("python", platform.python_version()),
        ("numpy", numpy.__version__),
        ("scipy", scipy.__version__),
        ("backend (auto)", resolve_backend("auto")),
        ("native module", "built" if native else f"MISSING: {missing}"),
        ("CGAL", native.cgal_version if native else "n/a"),
        ("TBB", ("built" if native.tbb else "not built") if native else "n/a"),
        ("parallel insertion", _parallel_insertion(native)),
    ]
    for optional in ("matplotlib", "laspy"):
        try:
            module = __import__(optional)
            rows.append((optional, getattr(module, "__version__", "installed")))
        except ImportError:
            rows.append((optional, "not installed"))
    width = max(len(k) for k, _ in rows)
    for key, value in rows:
        print(f"{key.ljust(width)}  {value}")
    if native is None:
        print(
            "crustmesh info: the native CGAL module is missing, so `crustmesh reconstruct` "
            "(its umbrella filter), `--method powercrust` and `crustmesh demo` cannot run; only "
            "backend='scipy' Delaunay and the readers, writers and quality measures work. "
            f"Install {BUILD_REQUIREMENTS} and reinstall crustmesh.",
            file=sys.stderr,
        )
        return 1
    return 0


def _parallel_insertion(native) -> str:
    """Say whether parallel insertion is on, off, or not in this build, and how to change it."""
    from crustmesh.delaunay import use_parallel

    if native is None:
        return "n/a"
    if not native.parallel:
        return "not built (pip install -Ccmake.define.CRUSTMESH_PARALLEL_DELAUNAY=ON, needs TBB)"
    return "on" if use_parallel() else "off (CRUSTMESH_PARALLEL=1 turns it on)"
