"""Delaunay tetrahedralisation with interchangeable backends (CGAL, SciPy's Qhull)."""

from ._backends import (
    BACKENDS,
    BUILD_REQUIREMENTS,
    delaunay_tetrahedra,
    first_copies,
    native_missing_reason,
    native_module,
    require_native,
    resolve_backend,
    use_parallel,
)
from ._triangulation import Triangulation, opposite_faces

__all__ = [
    "BACKENDS",
    "BUILD_REQUIREMENTS",
    "Triangulation",
    "delaunay_tetrahedra",
    "first_copies",
    "native_missing_reason",
    "native_module",
    "opposite_faces",
    "require_native",
    "resolve_backend",
    "use_parallel",
]
