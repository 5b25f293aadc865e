"""Certificates: which cocone decisions of a tile are the whole cloud's.

A tile holds every point of the cloud inside its region, a box B, and no point lies outside the
cloud's bounding box G; so a ball that lies in B' (B with the faces it shares with G pushed to
infinity) holds no point the tile lacks. Everything below follows from that one test, applied
to balls the tile can compute, never to a whole Voronoi cell:

- **Facets** (Tile & Merge). The balls through a Delaunay facet's three vertices centred on its
  dual Voronoi edge are empty of the tile's points; those of them inside B' are empty of the
  cloud's, so the part K of the edge where the ball lies in B' belongs to the whole cloud's
  edge, which lies inside the tile's (fewer points, longer edges).
- **Pole directions.** The cocone reads a pole vector only as a line. A sample's p+ is the
  farthest point of its whole Voronoi cell V, which lies inside the tile's cell V_t; any point of
  V_t whose ball lies in B' is in V, so the farthest such point the tile finds (along its own
  pole vector, or a certified Voronoi vertex) gives R <= |s p+|. Then s + R (p+ - s) / |p+ - s|
  lies in V_t (convexity), within R of s along the tile's pole line; if V_t within that slab
  stays within a distance l of the line, the whole run's pole line is within asin(l / R) of the
  tile's. Samples on the cloud's convex hull take the whole hull's normal instead (exact), and
  a bounded cell whose Voronoi vertices are all certified is exact.
- **The cocone's decision** for a facet and one of its vertices, with that vertex's pole line
  known within delta: the facet is out when the tile's edge misses the cocone widened by delta
  (the whole edge is inside it); it is in when K reaches the cocone narrowed by delta at all
  three vertices. Anything else is *uncertain*.
- **Completeness.** A whole-run candidate the tile lacks has a vertex s outside the region, and
  its dual edge meets the cocone of its lowest vertex s at a point of V_t(s) whose ball leaves
  B'. The points of V_t(s) in the widened cocone lie in the convex hull of the cell's edges'
  pieces in it (the complement of two convex cones has no other extreme points), and the centres
  whose balls lie in B' form a convex set; so checking those pieces against K on every edge of
  V_t(s) proves that no candidate of s is missing.

The balls, reaches and pole bounds are vectorised NumPy, O(M) for M tetrahedra; the two walks
over the facets (the cells' spread about their pole lines, then the decisions and the cores'
edges) are the native module's (`crustmesh._native.certificate_pole_spread`,
`certificate_decisions`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..delaunay import opposite_faces, require_native
from ..poles import circumcentres

__all__ = ["CoconeCertificate", "certify_cocone", "known_box"]

#: Box shrink in working coordinates (extent in [0.5, 1)): rounding may only make a test fail.
SLACK = 1e-9
#: Angle slack on every pole line, radians: a decision within it of a cone's edge is uncertain.
ANGLE_SLACK = 1e-7


@dataclass(frozen=True)
class CoconeCertificate:
    """What a tile can and cannot decide as the whole cloud would.

    Attributes
    ----------
    uncertain_faces : (k, 3) ndarray of int64
        Owned Delaunay facets (local indices, ascending in each row) whose cocone decision is
        not certified.
    incomplete : (n,) ndarray of bool
        Core samples whose cocone might meet a whole-run facet the tile does not have.
    delta : (n,) ndarray of float64
        Bound on the angle between each sample's pole line and the whole run's, radians
        (pi / 2 where nothing is known, and off the facets decided with a `focus`).
    n_flat : int
        Owned facets next to a tetrahedron without a circumcentre (exactly flat), taken as the
        tile decides them.
    candidates, rejected : (a, 3), (r, 3) ndarray of int64
        Owned facets (local indices) certified to be / not to be the whole run's candidates.
    """

    uncertain_faces: np.ndarray
    incomplete: np.ndarray
    delta: np.ndarray
    n_flat: int
    candidates: np.ndarray
    rejected: np.ndarray

    @property
    def ok(self) -> bool:
        """True when every owned decision is certified and no core candidate can be missing."""
        return not len(self.uncertain_faces) and not self.incomplete.any()

    @property
    def failing(self) -> np.ndarray:
        """(f,) int64 local samples to grow the region around: uncertain facets' and cores'."""
        return np.union1d(np.unique(self.uncertain_faces), np.flatnonzero(self.incomplete))


def known_box(region: tuple[np.ndarray, np.ndarray],
              bounds: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Return B': the region with the faces it shares with the cloud's box G at infinity.

    Parameters
    ----------
    region, bounds : tuple of two (3,) ndarray
        Lower and upper corners of the region B the tile holds all points of, and of G.

    Returns
    -------
    tuple of two (3,) ndarray
        Lower and upper corners (infinite where B reaches G), shrunk by `SLACK`.
    """
    lo, hi = (np.asarray(c, dtype=np.float64) for c in region)
    g_lo, g_hi = (np.asarray(c, dtype=np.float64) for c in bounds)
    return (np.where(lo <= g_lo, -np.inf, lo + SLACK), np.where(hi >= g_hi, np.inf, hi - SLACK))


