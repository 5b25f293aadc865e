"""`normals`: oriented unit normals of surface samples, from the reconstructed surface.

A normal's direction is easy to estimate locally (the pole vector, a plane fit); its sign is
not: propagating it over a neighbour graph, as Open3D's
``orient_normals_consistent_tangent_plane`` does, is a global problem of its own. The
reconstruction settles the sign instead: the umbrella filter's mesh is consistently oriented,
each closed component outward, so every sample that is a mesh vertex takes the mesh's normal
there. The filter orients open components one by one, so the smaller open ones are turned to
agree with their neighbours. The mesh's normal (the angle-weighted average of the faces around
the vertex) is also the more accurate direction: it measured closer to the true normals than
the pole vectors on the built-in shapes, and unlike the pole vector of a convex-hull sample
(the mean of its hull facets' normals) it stays right at the border of an open scan. Samples
that are not vertices of any face keep their pole vector, turned to agree with the normal of
the nearest mesh vertex (duplicates and hull samples take that normal as it is).
"""

from __future__ import annotations

import logging
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from ._stages import StageTimer
from ._validation import as_points, check_choice
from .errors import DegenerateInputError

__all__ = ["normals", "vertex_normals"]

logger = logging.getLogger(__name__)

#: Reconstruction methods whose vertices are the input samples.
NORMAL_METHODS = ("crust", "cocone")


def normals(
    points: ArrayLike,
    method: Literal["crust", "cocone"] = "cocone",
    *,
    backend: Literal["auto", "cgal", "scipy"] = "auto",
) -> np.ndarray:
    """Return outward unit normals of surface samples, consistently oriented.

    Parameters
    ----------
    points : (N, 3) array_like of float, or a point cloud
        Samples of a surface (closed or an open scan); Open3D, trimesh, PyVista, laspy and
        pandas point clouds are accepted as by `reconstruct`. Normals the object may hold are
        not read.
    method : {"crust", "cocone"}
        The reconstruction that orients the normals (`reconstruct` with its umbrella filter).
        The cocone takes about half the crust's time, and its normals measured as outward and
        within a fraction of a degree as the crust's on the built-in shapes; the crust is the
        stronger reconstruction at sharp creases. Default: "cocone".
    backend : {"auto", "cgal", "scipy"}
        Delaunay backend, as for `reconstruct`. Default: "auto".

    Returns
    -------
    (N, 3) ndarray of float64
        One unit normal per input row. On a closed surface they point out of the solid. On an
        open scan they agree with each other: the largest piece of the mesh points to the side
        from which a ray from +x first meets it (the umbrella filter's rule, the outside for a
        cap of a closed surface), and every other open piece is turned to agree with the
        nearest vertices of the largest and of the closed pieces.

    Raises
    ------
    DegenerateInputError
        As `reconstruct`: fewer than 4 distinct points, all coplanar, or no faces result.
    ValueError
        If `method` is not one of the above; as `reconstruct` for invalid points.

    See Also
    --------
    reconstruct, vertex_normals

    Notes
    -----
    The cost is that of `reconstruct` plus O(N log N) for the samples left out of the mesh.
    Where the samples are too sparse or noisy for the reconstruction, pieces of the mesh can be
    missing or separate; a sample keeps the orientation of the piece nearest to it.

    Examples
    --------
    >>> import numpy as np
    >>> from crustmesh import datasets
    >>> sample = datasets.sphere(2000)
    >>> n = normals(sample.points)
    >>> bool((np.einsum("ij,ij->i", n, sample.normals) > 0).all())
    True
    """
    from .methods import reconstruct

    pts = as_points(points)
    check_choice(method, "method", NORMAL_METHODS)
    mesh = reconstruct(pts, method, backend=backend)
    with StageTimer().stage("normals"):
        return _orient(pts, mesh)


def _orient(pts: np.ndarray, mesh) -> np.ndarray:
    """Return the mesh's vertex normals, and turned pole vectors where a sample has none."""
    from scipy.spatial import cKDTree

    out = vertex_normals(mesh.vertices, mesh.faces)
    in_mesh = np.isfinite(out[:, 0])
    missing = np.flatnonzero(~in_mesh)
    if len(missing):
        if not in_mesh.any():  # pragma: no cover - reconstruct refuses a mesh without faces
            raise DegenerateInputError("no sample is a vertex of the reconstructed mesh")
        used = np.flatnonzero(in_mesh)
        distance, nearest = cKDTree(pts[used]).query(pts[missing], workers=-1)
        reference = out[used[nearest]]
        pole = mesh.vertex_data["pole_vector"][missing]
        on_hull = mesh.vertex_data["on_hull"][missing].astype(bool)
        own = np.isfinite(pole).all(axis=1) & (distance > 0) & ~on_hull
        sign = np.where(np.einsum("ij,ij->i", pole, reference) < 0, -1.0, 1.0)
        out[missing] = np.where(own[:, None], pole * sign[:, None], reference)
        logger.info("normals: %d of %d samples are in no face; oriented by their nearest "
                    "mesh vertex", len(missing), len(pts))
    return out


def vertex_normals(vertices: ArrayLike, faces: ArrayLike) -> np.ndarray:
    """Return angle-weighted unit vertex normals of a triangle mesh.

    Parameters
    ----------
    vertices : (N, 3) array_like of float
        Vertex coordinates.
    faces : (K, 3) array_like of int
        Triangles, counter-clockwise seen from the side the normals should point to.

    Returns
    -------
    (N, 3) ndarray of float64
        Per vertex, the sum of the unit normals of its faces, each weighted by the face's angle
        at the vertex, normalised; NaN rows for vertices in no face (or only in zero-area
        faces).

    References
    ----------
    G. Thürmer, C. A. Wüthrich, "Computing vertex normals from polygonal facets", Journal of
    Graphics Tools 3 (1998).

    Examples
    --------
    The corner of a unit tetrahedron at the origin gets the diagonal:

    >>> tetrahedron = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    >>> n = vertex_normals(tetrahedron, [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    >>> np.round(n[0], 3).tolist()
    [-0.577, -0.577, -0.577]
    """
    from ._validation import as_faces

    verts = as_points(vertices, "vertices", min_rows=0)
    tri = as_faces(faces, len(verts))
    corners = verts[tri]  # (K, 3, 3)
    face_normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    length = np.linalg.norm(face_normal, axis=1, keepdims=True)
    face_normal = np.divide(face_normal, length, out=np.zeros_like(face_normal),
                            where=length > 0)
    total = np.zeros_like(verts)
    for k in range(3):
        a = corners[:, (k + 1) % 3] - corners[:, k]
        b = corners[:, (k + 2) % 3] - corners[:, k]
        angle = np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.einsum("ij,ij->i", a, b))
        weighted = face_normal * angle[:, None]
        for axis in range(3):
            total[:, axis] += np.bincount(tri[:, k], weighted[:, axis], minlength=len(verts))
    norm = np.linalg.norm(total, axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(norm > 0, total / norm, np.nan)
