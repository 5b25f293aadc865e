"""The `Triangulation` record shared by every Delaunay backend."""

from __future__ import annotations

from functools import cached_property

import numpy as np


class Triangulation:
    """A 3D Delaunay triangulation of an input point array.

    With the CGAL backend the triangulation itself stays in native memory (`native`) and the
    NumPy arrays below are made only when first read; the crust, cocone and power-crust
    pipelines never read them.

    Attributes
    ----------
    points : (N, 3) ndarray of float64
        The input points (all rows, duplicates included).
    vertex_map : (N,) ndarray of int64
        Row that stands for each input row: itself, or the first copy of an exact duplicate.
    backend : str
        Backend that computed it ("cgal" or "scipy").
    native : object or None
        The native ``SampleTriangulation`` (CGAL backend), None for SciPy.
    """

    def __init__(
        self,
        points: np.ndarray,
        vertex_map: np.ndarray,
        backend: str,
        *,
        native=None,
        tetrahedra: np.ndarray | None = None,
        neighbours: np.ndarray | None = None,
    ) -> None:
        self.points = points
        self.vertex_map = vertex_map
        self.backend = backend
        self.native = native
        if tetrahedra is not None:
            self.tetrahedra = tetrahedra
        if neighbours is not None:
            self.neighbours = neighbours

    def __repr__(self) -> str:
        return (f"Triangulation(backend={self.backend!r}, n_points={len(self.points)}, "
                f"n_duplicates={self.n_duplicates}, n_tetrahedra={self.n_tetrahedra})")

    @cached_property
    def tetrahedra(self) -> np.ndarray:
        """(M, 4) int64 finite tetrahedra as rows of `points`, positively oriented."""
        return np.asarray(self._native_handle().tetrahedra())

    @cached_property
    def neighbours(self) -> np.ndarray:
        """(M, 4) int64: the tetrahedron across the face opposite vertex k, -1 on the hull."""
        return np.asarray(self._native_handle().neighbours())

    @property
    def n_tetrahedra(self) -> int:
        """Number of finite tetrahedra."""
        if "tetrahedra" in self.__dict__ or self.native is None:
            return len(self.tetrahedra)
        return int(self.native.n_cells)

    @property
    def n_duplicates(self) -> int:
        """Input rows merged into an earlier exact copy."""
        return int(np.count_nonzero(self.vertex_map != np.arange(len(self.vertex_map))))

    @cached_property
    def hull_facets(self) -> np.ndarray:
        """(H, 3) int64 convex-hull triangles, counter-clockwise seen from outside."""
        tet, face = np.nonzero(self.neighbours < 0)
        return opposite_faces(self.tetrahedra[tet], face)

    @cached_property
    def on_hull(self) -> np.ndarray:
        """(N,) bool: the row is a vertex of the convex hull."""
        flags = np.zeros(len(self.points), dtype=bool)
        flags[self.hull_facets.ravel()] = True
        return flags

    def release(self) -> None:
        """Free the native triangulation; arrays already made stay readable."""
        if self.native is not None and not self.native.released:
            self.native.release()

    def _native_handle(self):
        if self.native is None or self.native.released:
            raise RuntimeError("the native triangulation was released; read the arrays first")
        return self.native


# Face opposite vertex k of a positively oriented tetrahedron, ordered so its normal points away
# from vertex k (outward).
_OUTWARD_FACES = np.array([[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]], dtype=np.int64)


def opposite_faces(tetrahedra: np.ndarray, face: np.ndarray) -> np.ndarray:
    """Faces of tetrahedra opposite one of their vertices, oriented outward.

    Parameters
    ----------
    tetrahedra : (K, 4) ndarray of int64
        Positively oriented tetrahedra.
    face : (K,) ndarray of int64
        Local vertex (0-3) whose opposite face to take.

    Returns
    -------
    (K, 3) ndarray of int64
        The faces, counter-clockwise seen from outside the tetrahedron.
    """
    return np.take_along_axis(tetrahedra, _OUTWARD_FACES[face], axis=1)