def certify_cocone(
    points: np.ndarray,
    tetrahedra: np.ndarray,
    neighbours: np.ndarray,
    vectors: np.ndarray,
    positive: np.ndarray,
    core: np.ndarray,
    box: tuple[np.ndarray, np.ndarray],
    hull_vectors: np.ndarray,
    angle_deg: float,
    extra: tuple[np.ndarray, np.ndarray] | None = None,
    focus: np.ndarray | None = None,
) -> CoconeCertificate:
    """Certify a tile's cocone decisions on the facets it owns, and its cores' completeness.

    Parameters
    ----------
    points : (n, 3) ndarray of float64
        The tile's points, working coordinates, in input-row order.
    tetrahedra, neighbours : (m, 4) ndarray of int64
        Their finite Delaunay tetrahedra and the neighbour across each face (-1 on the hull).
    vectors : (n, 3) ndarray of float64
        The tile's unit pole vectors (NaN for merged duplicates).
    positive : (n, 3) ndarray of float64
        The tile's p+ (NaN on the tile's hull).
    core : (n,) ndarray of bool
        The tile's core; it owns a facet whose lowest vertex is in it.
    box : tuple of two (3,) ndarray or None
        B' (`known_box`): a ball inside it holds no point the tile lacks; None when the tile
        holds only the `extra` boxes.
    hull_vectors : (n, 3) ndarray of float64
        The whole run's pole vector of samples on the cloud's convex hull, NaN elsewhere.
    angle_deg : float
        The cocone's half-angle, degrees.
    extra : tuple of two (n, 3) ndarray, optional
        A second known box per sample (corners as from `known_box`, NaN rows for none): a
        region around it whose points the tile holds too. Any ball inside any known box is
        certified; a facet's edge is known where it is for the box of B' or of its vertices.
    focus : (n,) ndarray of bool, optional
        Decide only the facets with a vertex here, and check only these core samples (what an
        earlier round left uncertain); the pole bounds still use the whole cells of all their
        vertices. Default: every owned facet and every core sample.

    Returns
    -------
    CoconeCertificate
    """
    if box is None:  # no box the tile holds every point of: an empty one
        box = (np.full(3, np.nan), np.full(3, np.nan))
    lo, hi = (np.ascontiguousarray(c, dtype=np.float64) for c in box)
    points = np.ascontiguousarray(points, dtype=np.float64)
    tetrahedra, neighbours = (np.ascontiguousarray(a, dtype=np.int64)
                              for a in (tetrahedra, neighbours))
    n = len(points)
    theta = math.radians(angle_deg)
    if extra is None:
        extra = (np.full((n, 3), np.nan), np.full((n, 3), np.nan))
    has_extra = ~np.isnan(extra[0]).any(axis=1)
    tet, face = np.nonzero((neighbours < 0) | (neighbours > np.arange(len(tetrahedra))[:, None]))
    if focus is None:
        decide = tet_used = None
    else:  # decide the facets at `focus`; bound the poles of all their vertices (whole cells)
        decide = _facet_meets(focus, tetrahedra, tet, face)
        ring = np.zeros(n, dtype=bool)
        ring[opposite_faces(tetrahedra[tet[decide]], face[decide]).ravel()] = True
        near = _facet_meets(ring, tetrahedra, tet, face)
        tet, face, decide = tet[near], face[near], decide[near]
        tet_used = ring[tetrahedra].any(axis=1)
    # Only the tetrahedra with a circumcentre computed can be known (NaN fails every test).
    chosen = np.arange(len(tetrahedra)) if tet_used is None else np.flatnonzero(tet_used)
    centres = np.full((len(tetrahedra), 3), np.nan)
    centres[chosen] = circumcentres(points, tetrahedra[chosen])
    radii = np.full(len(tetrahedra), np.nan)
    radii[chosen] = np.linalg.norm(centres[chosen] - points[tetrahedra[chosen, 0]], axis=1)
    flat = np.zeros(len(tetrahedra), dtype=bool)
    flat[chosen] = ~np.isfinite(radii[chosen])
    known = np.zeros(len(tetrahedra), dtype=bool)
    known[chosen] = _ball_inside(centres[chosen], radii[chosen], lo, hi)
    for k in range(4):
        boxed = chosen[has_extra[tetrahedra[chosen, k]]]
        corner = tetrahedra[boxed, k]
        known[boxed] |= _ball_inside(centres[boxed], radii[boxed], extra[0][corner],
                                     extra[1][corner])
    known &= np.isfinite(radii)
    axis = np.nan_to_num(vectors)
    reach = np.maximum(_reach_along(points, axis, positive, np.broadcast_to(lo, points.shape),
                                    np.broadcast_to(hi, points.shape)),
                       _reach_along(points, axis, positive, *extra))
    for k in range(4):
        np.maximum.at(reach, tetrahedra[known, k], radii[known])
    # Pass 1: how far each cell strays from its pole line within `reach` of the sample.
    native = require_native("the tiles' cocone certificate")
    lateral, rays, bad = native.certificate_pole_spread(points, tetrahedra, neighbours, centres,
                                                        tet, face, axis, reach)
    rays, bad = rays.view(bool), bad.view(bool)
    exact = _exact_cells(n, tetrahedra, known, flat, neighbours)
    with np.errstate(divide="ignore", invalid="ignore"):
        delta = np.where(lateral < reach, np.arcsin(np.minimum(lateral / reach, 1.0)), np.pi / 2)
    delta[rays.all(axis=1) | bad] = np.pi / 2
    delta[exact] = 0.0
    on_cloud_hull = np.isfinite(hull_vectors).all(axis=1)
    delta[on_cloud_hull] = np.arccos(np.minimum(np.abs(_dot(axis, hull_vectors))[on_cloud_hull],
                                                1.0))
    delta += ANGLE_SLACK
    if focus is not None:
        delta[~ring] = np.pi / 2  # cells not looked at
    if decide is not None:
        tet, face = tet[decide], face[decide]
    check = core if focus is None else core & focus
    # Pass 2: each owned facet's decision, and each core sample's edges.
    wide = np.sin(np.minimum(theta + delta, np.pi / 2))
    narrow = np.sin(np.maximum(theta - delta, 0.0))
    incomplete, n_flat, uncertain, accepted, rejected = native.certificate_decisions(
        points, tetrahedra, neighbours, centres, tet, face, axis, wide, narrow, _bytes(core),
        _bytes(check), lo, hi, _bytes(has_extra), *(np.ascontiguousarray(e) for e in extra))
    return CoconeCertificate(uncertain, incomplete.view(bool), delta, int(n_flat), accepted,
                             rejected)


