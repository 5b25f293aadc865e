"""Poles: for each sample, the farthest Voronoi vertex on each side of the surface."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ..delaunay import Triangulation
from ._voronoi import circumcentres, voronoi_incidences


@dataclass(frozen=True, eq=False)
class Poles:
    """The poles of every sample.

    Attributes
    ----------
    positive_index, negative_index : (N,) ndarray of int64
        Tetrahedron (row of ``Triangulation.tetrahedra``) whose circumcentre is the sample's
        first pole p+ / second pole p-; -1 when that pole is at infinity (p+ of a hull sample)
        or absent.
    positive, negative : (N, 3) ndarray of float64
        Positions of p+ / p-; NaN rows where the pole is at infinity or absent.
    vectors : (N, 3) ndarray of float64
        Unit pole vector n+ (toward p+; the average outer hull normal on the hull). It
        approximates the unoriented surface normal. NaN for merged duplicates.
    radii : (N, 2) ndarray of float64
        Polar radii ``|s p+|`` and ``|s p-|``; inf for a pole at infinity, NaN when absent.
    on_hull : (N,) ndarray of bool
        Samples on the convex hull (their Voronoi cell is unbounded).
    voronoi_vertices : (M, 3) ndarray of float64 or None
        Circumcentre of each tetrahedron (NaN for flat ones) when the poles were computed in
        NumPy; None from the native kernel, which never stores them.
    """

    positive_index: np.ndarray
    negative_index: np.ndarray
    positive: np.ndarray
    negative: np.ndarray
    vectors: np.ndarray
    radii: np.ndarray
    on_hull: np.ndarray
    voronoi_vertices: np.ndarray | None = None

    def finite_pole_indices(self) -> np.ndarray:
        """Distinct tetrahedra whose circumcentres are finite poles, (P,) int64 sorted."""
        both = np.concatenate([self.positive_index, self.negative_index])
        return np.unique(both[both >= 0])

    def pole_table(self, pole_indices: np.ndarray) -> PoleTable:
        """Centres, radii, feature sizes and a claiming sample of the poles `pole_indices`.

        Parameters
        ----------
        pole_indices : (P,) ndarray of int64
            Sorted distinct tetrahedra whose circumcentres are poles of some sample.

        Returns
        -------
        PoleTable
        """
        centres = np.full((len(pole_indices), 3), np.nan)
        radii = np.full(len(pole_indices), np.nan)
        sizes = np.full(len(pole_indices), np.inf)
        anchors = np.full(len(pole_indices), -1, dtype=np.int64)
        per_sample = np.fmin(self.radii[:, 0], self.radii[:, 1])
        per_sample = np.where(np.isfinite(per_sample), per_sample, np.inf)
        for k, (index, position) in enumerate(
            ((self.positive_index, self.positive), (self.negative_index, self.negative))
        ):
            claimed = np.flatnonzero(index >= 0)
            where = np.searchsorted(pole_indices, index[claimed])
            where = np.minimum(where, max(len(pole_indices) - 1, 0))
            hit = pole_indices[where] == index[claimed] if len(pole_indices) else where < 0
            rows, slots = claimed[hit], where[hit]
            centres[slots] = position[rows]
            radii[slots] = self.radii[rows, k]
            anchors[slots] = rows
            np.minimum.at(sizes, slots, per_sample[rows])
        return PoleTable(centres, radii, sizes, anchors)


class PoleTable(NamedTuple):
    """Per pole: centre (P, 3), radius (P,), feature size (P,) and a claiming sample (P,).

    The feature size is the smallest finite polar radius of the samples claiming the pole (inf
    if none); the claiming sample (int64) is a vertex of the pole's Delaunay tetrahedron.
    """

    centres: np.ndarray
    radii: np.ndarray
    feature_sizes: np.ndarray
    anchors: np.ndarray


def compute_poles(triangulation: Triangulation, *, second: bool = True) -> Poles:
    """Compute the poles p+ and p- of every sample of a Delaunay triangulation.

    p+ is the Voronoi vertex of the sample's cell farthest from it; p- is the farthest one
    with a non-positive projection on the pole vector n+ = p+ - s. A sample on the convex hull has
    an unbounded cell: p+ lies at infinity and n+ is the average outer normal of the hull
    triangles around it (Amenta, Bern & Kamvysselis 1998).

    Parameters
    ----------
    triangulation : Triangulation
        Delaunay triangulation of the samples.
    second : bool
        Find p- too. False finds only p+ and the pole vectors (what the cocone reads); then
        `negative_index` is -1 and the second polar radius NaN everywhere. Default: True.

    Returns
    -------
    Poles

    Notes
    -----
    With the CGAL backend one native pass over the cells finds p+ and a second p-: O(M) time
    and O(N) memory beyond the triangulation. Otherwise (SciPy) it is vectorised over the 4M
    (sample, tetrahedron) incidences, in chunks of about a million tetrahedra: O(M) memory for
    the circumcentres. Equally far candidates may be decided differently by the two paths.

    References
    ----------
    N. Amenta, M. Bern, M. Kamvysselis, "A new Voronoi-based surface reconstruction
    algorithm", SIGGRAPH 1998.
    """
    if triangulation.native is not None:
        return _native_poles(triangulation, second)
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
    if second:
        for sample, tet, offset, dist2 in voronoi_incidences(pts, tets, centres):
            side = np.einsum("ij,ij->i", offset, vectors[sample])
            negative.update(sample, tet, dist2, side <= 0)
    negative_index = negative.tet

    radii = np.full((n, 2), np.nan)
    radii[on_hull, 0] = np.inf
    for k, index in enumerate((positive_index, negative_index)):
        ok = index >= 0
        radii[ok, k] = np.linalg.norm(centres[index[ok]] - pts[ok], axis=1)
    return Poles(positive_index, negative_index, _positions(centres, positive_index),
                 _positions(centres, negative_index), vectors, radii, on_hull, centres)


def _native_poles(triangulation: Triangulation, second: bool) -> Poles:
    out = triangulation.native.poles(second=second)
    return Poles(
        np.asarray(out["positive_index"]), np.asarray(out["negative_index"]),
        np.asarray(out["positive"]), np.asarray(out["negative"]), np.asarray(out["vectors"]),
        np.asarray(out["radii"]), np.asarray(out["on_hull"]).astype(bool),
    )


def _positions(centres: np.ndarray, index: np.ndarray) -> np.ndarray:
    out = np.full((len(index), 3), np.nan)
    ok = index >= 0
    out[ok] = centres[index[ok]]
    return out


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
