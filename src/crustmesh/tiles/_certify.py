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

Everything is vectorised NumPy over the facets in chunks, O(M) for M tetrahedra.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..delaunay import opposite_faces
from ..poles import circumcentres

__all__ = ["CoconeCertificate", "certify_cocone", "known_box"]

#: Box shrink in working coordinates (extent in [0.5, 1)): rounding may only make a test fail.
SLACK = 1e-9
#: Angle slack on every pole line, radians: a decision within it of a cone's edge is uncertain.
ANGLE_SLACK = 1e-7
_CHUNK = 200_000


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
    lo, hi = (np.asarray(c, dtype=np.float64) for c in box)
    n = len(points)
    theta = math.radians(angle_deg)
    if extra is None:
        extra = (np.full((n, 3), np.nan), np.full((n, 3), np.nan))
    has_extra = ~np.isnan(extra[0]).any(axis=1)
    tet, face = np.nonzero((neighbours < 0) | (neighbours > np.arange(len(tetrahedra))[:, None]))
    if focus is None:
        decide = tet_used = None
    else:  # decide the facets at `focus`; bound the poles of all their vertices (whole cells)
        facets = opposite_faces(tetrahedra[tet], face)
        decide = focus[facets].any(axis=1)
        ring = np.zeros(n, dtype=bool)
        ring[facets[decide].ravel()] = True
        near = ring[facets].any(axis=1)
        tet, face, decide = tet[near], face[near], decide[near]
        tet_used = np.zeros(len(tetrahedra), dtype=bool)
        tet_used[ring[tetrahedra].any(axis=1)] = True
        del facets
    centres = np.full((len(tetrahedra), 3), np.nan)
    chosen = slice(None) if tet_used is None else tet_used
    centres[chosen] = circumcentres(points, tetrahedra[chosen])
    radii = np.linalg.norm(centres - points[tetrahedra[:, 0]], axis=1)
    flat = ~np.isfinite(radii)
    if tet_used is not None:
        flat &= tet_used
    known = _ball_inside(centres, radii, lo, hi)
    touched = np.flatnonzero(has_extra[tetrahedra].any(axis=1))
    for k in range(4):
        corner = tetrahedra[touched, k]
        known[touched] |= _ball_inside(centres[touched], radii[touched], extra[0][corner],
                                       extra[1][corner])
    known &= np.isfinite(radii)
    axis = np.nan_to_num(vectors)
    reach = np.maximum(_reach_along(points, axis, positive, np.broadcast_to(lo, points.shape),
                                    np.broadcast_to(hi, points.shape)),
                       _reach_along(points, axis, positive, *extra))
    for k in range(4):
        np.maximum.at(reach, tetrahedra[known, k], radii[known])
    # Pass 1: how far each cell strays from its pole line within `reach` of the sample.
    lateral = np.zeros(n)
    rays = np.zeros((n, 2), dtype=bool)  # a ray of the cell leaves along +axis / -axis
    bad = np.zeros(n, dtype=bool)
    for facets, p, d, ray, _ in _facet_chunks(points, tetrahedra, neighbours, centres, tet, face):
        broken = ~(np.isfinite(p).all(axis=1) & np.isfinite(d).all(axis=1))
        dd = _dot(d, d)
        for j in range(3):
            v = facets[:, j]
            bad[v[broken]] = True
            w = p - points[v]
            a = axis[v]
            wa, da = _dot(w, a), _dot(d, a)
            r = reach[v]
            with np.errstate(divide="ignore", invalid="ignore"):
                l0, l1 = np.sort(np.stack([(-r - wa) / da, (r - wa) / da]), axis=0)
            level = da == 0
            l0 = np.where(level, np.where(np.abs(wa) <= r, -np.inf, np.inf), l0)
            l1 = np.where(level, np.where(np.abs(wa) <= r, np.inf, -np.inf), l1)
            l0 = np.maximum(l0, 0.0)
            l1 = np.minimum(l1, np.where(ray, np.inf, 1.0))
            hit = ~broken & (l0 <= l1)
            ends = np.stack([l0, np.where(np.isfinite(l1), l1, 0.0)])
            side = np.sqrt(np.maximum(_dot(w, w) + 2 * ends * _dot(w, d) + ends**2 * dd
                                      - (wa + ends * da)**2, 0.0)).max(axis=0)
            side = np.where(np.isfinite(l1), side, np.inf)
            np.maximum.at(lateral, v[hit], side[hit])
            rays[v[ray & ~broken & (da > 0)], 0] = True
            rays[v[ray & ~broken & (da <= 0)], 1] = True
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
    incomplete = np.zeros(n, dtype=bool)
    uncertain, accepted, rejected, n_flat = [], [], [], 0
    wide = np.sin(np.minimum(theta + delta, np.pi / 2))
    narrow = np.sin(np.maximum(theta - delta, 0.0))
    for facets, p, d, ray, _ in _facet_chunks(points, tetrahedra, neighbours, centres, tet, face):
        broken = ~(np.isfinite(p).all(axis=1) & np.isfinite(d).all(axis=1))
        owned = core[facets.min(axis=1)]
        n_flat += int((owned & broken).sum())
        # An edge misses the widened cocone exactly when both ends lie in one of its cones
        # (convex): then the whole run's edge, inside it, misses the cocone too.
        touch = np.zeros(facets.shape, dtype=bool)
        for j in range(3):
            v = facets[:, j]
            w = p - points[v]
            first = _cone_side(w, axis[v], wide[v])
            touch[:, j] = ~((first != 0) & (first == _cone_side(np.where(ray[:, None], d, w + d),
                                                                  axis[v], wide[v])))
        deciding = owned & ~broken & touch.all(axis=1)
        rejected.append(facets[owned & ~broken & ~touch.all(axis=1)])
        checking = ~broken[:, None] & touch & check[facets]
        rows = np.flatnonzero(deciding | checking.any(axis=1))
        if not len(rows):
            continue
        facets, p, d, deciding, checking = (x[rows] for x in (facets, p, d, deciding, checking))
        end = np.where(ray[rows], np.inf, 1.0)
        if np.isnan(lo).any():
            k0, k1 = np.ones(len(rows)), np.zeros(len(rows))
        else:
            k0, k1 = _known_interval(p, d, points[facets[:, 0]], end, lo, hi)
        for j in range(3):  # the hull of what each known box shows is on the whole edge
            pick = np.flatnonzero(has_extra[facets[:, j]])
            if len(pick):
                e0, e1 = _known_interval(p[pick], d[pick], points[facets[pick, 0]], end[pick],
                                         extra[0][facets[pick, j]], extra[1][facets[pick, j]])
                fresh = e0 <= e1
                grow = pick[fresh]
                none = k0[grow] > k1[grow]
                k0[grow] = np.where(none, e0[fresh], np.minimum(k0[grow], e0[fresh]))
                k1[grow] = np.where(none, e1[fresh], np.maximum(k1[grow], e1[fresh]))
        has_known = k0 <= k1
        inside = deciding & has_known
        before = np.where(has_known, k0, end)
        after = np.where(has_known, k1, end)
        for j in range(3):
            v = facets[:, j]
            w = p - points[v]
            a = axis[v]
            small = _cocone_quadratic(w, d, a, narrow[v])
            inside &= (narrow[v] > 0) & (_quad_min(*small, k0, k1) <= 0)
            big = _cocone_quadratic(w, d, a, wide[v])
            ok = (((before <= 0) | (_quad_min(*big, 0.0, before) > 0))
                  & ((after >= end) | (_quad_min(*big, after, end) > 0)))
            incomplete[v[checking[:, j] & ~ok]] = True
        uncertain.append(facets[deciding & ~inside])
        accepted.append(facets[deciding & inside])
    return CoconeCertificate(_stack(uncertain), incomplete, delta, n_flat, _stack(accepted),
                             _stack(rejected))


