"""Delaunay tetrahedralisation with interchangeable backends (CGAL, SciPy's Qhull)."""

from ._backends import BACKENDS, delaunay_tetrahedra, native_module, resolve_backend, use_parallel
from ._triangulation import Triangulation, opposite_faces

__all__ = [
    "BACKENDS",
    "Triangulation",
    "delaunay_tetrahedra",
    "native_module",
    "opposite_faces",
    "resolve_backend",
    "use_parallel",
]
