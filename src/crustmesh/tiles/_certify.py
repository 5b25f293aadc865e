"""Certificates: which parts of a tile's Delaunay triangulation are the whole cloud's.

A tile holds every point of the cloud inside its region, a box B, and knows that no point lies
outside the cloud's bounding box G. A tetrahedron of the tile's triangulation is then one of the
whole cloud's when its circumscribed ball meets G only inside B (no point it lacks can be in
the ball), or when a query over the other tiles' points finds the ball empty; a convex-hull
facet of the tile is one of the whole cloud's when it is a triangle of the cloud's convex hull
(computed once for the whole cloud; coplanar hull faces triangulated differently fail, which
only costs a larger halo). A sample's Voronoi cell, its poles and its pole vector are exact
once every tetrahedron and hull facet around it (its *star*) is certified.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..poles import circumcentres

__all__ = ["Certificate", "certify_stars"]

#: Relative and absolute slack on circumradii, in working
#: coordinates (extent in [0.5, 1)): rounding may only make a test fail, never pass.
SLACK_REL, SLACK_ABS = 1e-9, 1e-12


@dataclass(frozen=True)
class Certificate:
    """Which required stars of a tile are certified, and what fails in the others.

    Attributes
    ----------
    failed : (n,) ndarray of bool
        Required points whose star is not certified.
    balls : (b,) ndarray of int64
        Tetrahedra in failing stars whose ball reaches beyond what the tile knows (candidates
        for an emptiness query), with finite circumcentres.
    centres : (b, 3) ndarray of float64
        Their circumcentres.
    radii : (b,) ndarray of float64
        Their circumradii.
    facets : (k,) ndarray of int64
        Hull facets (rows of the `hull_facets` given) in failing stars that are not the cloud's.
    flat : bool
        A failing star has a tetrahedron without a circumcentre (exactly flat).
    """

    failed: np.ndarray
    balls: np.ndarray
    centres: np.ndarray
    radii: np.ndarray
    facets: np.ndarray
    flat: bool

    @property
    def ok(self) -> bool:
        """True when every required star is certified."""
        return not self.failed.any()


def certify_stars(
    points: np.ndarray,
    tetrahedra: np.ndarray,
    hull_facets: np.ndarray,
    required: np.ndarray,
    region: tuple[np.ndarray, np.ndarray],
    bounds: tuple[np.ndarray, np.ndarray],
    cloud_hull: np.ndarray,
    rows: np.ndarray,
    empty: np.ndarray | None = None,
) -> Certificate:
    """Certify the stars of the `required` points of a tile's Delaunay triangulation.

    Parameters
    ----------
    points : (n, 3) ndarray of float64
        The tile's points, working coordinates.
    tetrahedra : (m, 4) ndarray of int64
        Their finite Delaunay tetrahedra.
    hull_facets : (h, 3) ndarray of int64
        Their convex-hull facets, counter-clockwise seen from outside.
    required : (n,) ndarray of bool
        Points whose star must be certified.
    region : tuple of two (3,) ndarray
        Lower and upper corner of B: the tile holds every point of the cloud inside it.
    bounds : tuple of two (3,) ndarray
        Lower and upper corner of G, the cloud's bounding box.
    cloud_hull : (F, 3) ndarray of int64
        The triangles of the cloud's convex hull as rows of the whole cloud, each row sorted.
    rows : (n,) ndarray of int64
        Row of each local point in the whole cloud.
    empty : (m,) ndarray of bool, optional
        Tetrahedra whose balls a query found empty of the cloud's points. Default: none.

    Returns
    -------
    Certificate
    """
    lo, hi = (np.asarray(c, dtype=np.float64) for c in region)
    g_lo, g_hi = (np.asarray(c, dtype=np.float64) for c in bounds)
    centres = circumcentres(points, tetrahedra)
    radii = np.linalg.norm(centres - points[tetrahedra[:, 0]], axis=1)
    finite = np.isfinite(radii)
    reach = np.where(finite, radii * (1 + SLACK_REL) + SLACK_ABS, np.inf)
    ball_ok = finite & ~_meets_outside(centres, reach, lo, hi, g_lo, g_hi)
    if empty is not None:
        ball_ok |= empty & finite
    bad = np.zeros(len(points), dtype=bool)
    bad[tetrahedra[~ball_ok].ravel()] = True
    watched = required[hull_facets].any(axis=1)
    facet_ok = np.ones(len(hull_facets), dtype=bool)
    facet_ok[watched] = _on_cloud_hull(rows[hull_facets[watched]], cloud_hull)
    bad[hull_facets[~facet_ok].ravel()] = True
    failed = required & bad
    failing = ~ball_ok & failed[tetrahedra].any(axis=1)
    balls = np.flatnonzero(failing & finite)
    facets = np.flatnonzero(~facet_ok & failed[hull_facets].any(axis=1))
    return Certificate(failed, balls, centres[balls], radii[balls], facets,
                       bool((failing & ~finite).any()))


def _meets_outside(centres: np.ndarray, reach: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                   g_lo: np.ndarray, g_hi: np.ndarray) -> np.ndarray:
    """(m,) bool: the ball meets G outside B: one of the closed slabs that make up G minus B."""
    meets = np.zeros(len(centres), dtype=bool)
    for axis in range(3):
        for upper_side in (False, True):
            s_lo, s_hi = g_lo.copy(), g_hi.copy()
            if upper_side:
                if hi[axis] >= g_hi[axis]:
                    continue
                s_lo[axis] = hi[axis]
            else:
                if lo[axis] <= g_lo[axis]:
                    continue
                s_hi[axis] = lo[axis]
            gap = np.maximum(np.maximum(s_lo - centres, centres - s_hi), 0.0)
            meets |= np.einsum("ij,ij->i", gap, gap) < reach * reach
    return meets


def _on_cloud_hull(facets: np.ndarray, cloud_hull: np.ndarray) -> np.ndarray:
    """(k,) bool: the triangles (k, 3) of cloud rows are triangles of the cloud's hull (F, 3)."""
    key = np.dtype([("a", np.int64), ("b", np.int64), ("c", np.int64)])
    known = np.sort(np.ascontiguousarray(cloud_hull, dtype=np.int64).view(key).ravel())
    asked = np.ascontiguousarray(np.sort(facets, axis=1), dtype=np.int64).view(key).ravel()
    slot = np.minimum(np.searchsorted(known, asked), max(len(known) - 1, 0))
    return known[slot] == asked if len(known) else np.zeros(len(asked), dtype=bool)
