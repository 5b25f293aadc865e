"""`delaunay_patches`: boundary loops closed with faces of the samples' Delaunay triangulation.

Where the umbrellas leave a hole (a sharp crease, a thin or sparsely sampled part) the Delaunay
triangulation of the samples still knows which space is inside: Tight Cocone's marking (Dey &
Goswami 2003) labels the tetrahedra inside or outside so that the faces between the two labels
bound a solid. Here the labels come from the oriented mesh around the hole and are decided
by a minimum cut, loop by loop:

1. **Region.** The tetrahedra incident to the loop's vertices and to the samples in no face
   next to them (the *allowed* vertices). A tetrahedron behind a mesh face (on the side its
   normal points away from) must be inside, one in front of it outside, and so is the space
   beyond the convex hull. A tetrahedron claimed by both sides is left free.
2. **Cut.** Neighbouring tetrahedra of the region, across a face that is not a mesh face, are
   joined with the cost of giving them different labels, which makes that face a patch face:
   ``100 (R / s)**4`` for a face of circumradius R (s: the loop's mean edge length), ten times
   that for a face that was not a candidate (the crust's triangles are the likely surface),
   twenty times that again for a face with a vertex outside the allowed set. The fourth power
   makes a fine triangulation through the samples cheaper than a chord across them (with the
   area as the cost, the cuts left 116 of fandisk's samples out, against 8 with R**4). A
   maximum flow (SciPy) gives the cut; a
   constraint of step 1 costs as much as a thousand good faces, so contradicting mesh faces
   can be overruled rather than making the cut impossible.
3. **Peel.** When the cut needs a vertex outside the allowed set, or its faces do not close the
   loop, the mesh faces at the offending vertices (first the loop's own) are taken away, their
   vertices join the allowed set and the cut runs again (up to `_ROUNDS` times): the mesh
   around the hole is rebuilt from the Delaunay triangulation, as Tight Cocone peels around bad
   vertices. The loops the region reaches are closed together.
4. **Check.** A cut is taken only when, around every vertex it changes, the mesh stays an
   oriented manifold, the touched loops' edges are interior and no other edge became a
   boundary, the Euler characteristic rose by one per loop (each closed by a disk, also after
   peeling), every sample it leaves out lies within its spacing of the patch (the stray step
   puts those back in) and no patch face crosses the mesh (exact predicates). Patch faces are
   Delaunay faces, like the crust's and the cocone's own, so they cannot cross those; the
   exact test covers the minimum-area patches and degenerate (cospherical) samples, whose
   triangulations differ from run to run.

`filter_crust` runs it on the loops its minimum-area patches leave open (step 9).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order, maximum_flow

from ..delaunay import delaunay_tetrahedra, opposite_faces, require_native
from ..errors import DegenerateInputError
from ..quality import mesh_topology, point_mesh_distance
from ._strays import INSERT_REACH

logger = logging.getLogger(__name__)

__all__ = ["DelaunayPatches", "delaunay_patches"]

_ROUNDS = 6  # cuts tried per loop, peeling further each time
_GROWTH, _GROWTH_MIN = 3, 60  # at most 3 x the loop's edges + 60 vertices rebuilt
_NOT_CANDIDATE = 10.0  # cost factor of a face that is not a candidate
_OUTSIDE = 20.0  # further factor of a face with a vertex outside the allowed set
_GOOD_FACE = 100.0  # cost of a face whose circumradius is the loop's mean edge length
_MAX_FACE = float(2**20)  # cost cap of one face (int32 capacities)
#: Samples up to which the whole cloud is triangulated; above, only the samples near the loops.
_WHOLE_BELOW = 200_000
#: Sample spacings beyond the ball around a loop that its local triangulation reaches: past the
#: growth cap's rebuilt vertices, so the tetrahedra the cut reads are the whole cloud's.
_REACH = 24


@dataclass(frozen=True)
class DelaunayPatches:
    """What `delaunay_patches` changed.

    Attributes
    ----------
    keep : (F,) ndarray of bool
        The input faces still in the mesh (False: peeled, replaced by patch faces).
    faces : (P, 3) ndarray of int64
        Patch faces, oriented like the mesh.
    n_loops : int
        Boundary loops closed.
    n_attempts : int
        Loops tried (at most `max_edges` edges).
    """

    keep: np.ndarray
    faces: np.ndarray
    n_loops: int
    n_attempts: int


def delaunay_patches(
    points: np.ndarray,
    faces: np.ndarray,
    candidates: np.ndarray,
    *,
    max_edges: int,
    near: np.ndarray | None = None,
    pairs: list[tuple[np.ndarray, np.ndarray]] | None = None,
    avoid: np.ndarray | None = None,
) -> DelaunayPatches:
    """Close the boundary loops of an oriented mesh with faces of the Delaunay triangulation.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        The samples.
    faces : (F, 3) ndarray of int64
        An oriented manifold mesh on `points` (outward, counter-clockwise seen from outside),
        whose faces are Delaunay faces of the samples (the filtered crust or cocone).
    candidates : (K, 3) ndarray of int64
        The candidate triangles the mesh was chosen from; they are the preferred patch faces.
    max_edges : int
        Longest loop tried, in edges.
    near : (N,) ndarray of bool, optional
        When given, only the loops through one of these vertices are tried.
    pairs : list of ((L1,) ndarray, (L2,) ndarray) of int64, optional
        When given, only these pairs of boundary loops (as `mesh_topology` walks them, of at
        most `max_edges` edges) are tried, each pair joined by one strip of faces (an annulus)
        instead of two disks; other loops the strip's region reaches are closed by disks with
        it.
    avoid : (N,) ndarray of bool, optional
        When given, the loops through one of these vertices (an opening's rim) are not tried.

    Returns
    -------
    DelaunayPatches

    Notes
    -----
    One Delaunay triangulation of the samples (made only when some loop is short enough; above
    200,000 samples, of those near the loops only), then per loop a maximum flow over the few
    hundred tetrahedra around it. See the module notes.
    """
    n = len(points)
    empty = DelaunayPatches(np.ones(len(faces), dtype=bool), np.empty((0, 3), np.int64), 0, 0)
    loops = [np.asarray(loop, dtype=np.int64) for loop in mesh_topology(faces, n).boundary_loops
             if 3 <= len(loop) <= max_edges]
    if near is not None:
        loops = [loop for loop in loops if near[loop].any()]
    if avoid is not None:
        loops = [loop for loop in loops if not avoid[loop].any()]
    if not loops:
        return empty
    rows = _near_loops(points, loops) if n > _WHOLE_BELOW else np.arange(n)
    try:
        tri = delaunay_tetrahedra(points[rows])
    except DegenerateInputError:
        return empty
    region = _Tetrahedra(points, rows[tri.tetrahedra], tri.neighbours,
                         np.unique(_face_keys(candidates, n)))
    tri.release()
    mesh = _Mesh(points, faces)
    loop_of = np.full(n, -1, dtype=np.int64)
    for i, loop in enumerate(loops):
        loop_of[loop] = i
    done = np.zeros(len(loops), dtype=bool)
    n_closed = 0
    if pairs is None:
        tasks = [(i, None) for i in range(len(loops))]
    else:  # the pairs' loops by their first vertex; other loops only close along with them
        tasks = [(int(loop_of[a[0]]), int(loop_of[b[0]])) for a, b in pairs]
        tasks = [(i, j) for i, j in tasks if min(i, j) >= 0 and i != j]
    for i, j in tasks:
        if not done[i] and (j is None or not done[j]):
            closed = _close_loop(mesh, region, loops, loop_of, done, i, joined=j)
            done[closed] = True
            n_closed += len(closed)
    logger.info("delaunay_patches: %d of %d loops closed (%d faces peeled, %d added)", n_closed,
                len(loops), int(np.count_nonzero(~mesh.keep[: len(faces)])),
                len(mesh.faces) - len(faces) - int(np.count_nonzero(~mesh.keep[len(faces):])))
    keep = mesh.keep[: len(faces)].copy()
    added = mesh.faces[len(faces):][mesh.keep[len(faces):]]
    return DelaunayPatches(keep, np.ascontiguousarray(added, dtype=np.int64), n_closed,
                           len(loops))


def _near_loops(points: np.ndarray, loops: list[np.ndarray]) -> np.ndarray:
    """Sorted rows of the samples within `_REACH` spacings of a ball around some loop."""
    from scipy.spatial import cKDTree

    tree = cKDTree(points)
    rows = []
    for loop in loops:
        corners = points[loop]
        centre = corners.mean(axis=0)
        spacing = np.median(tree.query(corners, k=2)[0][:, 1])
        radius = np.linalg.norm(corners - centre, axis=1).max() + _REACH * spacing
        rows.append(tree.query_ball_point(centre, radius, return_sorted=True))
    return np.unique(np.concatenate([np.asarray(r, dtype=np.int64) for r in rows]))


def _face_keys(tri: np.ndarray, n: int) -> np.ndarray:
    """(K,) int64 key of each triangle's vertex set (n**3 < 2**63 for n < 2**21)."""
    s = np.sort(tri, axis=1)
    return (s[:, 0] * n + s[:, 1]) * n + s[:, 2]


def _edge_keys(tri: np.ndarray, n: int) -> np.ndarray:
    """(3K,) int64 keys of the triangles' undirected edges."""
    e = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    e.sort(axis=1)
    return e[:, 0] * n + e[:, 1]


def _same_turn(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(K,) bool: rows of a and b (same vertex sets) run the same way round."""
    return ((a == b).all(1) | (a == b[:, [1, 2, 0]]).all(1) | (a == b[:, [2, 0, 1]]).all(1))


class _Mesh:
    """The mesh being patched: faces (old and new) with a keep mask and vertex incidences."""

    def __init__(self, points: np.ndarray, faces: np.ndarray) -> None:
        self.points, self.n = points, len(points)
        self.faces = np.asarray(faces, dtype=np.int64)
        self.keep = np.ones(len(faces), dtype=bool)
        self._index()

    def _index(self) -> None:
        alive = np.flatnonzero(self.keep)
        corners = self.faces[alive].ravel()
        order = np.argsort(corners, kind="stable")
        self._vf = alive[order // 3]
        self._offset = np.searchsorted(corners[order], np.arange(self.n + 1))
        self.used = np.zeros(self.n, dtype=bool)
        self.used[corners] = True

    def incident(self, vertices: np.ndarray) -> np.ndarray:
        """Rows of the alive faces with a vertex among `vertices` (bool mask (N,) or indices)."""
        ids = np.flatnonzero(vertices) if vertices.dtype == bool else vertices
        if not len(ids):
            return np.empty(0, dtype=np.int64)
        parts = [self._vf[self._offset[v]:self._offset[v + 1]] for v in ids]
        return np.unique(np.concatenate(parts))

    def replace(self, rows: np.ndarray, patch: np.ndarray) -> None:
        self.keep[rows] = False
        self.faces = np.concatenate([self.faces, patch])
        self.keep = np.concatenate([self.keep, np.ones(len(patch), dtype=bool)])
        self._index()


class _Tetrahedra:
    """The samples' Delaunay tetrahedra with vertex incidences and candidate keys."""

    def __init__(self, points, tetrahedra, neighbours, candidate_keys) -> None:
        self.points, self.n = points, len(points)
        self.tets, self.neighbours = tetrahedra, neighbours
        self.candidates = candidate_keys
        flat = tetrahedra.ravel()
        order = np.argsort(flat, kind="stable")
        self._vt = order // 4
        self._offset = np.searchsorted(flat[order], np.arange(self.n + 1))

    def spacing(self, vertices: np.ndarray) -> np.ndarray:
        """(V,) distance from each of `vertices` (indices) to its nearest other sample."""
        out = np.empty(len(vertices))
        for i, v in enumerate(vertices):
            near = self.tets[self._vt[self._offset[v]:self._offset[v + 1]]].ravel()
            out[i] = np.linalg.norm(self.points[near[near != v]] - self.points[v], axis=1).min()
        return out

    def star(self, vertices: np.ndarray) -> np.ndarray:
        """Sorted ids of the tetrahedra with a vertex among `vertices` (indices)."""
        parts = [self._vt[self._offset[v]:self._offset[v + 1]] for v in vertices]
        return np.unique(np.concatenate(parts)) if parts else np.empty(0, np.int64)

    def cut(self, mesh: _Mesh, kept: np.ndarray, allowed: np.ndarray, scale: float):
        """Return the faces (P, 3), oriented, of the minimum cut around `allowed`."""
        n = self.n
        tets = self.star(np.flatnonzero(allowed))
        m = len(tets)
        tet = np.repeat(tets, 4)
        node = np.repeat(np.arange(m), 4)
        facet = opposite_faces(self.tets[tet], np.tile(np.arange(4), m))  # outward from tet
        key = _face_keys(facet, n)
        rows = mesh.incident(np.unique(self.tets[tets]))
        rows = rows[kept[rows]]
        mesh_keys = _face_keys(mesh.faces[rows], n)
        order = np.argsort(mesh_keys)
        pos = np.minimum(np.searchsorted(mesh_keys[order], key), max(len(rows) - 1, 0))
        on_mesh = (mesh_keys[order][pos] == key) if len(rows) else np.zeros(len(key), bool)
        # A mesh face turning like the facet (normal away from the tetrahedron): inside.
        inside = np.zeros(len(key), dtype=bool)
        inside[on_mesh] = _same_turn(facet[on_mesh], mesh.faces[rows[order[pos[on_mesh]]]])
        source = np.zeros(m, dtype=bool)
        sink = np.zeros(m, dtype=bool)
        source[node[on_mesh & ~inside]] = True
        sink[node[on_mesh & inside]] = True
        both = source & sink
        source &= ~both
        sink &= ~both
        across = self.neighbours[tet, np.tile(np.arange(4), m)]
        hull, src_node, snk_node = m, m + 1, m + 2
        at = np.minimum(np.searchsorted(tets, across), m - 1)
        other = np.where(across < 0, hull, np.where(tets[at] == across, at, -1))
        a, b, c = (self.points[facet[:, k]] for k in range(3))
        la, lb, lc = (np.linalg.norm(v, axis=1) for v in (b - a, c - b, a - c))
        double_area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
        radius = la * lb * lc / np.maximum(2.0 * double_area, 1e-300)
        cost = _GOOD_FACE * np.minimum(radius / scale, 1e3) ** 4  # capped below anyway
        p = np.minimum(np.searchsorted(self.candidates, key), len(self.candidates) - 1)
        cost = np.where(self.candidates[p] == key, cost, cost * _NOT_CANDIDATE)
        cost = np.where(allowed[facet].all(1), cost, cost * _OUTSIDE)
        edge = ~on_mesh & (other >= 0) & ((node < other) | (other == hull))
        capacity = np.clip(np.round(cost[edge]), 1, _MAX_FACE).astype(np.int64)
        n_terminals = int(source.sum() + sink.sum()) + 1
        strong = 2**30
        soft = max(1, min(1000 * int(_GOOD_FACE), 2**29 // n_terminals))
        u = np.concatenate([node[edge], other[edge], np.full(source.sum(), src_node), [src_node],
                            np.flatnonzero(sink)])
        v = np.concatenate([other[edge], node[edge], np.flatnonzero(source), [hull],
                            np.full(sink.sum(), snk_node)])
        w = np.concatenate([capacity, capacity, np.full(source.sum(), soft), [strong],
                            np.full(sink.sum(), soft)])
        graph = sp.csr_matrix((w.astype(np.int32), (u, v)), shape=(m + 3, m + 3))
        graph.sum_duplicates()
        flow = maximum_flow(graph, src_node, snk_node, method="dinic")
        residual = (graph - flow.flow).tocsr()
        residual.data = (residual.data > 0).astype(np.int8)
        residual.eliminate_zeros()
        outside = np.zeros(m + 3, dtype=bool)
        outside[breadth_first_order(residual, src_node, directed=True,
                                    return_predecessors=False)] = True
        is_cut = ~on_mesh & (other >= 0) & ~outside[node] & outside[np.maximum(other, 0)]
        return facet[is_cut]


def _close_loop(mesh: _Mesh, region: _Tetrahedra, loops, loop_of, done, i,
                joined: int | None = None) -> list[int]:
    """Try to close loop i (and the loops its region reaches); return the loops closed.

    With `joined`, loops i and `joined` are to be joined by one strip (an annulus), not capped.
    """
    n, points = mesh.n, mesh.points
    rings = [loops[i]] if joined is None else [loops[i], loops[joined]]
    loop = np.concatenate(rings)
    scale = float(np.mean(np.concatenate(
        [np.linalg.norm(points[r] - points[np.roll(r, 1)], axis=1) for r in rings])))
    peeled = np.zeros(n, dtype=bool)  # vertices whose faces are rebuilt
    peeled[loop] = True
    for attempt in range(_ROUNDS):
        dropped = mesh.incident(peeled)
        kept = mesh.keep.copy()
        kept[dropped] = False
        allowed = peeled.copy()
        allowed[loop] = True
        allowed[mesh.faces[dropped].ravel()] = True
        touched = np.unique(loop_of[allowed])
        touched = [int(j) for j in touched if j >= 0 and not done[j]]
        for j in touched:
            allowed[loops[j]] = True
        # Samples in no face next to the region join it, until none is left or the region
        # outgrows the loop (it only grows, so stopping there decides the same).
        most = _GROWTH * len(loop) + _GROWTH_MIN
        while np.count_nonzero(allowed) <= most:
            near = np.unique(region.tets[region.star(np.flatnonzero(allowed))])
            near = near[~mesh.used[near] & ~allowed[near]]
            if not len(near):
                break
            allowed[near] = True
        if np.count_nonzero(allowed) > most:
            break  # the peel spreads: this loop is not a hole the triangulation can close
        patch = region.cut(mesh, kept, allowed, scale)
        stray = np.unique(patch[~allowed[patch]]) if len(patch) else patch.ravel()
        if len(stray):
            logger.debug("delaunay_patches: loop %d, cut %d: %d faces, %d vertices outside",
                         i, attempt, len(patch), len(stray))
            peeled[stray] = True
            continue
        trouble = _check(mesh, region, dropped, patch, [loops[j] for j in touched],
                         strips=0 if joined is None else 1)
        if trouble is None:
            mesh.replace(dropped, patch)
            logger.debug("delaunay_patches: loops %s closed after %d peels", touched, attempt)
            return touched
        logger.debug("delaunay_patches: loop %d, cut %d: %d faces fail the check at %d vertices",
                     i, attempt, len(patch), len(trouble))
        grow = np.zeros(n, dtype=bool)
        grow[trouble] = True
        grow &= ~peeled
        if not grow.any():  # no vertex to blame: one more ring
            if peeled.any():
                grow[mesh.faces[mesh.incident(peeled)].ravel()] = True
            else:
                grow[loop] = True
        peeled |= grow
    return []


def _check(mesh: _Mesh, region: _Tetrahedra, dropped: np.ndarray, patch: np.ndarray,
           closing: list, strips: int = 0) -> np.ndarray | None:
    """Check that replacing faces `dropped` by `patch` closes just the loops `closing`.

    None when it does, keeps the mesh an oriented manifold, raises its Euler characteristic by
    one per loop less two per strip (`strips` pairs of the loops joined by an annulus), leaves
    out no sample the stray step would not put back (farther than its spacing from the patch)
    and crosses nothing; else the vertices where it fails (possibly none).
    """
    n = mesh.n
    if not len(patch):
        return np.empty(0, dtype=np.int64)
    a, b, c = (mesh.points[patch[:, k]] for k in range(3))
    longest = np.max([np.linalg.norm(v, axis=1) for v in (b - a, c - b, a - c)], axis=0)
    flat = ~(np.linalg.norm(np.cross(b - a, c - a), axis=1) > 1e-12 * longest**2)
    if flat.any():  # the output rules allow no degenerate face
        return np.unique(patch[flat])
    changed = np.unique(np.concatenate([patch.ravel(), mesh.faces[dropped].ravel()]))
    before_rows = mesh.incident(changed)
    after_rows = np.setdiff1d(before_rows, dropped)
    before = mesh.faces[before_rows]
    after = np.concatenate([mesh.faces[after_rows], patch])
    topo = mesh_topology(after, n)
    bad = np.asarray(topo.nonmanifold_vertices, dtype=np.int64)
    if topo.n_nonmanifold_edges or topo.n_duplicate_faces or not topo.is_oriented or len(bad):
        logger.debug("delaunay_patches: check: not an oriented manifold")
        return bad
    mark = np.zeros(n, dtype=bool)
    mark[changed] = True

    def boundary(f):
        keys, count = np.unique(_edge_keys(f, n), return_counts=True)
        keys = keys[count == 1]
        return keys[mark[keys // n] | mark[keys % n]]

    def euler(f):
        keys = np.unique(_edge_keys(f, n))
        touching = mark[keys // n] | mark[keys % n]
        corners = np.unique(f)
        return int(mark[corners].sum()) - int(touching.sum()) + len(f)

    loop_keys = [np.sort(np.c_[lp, np.roll(lp, -1)], axis=1) for lp in closing]
    loop_keys = np.concatenate([e[:, 0] * n + e[:, 1] for e in loop_keys])
    expected = np.setdiff1d(boundary(before), loop_keys)
    if not np.array_equal(boundary(after), expected):
        logger.debug("delaunay_patches: check: %d boundary edges left, %d expected",
                     len(boundary(after)), len(expected))
        return np.empty(0, dtype=np.int64)
    if euler(after) - euler(before) != len(closing) - 2 * strips:
        logger.debug("delaunay_patches: check: Euler characteristic up by %d for %d loops, "
                     "%d strips", euler(after) - euler(before), len(closing), strips)
        return np.empty(0, dtype=np.int64)
    lost = np.setdiff1d(np.unique(before), after)
    if len(lost):  # a sample the patch leaves out must be one the stray step puts back
        distance = point_mesh_distance(mesh.points[lost], mesh.points, patch)[0]
        far = lost[distance > INSERT_REACH * region.spacing(lost)]
        if len(far):
            logger.debug("delaunay_patches: check: %d samples left out", len(far))
            return far
    # Patch faces are Delaunay faces; the exact test covers cospherical samples.
    corners = mesh.points[np.unique(patch)]
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    near = mesh.keep.copy()
    near[dropped] = False
    rows = np.flatnonzero(near)
    corners = mesh.points[mesh.faces[rows]]
    rows = rows[((corners.max(axis=1) >= lo) & (corners.min(axis=1) <= hi)).all(axis=1)]
    native = require_native("delaunay_patches")
    crossing = np.asarray(native.crossing_faces(mesh.points, mesh.faces[rows], patch))
    if crossing.any():
        logger.debug("delaunay_patches: check: %d patch faces cross the mesh",
                     int(np.count_nonzero(crossing)))
        return np.unique(patch[crossing.astype(bool)])
    return None

