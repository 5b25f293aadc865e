"""`self_intersections`: the pairs of faces of a mesh that cross, counted by CGAL."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_faces, as_points
from ..delaunay import native_module
from ..errors import BackendUnavailableError

__all__ = ["self_intersections"]


def self_intersections(vertices: ArrayLike, faces: ArrayLike) -> np.ndarray:
    """Find the pairs of faces of a triangle mesh that intersect.

    Two faces intersect when they share a point that the mesh's connectivity does not explain:
    faces with a common edge intersect only if they are coplanar and overlap, faces with a
    common vertex only if one meets the other's opposite edge, other faces if they touch at all.
    This is CGAL's ``Polygon_mesh_processing::self_intersections``, with exact predicates; a
    mesh that has such a pair is refused by TetGen, booleans and slicers.

    Parameters
    ----------
    vertices : (N, 3) array_like of float
        Vertex coordinates.
    faces : (K, 3) array_like of int
        Triangles as rows of vertex indices. They must form an oriented 2-manifold, possibly
        with boundary: every edge in at most two faces, traversed in opposite directions.

    Returns
    -------
    (P, 2) ndarray of int64
        Row indices ``(i, j)`` into `faces`, ``i <= j``, sorted, each pair once. A face whose
        corners are collinear is a pair with itself, ``(i, i)``, as CGAL reports it.

    Raises
    ------
    ValueError
        If a coordinate is not finite, an index is out of range, a face repeats a vertex, or
        the faces are not an oriented 2-manifold (the message names the first such row).
    TypeError
        If the arrays do not hold numbers (vertices) or integers (faces).
    BackendUnavailableError
        If the native module (CGAL) is not built.

    See Also
    --------
    mesh_topology : whether the faces are an oriented manifold.
    mesh_quality : reports the number of pairs as ``n_self_intersections``.

    Notes
    -----
    One axis-aligned box per face, CGAL's box-intersection sweep, then an exact test per
    overlapping pair: about O(K log K) on a mesh whose faces are of similar size.

    Examples
    --------
    >>> import numpy as np
    >>> vertices = np.array([[0, 0, 0], [2, 0, 0], [0, 2, 0],
    ...                      [0.5, 0.5, -1], [0.5, 0.5, 1], [3, 3, 0]], float)
    >>> self_intersections(vertices, [[0, 1, 2], [3, 4, 5]])
    array([[0, 1]])
    """
    verts = as_points(vertices, "vertices", min_rows=0)
    tri = as_faces(faces, len(verts))
    native = native_module()
    if native is None or not hasattr(native, "self_intersections"):
        raise BackendUnavailableError(
            "self_intersections needs the native module crustmesh._native; reinstall crustmesh "
            "with a C++ compiler and libcgal-dev available"
        )
    return np.asarray(native.self_intersections(verts, tri), dtype=np.int64).reshape(-1, 2)