def _stack(parts: list) -> np.ndarray:
    """(k, 3) the facets of `parts`, vertices ascending in each row."""
    return np.sort(np.concatenate(parts), axis=1) if parts else np.empty((0, 3), dtype=np.int64)


def _cone_side(offset: np.ndarray, axis: np.ndarray, sin_psi: np.ndarray) -> np.ndarray:
    """(c,) +1 / -1 where `offset` lies in the open cone around +axis / -axis, else 0."""
    along = _dot(offset, axis)
    limit = sin_psi * np.linalg.norm(offset, axis=1)
    return np.where(along > limit, 1, np.where(along < -limit, -1, 0))


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("ij,ij->i", a, b)


def _ball_inside(centres: np.ndarray, radii: np.ndarray, lo: np.ndarray,
                 hi: np.ndarray) -> np.ndarray:
    """(m,) bool: the balls (m, 3), (m,) lie inside the box [lo, hi] (possibly infinite)."""
    with np.errstate(invalid="ignore"):
        return ((centres - radii[:, None] >= lo) & (centres + radii[:, None] <= hi)).all(axis=1)


def _facet_chunks(points, tetrahedra, neighbours, centres, tet, face):
    """Yield the Delaunay facets in chunks with their dual Voronoi edges.

    Each chunk is (facets (c, 3) local indices, p (c, 3) the first end, d (c, 3) the edge
    p + lambda d for lambda in [0, 1], or the unit outer normal of a ray (lambda >= 0), ray (c,)
    bool, other (c,) the second tetrahedron or -1).
    """
    for start in range(0, len(tet), _CHUNK):
        t, k = tet[start : start + _CHUNK], face[start : start + _CHUNK]
        facets = opposite_faces(tetrahedra[t], k)  # outward seen from t
        other = neighbours[t, k]
        ray = other < 0
        p = centres[t]
        a, b, c = (points[facets[:, j]] for j in range(3))
        normal = np.cross(b - a, c - a)
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        d = np.where(ray[:, None], normal, centres[np.maximum(other, 0)] - p)
        yield facets, p, d, ray, other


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


