"""Orientation of nested shells: a closed shell inside an odd number of others faces inward.

The umbrella filter orients every component on its own, outward as seen from infinity. A hollow
object (a tank, a pipe's wall, a scanned cup with its inside) then has its inner wall facing the
solid. The generalised winding number of each closed shell, evaluated at points of the others,
tells which shells lie inside which; the shells at odd nesting depth are reversed.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

#: Vertices per shell at which the other shells' winding numbers are evaluated (majority vote).
_QUERIES = 5
#: Faces per block of the winding-number sum: bounds the (queries, block, 3) temporaries.
_BLOCK = 1 << 16


def orient_nested_shells(points: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, int]:
    """Reverse the closed shells that lie inside an odd number of other closed shells.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        Vertex positions.
    faces : (K, 3) ndarray of int64
        An oriented manifold mesh whose every component faces outward on its own.

    Returns
    -------
    faces : (K, 3) ndarray of int64
        The same faces, those of inner shells at odd depth reversed (a copy when any is).
    n_reversed : int
        Shells reversed.
    """
    if len(faces) == 0:
        return faces, 0
    n = len(points)
    _, label = connected_components(
        coo_matrix(
            (np.ones(2 * len(faces)), (np.repeat(faces[:, 0], 2), faces[:, 1:].ravel())),
            shape=(n, n),
        ),
        directed=False,
    )
    face_shell = label[faces[:, 0]]
    shells = [s for s in np.unique(face_shell) if _is_closed(faces[face_shell == s])]
    if len(shells) < 2:
        return faces, 0
    members = {s: np.flatnonzero(face_shell == s) for s in shells}
    boxes = {}
    for s in shells:
        corners = points[np.unique(faces[members[s]])]
        boxes[s] = (corners.min(axis=0), corners.max(axis=0))
    depth = dict.fromkeys(shells, 0)
    for inner in shells:
        lo, hi = boxes[inner]
        inner_vertices = np.unique(faces[members[inner]])
        picks = inner_vertices[np.linspace(0, len(inner_vertices) - 1, _QUERIES).astype(int)]
        for outer in shells:
            olo, ohi = boxes[outer]
            if outer == inner or np.any(lo < olo) or np.any(hi > ohi):
                continue
            winding = _winding_numbers(points, faces[members[outer]], points[picks])
            depth[inner] += int(np.count_nonzero(np.abs(winding) > 0.5) * 2 > len(picks))
    odd = [s for s in shells if depth[s] % 2 == 1]
    if not odd:
        return faces, 0
    out = faces.copy()
    rows = np.concatenate([members[s] for s in odd])
    out[rows] = out[rows][:, ::-1]
    return out, len(odd)


def _is_closed(faces: np.ndarray) -> bool:
    """Whether every edge of (F, 3) `faces` lies in exactly two of them."""
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    return bool(np.all(counts == 2))


def _winding_numbers(points: np.ndarray, faces: np.ndarray, queries: np.ndarray) -> np.ndarray:
    """(Q,) generalised winding numbers of the oriented `faces` (F, 3) at `queries` (Q, 3).

    The sum of the faces' signed solid angles over 4 pi (Van Oosterom & Strackee): about +1
    inside an outward closed surface, 0 outside.
    """
    total = np.zeros(len(queries))
    for start in range(0, len(faces), _BLOCK):
        tri = points[faces[start:start + _BLOCK]]  # (B, 3, 3)
        a, b, c = (tri[None, :, k, :] - queries[:, None, :] for k in range(3))
        la, lb, lc = (np.linalg.norm(v, axis=2) for v in (a, b, c))
        det = np.einsum("qbi,qbi->qb", a, np.cross(b, c))
        den = (la * lb * lc + np.einsum("qbi,qbi->qb", a, b) * lc
               + np.einsum("qbi,qbi->qb", b, c) * la + np.einsum("qbi,qbi->qb", c, a) * lb)
        total += 2.0 * np.arctan2(det, den).sum(axis=1)
    return total / (4.0 * np.pi)
