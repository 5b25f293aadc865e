"""Delaunay backends (CGAL through the native module, SciPy's Qhull) behind one function."""

from __future__ import annotations

import importlib
import importlib.util
import logging
import os
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from .. import _choices
from .._validation import as_points, check_choice
from ..errors import BackendUnavailableError, DegenerateInputError
from ._triangulation import Triangulation

logger = logging.getLogger(__name__)

Backend = Literal["auto", "cgal", "scipy"]
#: The values of ``backend=``: "auto" (CGAL when built), "cgal", or SciPy's Qhull.
BACKENDS = _choices.BACKENDS
#: What a machine needs to build crustmesh's native module (scripts/setup.sh installs it).
BUILD_REQUIREMENTS = (
    "a C++17 compiler, CMake and CGAL (Debian/Ubuntu: apt-get install g++ cmake libcgal-dev "
    "libgmp-dev libmpfr-dev libboost-dev, and libtbb-dev for the parallel loops)"
)


def native_module():
    """Return the compiled module `crustmesh._native`, or None when it was not built."""
    try:
        return importlib.import_module("crustmesh._native")
    except ImportError:
        return None


def native_missing_reason() -> str | None:
    """Say why `crustmesh._native` cannot be used, or return None when it can.

    Returns
    -------
    str or None
        "it was not built" when no compiled file exists, else the ImportError's own text (a
        missing shared library, a module built for another Python).
    """
    if importlib.util.find_spec("crustmesh._native") is None:
        return "it was not built (no crustmesh/_native*.so in the installed package)"
    try:
        importlib.import_module("crustmesh._native")
    except ImportError as exc:
        return f"it cannot be loaded: {exc}"
    return None


def require_native(purpose: str):
    """Return `crustmesh._native`, or raise a BackendUnavailableError saying what is missing.

    Parameters
    ----------
    purpose : str
        What needs the module, the start of the message ("filter_crust").

    Raises
    ------
    BackendUnavailableError
        If the module is missing or cannot be loaded; the message says why and how to get it.
    """
    native = native_module()
    if native is not None:
        return native
    reason = native_missing_reason() or "it cannot be loaded"
    raise BackendUnavailableError(
        f"{purpose} needs crustmesh's native CGAL module, but {reason}. Install "
        f"{BUILD_REQUIREMENTS}, then reinstall crustmesh from its source (bash scripts/setup.sh, "
        "or pip install . in a checkout)"
    )


def use_parallel() -> bool:
    """Whether CGAL inserts points with TBB threads.

    Only a native module built with ``CRUSTMESH_PARALLEL_DELAUNAY=ON`` (and TBB) can: CGAL's
    concurrent triangulation data structure that parallel insertion needs made every
    triangulation 10-25% slower when inserting sequentially, so the default build leaves it out
    and this is False. In such a build, ``CRUSTMESH_PARALLEL=1`` or ``0`` decides when set;
    otherwise parallel insertion is used with at least 4 usable cores (measured on 2 cores it
    was slower than sequential insertion: lock contention, worse when the cores are busy).
    """
    native = native_module()
    if native is None or not native.parallel:
        return False
    setting = os.environ.get("CRUSTMESH_PARALLEL")
    if setting is not None:
        return setting != "0"
    return len(os.sched_getaffinity(0)) >= 4


def resolve_backend(backend: str) -> str:
    """Return the backend that `backend` selects: "cgal" or "scipy".

    Raises
    ------
    BackendUnavailableError
        If "cgal" is asked for and the native module is missing.
    """
    check_choice(backend, "backend", BACKENDS)
    if backend == "scipy":
        return "scipy"
    if native_module() is not None:
        return "cgal"
    if backend == "cgal":
        require_native("backend='cgal' (use backend='scipy' for SciPy's Qhull)")
    return "scipy"