def _facet_meets(mask: np.ndarray, tetrahedra: np.ndarray, tet: np.ndarray,
                 face: np.ndarray) -> np.ndarray:
    """(f,) bool: the facets have a vertex in `mask` (n,) bool.

    A facet is tetrahedron ``tet`` without its vertex ``face`` (f,) int64 each; counted on
    the tetrahedra's vertices, without making the facets.
    """
    inside = mask[tetrahedra]
    return inside[tet].sum(axis=1) > inside[tet, face]


def _bytes(mask: np.ndarray) -> np.ndarray:
    """(n,) uint8 view of a bool mask, as the native passes read it."""
    return np.ascontiguousarray(mask, dtype=bool).view(np.uint8)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("ij,ij->i", a, b)


def _ball_inside(centres: np.ndarray, radii: np.ndarray, lo: np.ndarray,
                 hi: np.ndarray) -> np.ndarray:
    """(m,) bool: the balls (m, 3), (m,) lie inside the box [lo, hi] (possibly infinite)."""
    with np.errstate(invalid="ignore"):
        return ((centres - radii[:, None] >= lo) & (centres + radii[:, None] <= hi)).all(axis=1)


def _reach_along(points, axis, positive, lo, hi) -> np.ndarray:
    """(n,) how far each sample's pole line is known to lie in its whole Voronoi cell.

    The points s + t a of the tile's pole line up to its p+ (or all t on the tile's hull) lie in
    the tile's cell; those whose ball of radius t lies in the box [lo, hi] are in the whole
    cell, so |s p+| is at least that far. 0 where nothing is known.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        below = np.where(1 - axis > 0, (points - lo) / (1 - axis), np.inf)
        above = np.where(1 + axis > 0, (hi - points) / (1 + axis), np.inf)
        t_max = np.minimum(below.min(axis=1), above.min(axis=1))
    far = np.linalg.norm(positive - points, axis=1)
    far = np.where(np.isfinite(far), far, np.inf)
    along = np.where(np.abs(axis).sum(axis=1) > 0, np.minimum(t_max, far), 0.0)
    return np.nan_to_num(along, nan=0.0, posinf=0.0)


def _exact_cells(n, tetrahedra, known, flat, neighbours) -> np.ndarray:
    """(n,) bool: bounded tile cells whose Voronoi vertices are all certified (exact cells)."""
    exact = np.ones(n, dtype=bool)
    exact[tetrahedra[~known | flat].ravel()] = False
    tet, face = np.nonzero(neighbours < 0)
    exact[opposite_faces(tetrahedra[tet], face).ravel()] = False  # on the tile's hull
    used = np.zeros(n, dtype=bool)
    used[tetrahedra.ravel()] = True
    return exact & used
