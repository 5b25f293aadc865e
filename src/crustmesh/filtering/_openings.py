"""`opening_faces`: the candidate triangles that span an opening instead of lying on the surface.

A real opening (a range scan's border, a cut-off cap, the rim of a bowl) is covered by
Delaunay triangles with empty balls, most of all where the rim lies on the convex hull: an open
hemisphere's candidates hold a flat cap of hull facets up to 70 sample spacings long. On a
closed surface the candidates stay short against the local spacing: measured, the longest edge
over the largest spacing of its vertices (a vertex's third shortest candidate edge) reached at
most 4.3 on the built-in shapes and the closed shared models, 9.9 at the real holes in
bunny.ply's base, and 18-60 over the openings of a hemisphere, a wavy square patch, a sphere
with a cap cut off, an open tube and bun000.ply.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

#: A candidate whose longest edge exceeds this many local spacings spans an opening.
OPENING_SPACINGS = 8.0

#: `filter_crust(openings="auto")` keeps the openings open when their candidates hold at least
#: this share of the candidates' area. Measured: 0.0089 at bunny.ply's base (closed by default,
#: as before), 0.079-0.33 over the openings of the wavy patch, the cut sphere, the tube, the
#: hemisphere and bun000.ply (0.155).
OPENING_AREA_SHARE = 0.03

__all__ = ["OPENING_AREA_SHARE", "OPENING_SPACINGS", "area_share", "opening_faces",
           "pieces_clear_of"]


def opening_faces(faces: np.ndarray, span: np.ndarray,
                  limit: float = OPENING_SPACINGS) -> np.ndarray:
    """Mark the candidates that span an opening.

    A face whose span exceeds `limit` seeds an opening; the faces over half the limit that share
    an edge with it, directly or through other such faces, belong to the same opening (the cap
    over a rim shrinks toward the rim).

    Parameters
    ----------
    faces : (F, 3) ndarray of int64
        Candidate triangles.
    span : (F,) ndarray of float64
        Each face's longest edge over the largest local spacing of its vertices (dimensionless).
    limit : float
        Span above which a face seeds an opening. Default: `OPENING_SPACINGS`.

    Returns
    -------
    (F,) ndarray of bool
        The faces of the openings.

    Examples
    --------
    >>> faces = np.array([[0, 1, 2], [1, 2, 3], [2, 3, 4], [5, 6, 7]])
    >>> opening_faces(faces, np.array([9.0, 5.0, 1.0, 5.0])).tolist()
    [True, True, False, False]
    """
    marked = span > limit
    if not marked.any():
        return marked
    near = np.flatnonzero(span > limit / 2)
    label = _edge_pieces(faces[near])
    seeded = np.zeros(label.max() + 1, dtype=bool)
    seeded[label[marked[near]]] = True
    marked[near[seeded[label]]] = True
    return marked


def area_share(points: np.ndarray, faces: np.ndarray, part: np.ndarray) -> float:
    """Return the share of the faces' total area held by `part`.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        Vertices, any units.
    faces : (F, 3) ndarray of int64
        Triangles, F >= 1.
    part : (F,) ndarray of bool
        The faces counted.

    Returns
    -------
    float
        In [0, 1]; 0 when the faces have no area.

    Examples
    --------
    >>> points = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 3]])
    >>> area_share(points, np.array([[0, 1, 2], [0, 1, 3]]), np.array([False, True]))
    0.75
    """
    corner = points[faces]
    area = np.linalg.norm(np.cross(corner[:, 1] - corner[:, 0], corner[:, 2] - corner[:, 0]),
                          axis=1)
    total = float(area.sum())
    return float(area[part].sum()) / total if total > 0 else 0.0


def pieces_clear_of(faces: np.ndarray, avoid: np.ndarray) -> tuple[np.ndarray, int]:
    """Mark the faces whose edge-connected piece has no vertex in `avoid`.

    Parameters
    ----------
    faces : (P, 3) ndarray of int64
        Triangles (the hole patches: one edge-connected piece per loop).
    avoid : (N,) ndarray of bool
        Vertices no piece may touch (an opening's rim).

    Returns
    -------
    keep : (P,) ndarray of bool
    n_dropped : int
        Pieces that touch `avoid`.

    Examples
    --------
    >>> faces = np.array([[0, 1, 2], [1, 2, 3], [4, 5, 6]])
    >>> keep, n = pieces_clear_of(faces, np.array([0, 0, 0, 1, 0, 0, 0], dtype=bool))
    >>> keep.tolist(), n
    ([False, False, True], 1)
    """
    if not len(faces):
        return np.ones(0, dtype=bool), 0
    label = _edge_pieces(faces)
    touching = np.zeros(label.max() + 1, dtype=bool)
    touching[label[avoid[faces].any(axis=1)]] = True
    return ~touching[label], int(np.count_nonzero(touching))


def _edge_pieces(faces: np.ndarray) -> np.ndarray:
    """(F,) label of each face's edge-connected piece, F >= 1."""
    edges = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    _, edge_id = np.unique(edges, axis=0, return_inverse=True)
    m, n_edges = len(faces), int(edge_id.max()) + 1
    # Faces and edges as one bipartite graph: its components are the pieces.
    graph = coo_matrix((np.ones(3 * m), (np.repeat(np.arange(m), 3), m + edge_id.ravel())),
                       shape=(m + n_edges, m + n_edges))
    return connected_components(graph, directed=False)[1][:m]
