"""`crustmesh info`: versions, the active backend, whether TBB is on."""

from __future__ import annotations

import platform


def register(subparsers) -> None:
    """Add the `info` subcommand."""
    parser = subparsers.add_parser("info", help="print versions and the active backend")
    parser.set_defaults(run=run)


def run(args) -> int:
    """Print the versions and backends."""
    import numpy
    import scipy

    import crustmesh
    from crustmesh.delaunay import native_module, resolve_backend, use_parallel

    native = native_module()
    rows = [
        ("crustmesh", crustmesh.__version__),
        ("python", platform.python_version()),
        ("numpy", numpy.__version__),
        ("scipy", scipy.__version__),
        ("backend (auto)", resolve_backend("auto")),
        ("CGAL", native.cgal_version if native else "not built"),
        ("TBB", ("built" if native.parallel else "not built") if native else "n/a"),
        (
            "parallel insertion",
            "on" if use_parallel() else "off (CRUSTMESH_PARALLEL=1 turns it on)",
        ),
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
    return 0
