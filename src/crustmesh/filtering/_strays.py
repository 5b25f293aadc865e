"""Stray pieces: a few triangles floating next to a sheet, and samples the sheet skipped.

Where the umbrellas of a few neighbouring samples disagree with the sheet around them, the
filter can return them as a separate component of one to a few triangles lying within a sample
spacing of the main sheet, or leave a sample in no face at all. Both are merged into the sheet
here: the small component's faces are dropped, and every sample left in no face that lies
within its spacing of the sheet is inserted into the face (or the edge) nearest to it. A sample
that cannot be inserted without folding the surface stays out and is counted.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from .._components import vertex_components
from ..delaunay import require_native
from ..quality import mesh_topology, self_intersections

#: Components of at most this many faces are stray when they lie next to a bigger sheet.
MAX_STRAY_FACES = 16
#: A stray component's vertices lie within this many sample spacings (the mean distance to
#: their six nearest samples) of another sheet.
STRAY_REACH = 3.0
#: A left-out sample is inserted when the sheet passes within this many of its spacings.
INSERT_REACH = 1.0
#: A barycentric coordinate below this puts the insertion on the opposite edge.
_EDGE = 0.05
#: Insertion rounds, each leaving out the samples whose faces crossed others in the last.
_ROUNDS = 3
#: New faces must keep their normal within 78 degrees of the face they replace (no fold).
_MIN_COS = 0.2


@dataclass(frozen=True)
class StrayResult:
    """The mesh after merging stray pieces.

    Attributes
    ----------
    kept : (K,) ndarray of bool
        Input faces kept as they were.
    stray : (K,) ndarray of bool
        Input faces dropped as part of a stray piece (the others not kept were split).
    new_faces : (M, 3) ndarray of int64
        Faces made by the insertions, oriented like the faces they replace.
    n_stray_components : int
        Small components dropped because they lay next to a bigger sheet.
    n_inserted : int
        Samples in no face that were inserted into the sheet.
    n_left_out : int
        Samples still in no face, exact duplicates of another sample not counted.
    """

    kept: np.ndarray
    stray: np.ndarray
    new_faces: np.ndarray
    n_stray_components: int
    n_inserted: int
    n_left_out: int

    def faces(self, faces: np.ndarray) -> np.ndarray:
        """(F, 3) resulting mesh: the kept rows of the input `faces`, then the new faces."""
        return np.concatenate([faces[self.kept], self.new_faces])


def merge_stray_pieces(points: np.ndarray, faces: np.ndarray) -> StrayResult:
    """Drop small components lying against a bigger sheet and insert left-out samples into it.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        The samples (the mesh's vertices).
    faces : (K, 3) ndarray of int64
        An oriented manifold mesh of `points`.

    Returns
    -------
    StrayResult
    """
    n = len(points)
    kept = np.ones(len(faces), bool)
    none = np.empty((0, 3), np.int64)
    if len(faces) == 0 or n < 4:
        return StrayResult(kept, ~kept, none, 0, 0, 0)
    tree = functools.cache(lambda: cKDTree(points))  # built only if a step needs it
    kept, n_stray = _stray_components(points, faces, tree)
    used = np.zeros(n, bool)
    used[faces[kept].ravel()] = True
    candidates = np.flatnonzero(~used)
    if len(candidates) == 0:
        return StrayResult(kept, ~kept, none, n_stray, 0, 0)
    spacing = np.zeros(n)
    spacing[candidates] = tree().query(points[candidates], k=2)[0][:, 1]
    candidates = candidates[spacing[candidates] > 0]  # duplicates stay out, uncounted
    if len(candidates) == 0 or not used.any():
        return StrayResult(kept, ~kept, none, n_stray, 0, 0)
    # Only the faces around the candidates take part (each candidate's 8 nearest used samples).
    used_ids = np.flatnonzero(used)
    k = min(8, len(used_ids))
    near = used_ids[cKDTree(points[used_ids]).query(points[candidates], k=k)[1].reshape(-1, k)]
    local = kept & np.isin(faces, np.unique(near)).any(axis=1)
    refused: set[int] = set()
    # The insertion checks each split against the faces around it; one exact test of the
    # whole result then catches a crossing with a face from further away, and the samples
    # involved are left out on the next round.
    for _ in range(_ROUNDS):
        inserter = _Inserter(points, faces[local])
        inserted = {int(v) for v, row in zip(candidates, near, strict=True)
                    if int(v) not in refused
                    and inserter.insert(int(v), row, INSERT_REACH * spacing[v])}
        if not inserted:
            return StrayResult(kept, ~kept, none, n_stray, 0, len(candidates))
        still, new_faces = inserter.result()
        after = kept.copy()
        after[np.flatnonzero(local)[~still]] = False
        involved = _crossing_new_faces(points, faces[after], new_faces)
        culprits = inserted.intersection(new_faces[involved].ravel().tolist())
        culprits |= _pinching(n, faces[after], new_faces, inserted)
        if not culprits:
            return StrayResult(after, ~kept, new_faces, n_stray, len(inserted),
                               len(candidates) - len(inserted))
        refused |= culprits
    return StrayResult(kept, ~kept, none, n_stray, 0, len(candidates))


def _crossing_new_faces(points: np.ndarray, old: np.ndarray, new: np.ndarray) -> np.ndarray:
    """Rows of `new` (K, 3) that cross a face of `old` (F, 3) or of `new` (exact predicates).

    The same rows as the new faces in CGAL's self-intersecting pairs of the union, without
    testing the old faces against each other (on a 100k-sample box that took 1.8 s a round,
    half the filter's time). The new faces are tested among themselves as a mesh of their own,
    or within the union where their fans alone touch at a vertex and form no manifold.
    """
    native = require_native("merge_stray_pieces")
    against_old = np.flatnonzero(np.asarray(native.crossing_faces(points, old, new)))
    try:
        among_new = self_intersections(points, new).ravel()
    except ValueError:
        pairs = self_intersections(points, np.concatenate([old, new]))
        among_new = pairs[pairs >= len(old)] - len(old)
    return np.union1d(against_old, among_new)


def _pinching(n: int, old: np.ndarray, new: np.ndarray, inserted: set[int]) -> set[int]:
    """Find the inserted samples of `new` faces at a vertex the insertions left non-manifold.

    An insertion only sees the faces near it, so it can split a face at the rim of the sheet
    into one that meets another fan at a single vertex; such a sample stays out.
    """
    touched = np.unique(new)  # every face at these vertices is in the patch below
    patch = np.concatenate([old[np.isin(old, touched).any(axis=1)], new])
    pinched = np.intersect1d(mesh_topology(patch, n).nonmanifold_vertices, touched)
    if not len(pinched):
        return set()
    at = new[np.isin(new, pinched).any(axis=1)]
    return inserted.intersection(at.ravel().tolist())


def _stray_components(points: np.ndarray, faces: np.ndarray,
                      samples: Callable[[], cKDTree]) -> tuple[np.ndarray, int]:
    """(K,) faces not in a stray component, and the stray components' count.

    A component is stray when it has few faces and its vertices lie within reach of a bigger one
    (`samples` returns the k-d tree of all `points`, measuring their spacing).
    """
    n = len(points)
    label = vertex_components(n, faces)
    face_label = label[faces[:, 0]]
    size = np.bincount(face_label)
    small = np.flatnonzero((size > 0) & (size <= MAX_STRAY_FACES))
    in_big = np.zeros(n, bool)
    in_big[faces[size[face_label] > MAX_STRAY_FACES].ravel()] = True
    big_vertices = np.flatnonzero(in_big)
    if len(small) == 0 or len(big_vertices) == 0:
        return np.ones(len(faces), bool), 0
    tree = cKDTree(points[big_vertices])
    stray = []
    for component in small:
        vertices = np.unique(faces[face_label == component])
        reach = tree.query(points[vertices])[0]
        spacing = samples().query(points[vertices], k=7)[0][:, 1:].mean(axis=1)
        if np.all(reach <= STRAY_REACH * np.maximum(spacing, 1e-300)):
            stray.append(component)
    return ~np.isin(face_label, stray), len(stray)


class _Inserter:
    """Insert samples into an oriented triangle mesh by splitting the face or edge nearest them."""

    def __init__(self, points: np.ndarray, faces: np.ndarray) -> None:
        self.points = points
        self.faces = [tuple(int(i) for i in f) for f in faces]
        self.alive = [True] * len(self.faces)
        self.n_initial = len(self.faces)
        self.vertex_faces: dict[int, set[int]] = {}
        for f, tri in enumerate(self.faces):
            for v in tri:
                self.vertex_faces.setdefault(v, set()).add(f)

    def result(self) -> tuple[np.ndarray, np.ndarray]:
        """(L,) which of the initial faces are still there, and the (M, 3) faces made since."""
        alive = np.asarray(self.alive, dtype=bool)
        made = [f for f, ok in zip(self.faces[self.n_initial:], alive[self.n_initial:],
                                   strict=True) if ok]
        return alive[:self.n_initial], np.asarray(made, dtype=np.int64).reshape(-1, 3)

    def insert(self, v: int, near: np.ndarray, reach: float) -> bool:
        """Insert sample `v` into the nearest face within `reach` among those at `near` samples.

        Returns whether it went in.
        """
        p = self.points[v]
        ids = sorted({f for u in near for f in self.vertex_faces.get(int(u), ()) if self.alive[f]})
        if not ids:
            return False
        tri = self.points[np.asarray([self.faces[f] for f in ids])]
        closest, bary = _closest_points(p, tri)
        dist = np.linalg.norm(closest - p, axis=1)
        best = int(np.argmin(dist))
        if dist[best] > reach:
            return False
        face, weights = ids[best], bary[best]
        low = np.flatnonzero(weights < _EDGE)
        if len(low) == 0:
            return self._replace([face], v, None)
        if len(low) == 1:
            a, b = self.faces[face][(low[0] + 1) % 3], self.faces[face][(low[0] + 2) % 3]
            other = [g for g in self.vertex_faces[a] & self.vertex_faces[b]
                     if self.alive[g] and g != face]
            return self._replace([face, *other], v, (a, b))
        return False  # next to an existing vertex: inserting would make a needle

    def _replace(self, old: list[int], v: int, edge: tuple[int, int] | None) -> bool:
        """Split faces `old` at `v` (all three edges, or only `edge`) if no face folds over."""
        new = []
        for f in old:
            tri = self.faces[f]
            normal = _normal(self.points, tri)
            for k in range(3):
                a, b = tri[k], tri[(k + 1) % 3]
                if edge is not None and {a, b} == set(edge):
                    continue
                if not np.dot(normal, _normal(self.points, (a, b, v))) > _MIN_COS:
                    return False
                new.append((a, b, v))
        if self._crosses(old, new):
            return False
        for f in old:
            self.alive[f] = False
            for u in self.faces[f]:
                self.vertex_faces[u].discard(f)
        for t in new:
            self.faces.append(t)
            self.alive.append(True)
            for u in t:
                self.vertex_faces.setdefault(u, set()).add(len(self.faces) - 1)
        return True


    def _crosses(self, old: list[int], new: list[tuple[int, int, int]]) -> bool:
        """Whether a face of `new` would cross a face around it (CGAL's exact test)."""
        around = {g for f in old for u in self.faces[f] for w in self._ring(u)
                  for g in self.vertex_faces[w] if self.alive[g]} - set(old)
        local = np.asarray(new + [self.faces[g] for g in sorted(around)], dtype=np.int64)
        ids, local = np.unique(local, return_inverse=True)
        pairs = self_intersections(self.points[ids], local.reshape(-1, 3))
        return bool(np.any(pairs < len(new)))

    def _ring(self, u: int) -> set[int]:
        """`u` and the vertices sharing a face with it."""
        return {w for g in self.vertex_faces[u] if self.alive[g] for w in self.faces[g]}


def _normal(points: np.ndarray, tri: tuple[int, int, int]) -> np.ndarray:
    """Return the unit normal of a face (zero when degenerate, which fails every test)."""
    a, b, c = points[list(tri)]
    n = np.cross(b - a, c - a)
    length = np.linalg.norm(n)
    longest = max(np.linalg.norm(b - a), np.linalg.norm(c - b), np.linalg.norm(a - c))
    return n / length if length > 1e-12 * longest * longest else np.zeros(3)


def _closest_points(p: np.ndarray, tri: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Closest points (T, 3) of triangles (T, 3, 3) to point `p` (3,), and their barycentrics."""
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    ab, ac, ap = b - a, c - a, p - a
    d00, d01, d11 = (np.einsum("ij,ij->i", x, y) for x, y in ((ab, ab), (ab, ac), (ac, ac)))
    d20, d21 = np.einsum("ij,ij->i", ap, ab), np.einsum("ij,ij->i", ap, ac)
    denom = d00 * d11 - d01 * d01
    safe = np.where(denom > 0, denom, 1.0)
    v = (d11 * d20 - d01 * d21) / safe
    w = (d00 * d21 - d01 * d20) / safe
    bary = np.stack([1 - v - w, v, w], axis=1)
    inside = (denom > 0) & np.all(bary >= 0, axis=1)
    closest = np.einsum("ik,ikj->ij", bary, tri)
    if not inside.all():
        out = ~inside
        best_d, best_pt, best_bary = np.full(out.sum(), np.inf), None, None
        for i, j in ((0, 1), (1, 2), (2, 0)):
            s, e = tri[out, i], tri[out, j]
            se = e - s
            length2 = np.einsum("ij,ij->i", se, se)
            t = np.clip(np.einsum("ij,ij->i", p - s, se) / np.where(length2 > 0, length2, 1.0),
                        0.0, 1.0)
            q = s + t[:, None] * se
            d = np.linalg.norm(q - p, axis=1)
            better = d < best_d
            edge_bary = np.zeros((len(t), 3))
            edge_bary[:, i], edge_bary[:, j] = 1 - t, t
            if best_pt is None:
                best_pt, best_bary = q.copy(), edge_bary
            best_pt[better], best_bary[better] = q[better], edge_bary[better]
            best_d = np.minimum(best_d, d)
        closest[out], bary[out] = best_pt, best_bary
    return closest, bary
