"""The Cocone's candidates: Delaunay triangles whose dual Voronoi edge meets three cocones."""

from __future__ import annotations

import math

import numpy as np

from .._rows import lexsorted_rows
from ..delaunay import Triangulation, opposite_faces
from ..poles import Poles, circumcentres

#: The cocone's half-angle around the tangent plane, the paper's pi/8 (22.5 degrees).
COCONE_ANGLE_DEG = 22.5


def cocone_triangles(
    triangulation: Triangulation, poles: Poles, angle_deg: float = COCONE_ANGLE_DEG
) -> np.ndarray:
    """Delaunay triangles whose dual Voronoi edge meets the cocones of all three vertices.

    The cocone of a sample s is the part of its Voronoi cell within `angle_deg` of the plane
    through s perpendicular to its pole vector. Its complement is two convex cones with apex s,
    so a Voronoi edge misses the cocone exactly when both its ends lie in the same cone; the
    dual edge of a hull triangle is a ray along the triangle's outer normal.

    Parameters
    ----------
    triangulation : Triangulation
        Delaunay triangulation of the samples.
    poles : Poles
        Its poles (only the pole vectors are read).
    angle_deg : float
        Half-angle of the cocones, degrees in (0, 90). Default: 22.5 (pi/8).

    Returns
    -------
    (K, 3) ndarray of int64
        Candidate triangles as rows of the input points, vertices ascending, rows in
        lexicographic order.

    Notes
    -----
    One pass over the Delaunay facets, O(M), native with the CGAL backend (the circumcentres
    are recomputed on the fly, never stored), vectorised NumPy with SciPy. A cell without a
    circumcentre (exactly flat) counts as inside every cocone.

    References
    ----------
    N. Amenta, S. Choi, T. K. Dey, N. Leekha, "A simple algorithm for homeomorphic surface
    reconstruction", Proc. 16th ACM Symposium on Computational Geometry, 2000.
    """
    if not 0 < angle_deg < 90:
        raise ValueError(f"angle_deg must lie in (0, 90); got {angle_deg!r}")
    theta = math.radians(angle_deg)
    if triangulation.native is not None and poles.voronoi_vertices is None:
        faces = np.asarray(triangulation.native.cocone_candidates(theta))
    else:
        faces = _numpy_cocone(triangulation, poles, theta)
    return lexsorted_rows(np.sort(faces, axis=1))


def _numpy_cocone(triangulation: Triangulation, poles: Poles, theta: float) -> np.ndarray:
    pts, tets, nbrs = triangulation.points, triangulation.tetrahedra, triangulation.neighbours
    centres = poles.voronoi_vertices
    if centres is None:
        centres = circumcentres(pts, tets)
    tet, k = np.nonzero((nbrs < 0) | (nbrs > np.arange(len(tets))[:, None]))
    facets = opposite_faces(tets[tet], k)  # outward seen from tet
    other = nbrs[tet, k]
    here = centres[tet]
    a, b, c = (pts[facets[:, j]] for j in range(3))
    outward = np.cross(b - a, c - a)
    hull = other < 0
    there = np.where(hull[:, None], np.nan, centres[np.maximum(other, 0)])
    known = np.isfinite(here).all(axis=1) & (hull | np.isfinite(there).all(axis=1))
    sin_theta = math.sin(theta)
    keep = np.ones(len(facets), dtype=bool)
    for j in range(3):
        s = pts[facets[:, j]]
        v = poles.vectors[facets[:, j]]
        side_here = _cone_side(here - s, v, sin_theta)
        side_there = np.where(hull, _cone_side(outward, v, sin_theta),
                              _cone_side(there - s, v, sin_theta))
        keep &= ~((side_here != 0) & (side_here == side_there))
    return facets[keep | ~known]


def _cone_side(offset: np.ndarray, vectors: np.ndarray, sin_theta: float) -> np.ndarray:
    """(K,) +1 / -1 where `offset` lies in the cone around +v / -v, 0 in the cocone."""
    length = np.linalg.norm(offset, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos = np.einsum("ij,ij->i", offset, vectors) / length
    return np.where(cos > sin_theta, 1, np.where(cos < -sin_theta, -1, 0))