def _cocone_quadratic(w, d, a, sin_psi):
    """Coefficients (A, B, C): A l^2 + 2 B l + C <= 0 where w + l d is in the cocone of a."""
    wa, da = _dot(w, a), _dot(d, a)
    s2 = sin_psi**2
    return da**2 - s2 * _dot(d, d), wa * da - s2 * _dot(w, d), wa**2 - s2 * _dot(w, w)


def _quad_min(A, B, C, a, b):
    """(c,) min of A l^2 + 2 B l + C over [a, b] (b may be inf); +inf where a > b."""
    a = np.broadcast_to(a, A.shape)
    b = np.broadcast_to(b, A.shape)
    with np.errstate(invalid="ignore", over="ignore"):
        at_a = (A * a + 2 * B) * a + C
        finite_b = np.isfinite(b)
        bb = np.where(finite_b, b, 0.0)
        at_b = np.where(finite_b, (A * bb + 2 * B) * bb + C,
                        np.where((A < 0) | ((A == 0) & (B < 0)), -np.inf, np.inf))
        best = np.minimum(at_a, at_b)
        with np.errstate(divide="ignore"):
            vertex = -B / A
        interior = (A > 0) & (vertex > a) & (vertex < b)
        best = np.where(interior, np.minimum(best, C - B * B / np.where(A > 0, A, 1.0)), best)
    return np.where(a <= b, best, np.inf)


def _known_interval(p, d, v, end, lo, hi):
    """(c,), (c,): where on an edge the balls lie inside a box.

    The interval of l in [0, end] where the ball centred at p + l d through v lies inside the
    box [lo, hi] ((3,) or (c, 3), infinite sides allowed); empty when the first end exceeds the
    second.
    """
    w = p - v
    ww, wd = _dot(w, w), _dot(w, d)
    lo, hi = np.broadcast_to(lo, p.shape), np.broadcast_to(hi, p.shape)
    k0 = np.zeros(len(p))
    k1 = np.array(np.broadcast_to(end, len(p)), dtype=np.float64, copy=True)
    for i in range(3):
        A = d[:, (i + 1) % 3] ** 2 + d[:, (i + 2) % 3] ** 2  # |d|^2 - d_i^2, never negative
        for bound, sign in ((lo[:, i], 1.0), (hi[:, i], -1.0)):
            active = np.isfinite(bound)
            if not active.any():
                continue
            e = sign * (p[:, i] - np.where(active, bound, 0.0))  # to the face, inward positive
            s = sign * d[:, i]
            # |w + l d| <= e + l s:  (|d|^2 - s^2) l^2 + 2 (wd - e s) l + ww - e^2 <= 0 and
            # e + l s >= 0 (the other branch of the square is empty while v is in the box).
            B, C = wd - e * s, ww - e * e
            with np.errstate(invalid="ignore", divide="ignore"):
                disc = B * B - A * C
                q = -(B + np.copysign(np.sqrt(np.maximum(disc, 0.0)), B))
                r1, r2 = q / A, C / q
                low = np.maximum(np.minimum(r1, r2), np.where(s > 0, -e / s, -np.inf))
                high = np.minimum(np.maximum(r1, r2), np.where(s < 0, -e / s, np.inf))
            empty = (disc < 0) | (q == 0) | ((s == 0) & (e < 0)) | np.isnan(low) | np.isnan(high)
            k0 = np.where(active, np.maximum(k0, low), k0)
            k1 = np.where(active, np.where(empty, -np.inf, np.minimum(k1, high)), k1)
    return k0, k1