def delaunay_tetrahedra(points: ArrayLike, *, backend: Backend = "auto") -> Triangulation:
    """Delaunay triangulation of 3D points.

    Parameters
    ----------
    points : (N, 3) array_like of float
        Points; exact duplicates are allowed and merged (see `Triangulation.vertex_map`).
    backend : {"auto", "cgal", "scipy"}
        "auto" uses CGAL when the native module is built, else SciPy's Qhull. Default: "auto".

    Returns
    -------
    Triangulation

    Raises
    ------
    DegenerateInputError
        Fewer than 4 distinct points, or all points coplanar or collinear.

    Notes
    -----
    CGAL inserts in parallel when `use_parallel` says so; both release the GIL. Expected cost is
    O(N log N) for surface samples.

    Examples
    --------
    >>> import numpy as np
    >>> tri = delaunay_tetrahedra(np.eye(4, 3), backend="scipy")
    >>> tri.tetrahedra.shape
    (1, 4)
    """
    pts = as_points(points)
    chosen = resolve_backend(backend)
    first, vertex_map = first_copies(pts)
    if np.count_nonzero(first) < 4:
        raise DegenerateInputError(
            f"points must contain at least 4 distinct points; got {np.count_nonzero(first)}"
        )
    if vertex_map is None:
        vertex_map = np.arange(len(pts), dtype=np.int64)
    if chosen == "cgal":
        tri = Triangulation(pts, vertex_map, chosen, native=_cgal(pts, np.flatnonzero(first)))
    else:
        tets, nbrs = _scipy(pts)
        tets = vertex_map[tets]
        tri = Triangulation(pts, vertex_map, chosen, tetrahedra=tets, neighbours=nbrs)
    logger.debug("%s Delaunay: %d points, %d tetrahedra", chosen, len(pts), tri.n_tetrahedra)
    return tri


def first_copies(pts: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """Find exact duplicate rows.

    Parameters
    ----------
    pts : (N, 3) ndarray of float64
        Finite coordinates; -0.0 and 0.0 are the same value.

    Returns
    -------
    first : (N,) ndarray of bool
        Each distinct row's first copy (lowest index).
    vertex_map : (N,) ndarray of int64 or None
        The first copy standing for each row; None when every row is distinct.

    Notes
    -----
    Rows are grouped by a 64-bit hash of their bits (one stable sort of N keys: 0.1 s for 1M
    rows, where sorting the rows themselves took 1.4 s); equal hashes of unequal rows fall back
    to sorting the rows, so the result is exact either way.
    """
    rows = np.ascontiguousarray(pts, dtype=np.float64) + 0.0  # -0.0 + 0.0 is 0.0
    bits = rows.view(np.uint64).reshape(len(rows), 3)
    hashes = _row_hash(bits)
    order = np.argsort(hashes, kind="stable")
    sorted_bits = bits[order]
    same_row = np.all(sorted_bits[1:] == sorted_bits[:-1], axis=1)
    keys = hashes[order]
    if not np.array_equal(keys[1:] == keys[:-1], same_row):  # a collision: sort the rows
        order = np.lexsort(rows.T[::-1])
        sorted_bits = bits[order]
        same_row = np.all(sorted_bits[1:] == sorted_bits[:-1], axis=1)
    new_group = np.ones(len(rows), dtype=bool)
    new_group[1:] = ~same_row
    if new_group.all():
        return new_group, None
    group = np.cumsum(new_group) - 1
    # Both sorts are stable, so the first row of each group is the lowest input index.
    representative = order[new_group][group]
    vertex_map = np.empty(len(rows), dtype=np.int64)
    vertex_map[order] = representative
    return vertex_map == np.arange(len(rows)), vertex_map


def _row_hash(bits: np.ndarray) -> np.ndarray:
    """(N,) uint64 hash of the rows of an (N, 3) uint64 array (splitmix64's mixing steps)."""
    h = bits[:, 0] * np.uint64(0x9E3779B97F4A7C15)
    for column, factor in ((1, 0xBF58476D1CE4E5B9), (2, 0x94D049BB133111EB)):
        h = (h ^ (h >> np.uint64(31)) ^ bits[:, column]) * np.uint64(factor)
    return h ^ (h >> np.uint64(29))


def _cgal(pts: np.ndarray, rows: np.ndarray):
    """Triangulate ``pts[rows]`` (distinct rows) natively."""
    native = native_module()
    try:
        return native.SampleTriangulation(pts, rows, None, use_parallel())
    except ArithmeticError as exc:
        raise DegenerateInputError(f"points cannot be triangulated in 3D: {exc}") from None


def _scipy(pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    from scipy.spatial import Delaunay, QhullError

    try:
        tri = Delaunay(pts)
    except QhullError as exc:
        first_line = str(exc).strip().splitlines()[0] if str(exc).strip() else "Qhull failed"
        raise DegenerateInputError(
            f"points cannot be triangulated in 3D (coplanar or collinear?): {first_line}"
        ) from None
    tets = tri.simplices.astype(np.int64)
    nbrs = tri.neighbors.astype(np.int64)
    # Qhull may list simplices with either orientation; make them all positive.
    a, b, c, d = (pts[tets[:, k]] for k in range(4))
    det = np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)
    flip = det < 0
    tets[flip] = tets[flip][:, [1, 0, 2, 3]]
    nbrs[flip] = nbrs[flip][:, [1, 0, 2, 3]]
    return tets, nbrs
