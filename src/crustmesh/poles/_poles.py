"""Poles: for each sample, the farthest Voronoi vertex on each side of the surface."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..delaunay import Triangulation
from ._voronoi import circumcentres, voronoi_incidences


@dataclass(frozen=True, eq=False)
class Poles:
    """The poles of every sample.

    Attributes
    ----------
    voronoi_vertices : (M, 3) ndarray of float64
        Circumcentre of each Delaunay tetrahedron (NaN for flat ones).
    positive_index, negative_index : (N,) ndarray of int64
        Tetrahedron whose circumcentre is the sample's first pole p+ / second pole p-;
        -1 when that pole is at infinity (p+ of a hull sample) or absent.
    vectors : (N, 3) ndarray of float64
        Unit pole vector n+ (toward p+; the average outer hull normal on the hull). It
        approximates the unoriented surface normal. NaN for merged duplicates.
    radii : (N, 2) ndarray of float64
        Polar radii |s p+| and |s p-|; inf for a pole at infinity, NaN when absent.
    on_hull : (N,) ndarray of bool
        Samples on the convex hull (their Voronoi cell is unbounded).
    """

    voronoi_vertices: np.ndarray
    positive_index: np.ndarray
    negative_index: np.ndarray
    vectors: np.ndarray
    radii: np.ndarray
    on_hull: np.ndarray

    @property
    def positive(self) -> np.ndarray:
        """(N, 3) positions of p+; NaN rows where p+ is at infinity or absent."""
        return _positions(self.voronoi_vertices, self.positive_index)

    @property
    def negative(self) -> np.ndarray:
        """(N, 3) positions of p-; NaN rows where p- is absent."""
        return _positions(self.voronoi_vertices, self.negative_index)

    def finite_pole_indices(self) -> np.ndarray:
        """Distinct tetrahedra whose circumcentres are finite poles, (P,) int64 sorted."""
        both = np.concatenate([self.positive_index, self.negative_index])
        return np.unique(both[both >= 0])


def _positions(centres: np.ndarray, index: np.ndarray) -> np.ndarray:
    out = np.full((len(index), 3), np.nan)
    ok = index >= 0
    out[ok] = centres[index[ok]]
    return out


def compute_poles(triangulation: Triangulation) -> Poles:
    """Compute the poles p+ and p- of every sample of a Delaunay triangulation.

    p+ is the Voronoi vertex of the sample's cell farthest from it; p- is the farthest one
    with a negative projection on the pole vector n+ = p+ - s. A sample on the convex hull has
    an unbounded cell: p+ lies at infinity and n+ is the average outer normal of the hull
    triangles around it (Amenta, Bern & Kamvysselis 1998).

    Parameters
    ----------
    triangulation : Triangulation
        Delaunay triangulation of the samples.

    Returns
    -------
    Poles

    Notes
    -----
    Vectorised over the 4M (sample, tetrahedron) incidences, in chunks of about a million
    tetrahedra: O(M) time, O(M) memory for the circumcentres and O(N) for the rest.

    References
    ----------
    N. Amenta, M. Bern, M. Kamvysselis, "A new Voronoi-based surface reconstruction
    algorithm", SIGGRAPH 1998.
    """
    pts = triangulation.points
    tets = triangulation.tetrahedra
    n = len(pts)
    centres = circumcentres(pts, tets)
    on_hull = triangulation.on_hull

    vectors = np.full((n, 3), np.nan)
    vectors[on_hull] = _hull_normals(pts, triangulation.hull_facets)[on_hull]
    positive = _Farthest(n)
    for sample, tet, _, dist2 in voronoi_incidences(pts, tets, centres):
        positive.update(sample, tet, dist2, ~on_hull[sample])
    positive_index = positive.tet
    inner = positive_index >= 0
    vectors[inner] = centres[positive_index[inner]] - pts[inner]
    vectors /= np.linalg.norm(vectors, axis=1, keepdims=True)

    negative = _Farthest(n)
    for sample, tet, offset, dist2 in voronoi_incidences(pts, tets, centres):
        side = np.einsum("ij,ij->i", offset, vectors[sample])
        negative.update(sample, tet, dist2, side < 0)
    negative_index = negative.tet

    radii = np.full((n, 2), np.nan)
    radii[on_hull, 0] = np.inf
    for k, index in enumerate((positive_index, negative_index)):
        ok = index >= 0
        radii[ok, k] = np.linalg.norm(centres[index[ok]] - pts[ok], axis=1)
    return Poles(centres, positive_index, negative_index, vectors, radii, on_hull)


class _Farthest:
    """Running argmax per sample of dist2 over chunks of incidences."""

    def __init__(self, n: int) -> None:
        self.dist2 = np.full(n, -np.inf)
        self.tet = np.full(n, -1, dtype=np.int64)

    def update(
        self, sample: np.ndarray, tet: np.ndarray, dist2: np.ndarray, mask: np.ndarray
    ) -> None:
        s, t, d = sample[mask], tet[mask], dist2[mask]
        local = np.full_like(self.dist2, -np.inf)
        np.maximum.at(local, s, d)
        win = (d == local[s]) & (d > self.dist2[s])
        self.tet[s[win]] = t[win]
        np.maximum(self.dist2, local, out=self.dist2)


def _hull_normals(points: np.ndarray, facets: np.ndarray) -> np.ndarray:
    """(N, 3) sum of the unit outer normals of the hull facets around each point (0 elsewhere)."""
    a, b, c = (points[facets[:, k]] for k in range(3))
    normal = np.cross(b - a, c - a)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    total = np.zeros_like(points)
    for k in range(3):
        np.add.at(total, facets[:, k], normal)
    return total
