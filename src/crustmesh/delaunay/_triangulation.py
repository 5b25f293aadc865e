"""The `Triangulation` record shared by every Delaunay backend."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np


@dataclass(frozen=True, eq=False)
class Triangulation:
    """A 3D Delaunay triangulation of an input point array.

    Attributes
    ----------
    points : (N, 3) ndarray of float64
        The input points (all rows, duplicates included).
    tetrahedra : (M, 4) ndarray of int64
        Finite tetrahedra as rows of `points`, positively oriented (det[b-a, c-a, d-a] > 0).
    neighbours : (M, 4) ndarray of int64
        ``neighbours[t, k]`` is the tetrahedron across the face opposite vertex k, -1 on the hull.
    vertex_map : (N,) ndarray of int64
        Row that stands for each input row: itself, or the first copy of an exact duplicate.
    backend : str
        Backend that computed it ("cgal" or "scipy").
    """

    points: np.ndarray
    tetrahedra: np.ndarray
    neighbours: np.ndarray
    vertex_map: np.ndarray
    backend: str

    @property
    def n_duplicates(self) -> int:
        """Input rows merged into an earlier exact copy."""
        return int(np.count_nonzero(self.vertex_map != np.arange(len(self.vertex_map))))

    @cached_property
    def hull_facets(self) -> np.ndarray:
        """(H, 3) int64 convex-hull triangles, counter-clockwise seen from outside."""
        tet, face = np.nonzero(self.neighbours < 0)
        facets = _opposite_faces(self.tetrahedra[tet], face)
        return facets

    @cached_property
    def on_hull(self) -> np.ndarray:
        """(N,) bool: the row is a vertex of the convex hull."""
        flags = np.zeros(len(self.points), dtype=bool)
        flags[self.hull_facets.ravel()] = True
        return flags


# Face opposite vertex k of a positively oriented tetrahedron, ordered so its normal points away
# from vertex k (outward).
_OUTWARD_FACES = np.array([[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]], dtype=np.int64)


def _opposite_faces(tetrahedra: np.ndarray, face: np.ndarray) -> np.ndarray:
    """(K, 3) outward faces opposite local vertex `face` (K,) of `tetrahedra` (K, 4)."""
    return np.take_along_axis(tetrahedra, _OUTWARD_FACES[face], axis=1)
