"""Orientation across components: nested shells, and open pieces next to the main sheet.

The umbrella filter orients every component on its own, outward as seen from infinity. A hollow
object (a tank, a pipe's wall, a scanned cup with its inside) then has its inner wall facing the
solid: the generalised winding number of each closed shell, evaluated at points of the others,
tells which shells lie inside which, and the shells at odd nesting depth are reversed. An open
component (a piece of a range scan) has no outside; the ray decides only which side it meets
first, so an open piece other than the largest component is turned to agree with the normals
of the sheet nearest to it.
"""

from __future__ import annotations

import numpy as np

from .._components import vertex_components

#: Vertices per shell at which the other shells' winding numbers are evaluated (majority vote).
_QUERIES = 5
#: Faces per block of the winding-number sum: bounds the (queries, block, 3) temporaries.
_BLOCK = 1 << 16


def orient_components(points: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, int, int]:
    """Turn inner shells inward and open pieces to agree with the sheet next to them.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        Vertex positions.
    faces : (K, 3) ndarray of int64
        An oriented manifold mesh whose every component faces outward on its own.

    Returns
    -------
    faces : (K, 3) ndarray of int64
        The same faces, with the closed shells inside an odd number of other closed shells
        reversed, and the open components (but the largest) whose normals disagree with the
        nearest vertices of the rest (a copy when any is).
    n_inner_shells : int
        Closed shells reversed.
    n_open_pieces : int
        Open components reversed.
    """
    if len(faces) == 0:
        return faces, 0, 0
    # Reversing a component changes neither the components nor which of them are open.
    label = vertex_components(len(points), faces)
    face_label = label[faces[:, 0]]
    n_labels = int(face_label.max()) + 1
    present = np.bincount(face_label, minlength=n_labels) > 0
    if np.count_nonzero(present) < 2:
        return faces, 0, 0  # one component: no shell to nest, no piece to turn (the usual case)
    edges = faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    key, count = np.unique(edges.min(axis=1) * len(points) + edges.max(axis=1),
                           return_counts=True)
    is_open = np.zeros(n_labels, bool)
    is_open[label[key[count == 1] // len(points)]] = True
    faces, n_inner = _orient_nested(points, faces, face_label, np.flatnonzero(present & ~is_open))
    faces, n_open = _orient_open(points, faces, label, face_label, is_open)
    return faces, n_inner, n_open


def _orient_nested(points: np.ndarray, faces: np.ndarray, face_label: np.ndarray,
                   shells: np.ndarray) -> tuple[np.ndarray, int]:
    """Reverse the closed `shells` (component labels) inside an odd number of the others."""
    if len(shells) < 2:
        return faces, 0
    order = np.argsort(face_label, kind="stable")
    starts = np.searchsorted(face_label[order], shells)
    stops = np.searchsorted(face_label[order], shells, side="right")
    members = {s: order[a:b] for s, a, b in zip(shells, starts, stops, strict=True)}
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


def _orient_open(points: np.ndarray, faces: np.ndarray, label: np.ndarray,
                 face_label: np.ndarray, is_open: np.ndarray) -> tuple[np.ndarray, int]:
    """Reverse the open components but the largest that disagree with the sheet nearest them.

    Each votes with the dot products of its vertex normals and those of the nearest vertex of
    the kept components (the largest and the closed ones); a negative sum reverses it.
    """
    from scipy.spatial import cKDTree

    n_labels = len(is_open)
    size = np.bincount(face_label, minlength=n_labels)
    movable = is_open & (np.arange(n_labels) != np.argmax(size))
    if not movable.any():
        return faces, 0
    normal = _vertex_normals(points, faces)
    used = np.unique(faces)
    kept, other = used[~movable[label[used]]], used[movable[label[used]]]
    _, nearest = cKDTree(points[kept]).query(points[other], workers=-1)
    agreement = np.einsum("ij,ij->i", normal[other], normal[kept[nearest]])
    flip = np.bincount(label[other], agreement, minlength=n_labels) < 0
    if not flip.any():
        return faces, 0
    out = faces.copy()
    rows = flip[face_label]
    out[rows] = out[rows][:, ::-1]
    return out, int(flip.sum())


def _vertex_normals(points: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(N, 3) area-weighted vertex normals (unnormalised; zero for vertices in no face)."""
    corners = points[faces]
    face_normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normal = np.zeros_like(points)
    for k in range(3):
        np.add.at(normal, faces[:, k], face_normal)
    return normal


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
