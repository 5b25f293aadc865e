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
    label = _vertex_components(len(points), faces)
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


def orient_open_pieces(points: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, int]:
    """Reverse the open components whose normals disagree with the sheet nearest to them.

    The largest component and the closed ones keep their orientation. Every other open
    component votes with the dot products of its vertex normals and those of the nearest kept
    vertex; a negative sum reverses it.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        Vertex positions.
    faces : (K, 3) ndarray of int64
        An oriented manifold mesh.

    Returns
    -------
    faces : (K, 3) ndarray of int64
        The same faces, those of the disagreeing open pieces reversed (a copy when any is).
    n_reversed : int
        Open pieces reversed.
    """
    from scipy.spatial import cKDTree

    if len(faces) == 0:
        return faces, 0
    label = _vertex_components(len(points), faces)
    face_label = label[faces[:, 0]]
    n_labels = int(face_label.max()) + 1
    edges = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    unique, count = np.unique(edges, axis=0, return_counts=True)
    is_open = np.zeros(n_labels, bool)
    is_open[label[unique[count == 1, 0]]] = True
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


def _vertex_components(n: int, faces: np.ndarray) -> np.ndarray:
    """(N,) connected-component label of each vertex, vertices sharing a face connected."""
    graph = coo_matrix(
        (np.ones(2 * len(faces)), (np.repeat(faces[:, 0], 2), faces[:, 1:].ravel())), shape=(n, n)
    )
    return connected_components(graph, directed=False)[1]


def _vertex_normals(points: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(N, 3) area-weighted vertex normals (unnormalised; zero for vertices in no face)."""
    corners = points[faces]
    face_normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normal = np.zeros_like(points)
    for k in range(3):
        np.add.at(normal, faces[:, k], face_normal)
    return normal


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
