"""`opening_faces`: the candidate triangles that span an opening instead of lying on the surface.

A real opening (a range scan's border, a cut-off cap, the rim of a bowl) is covered by
Delaunay triangles with empty balls, most of all where the rim lies on the convex hull: an open
hemisphere's candidates hold a flat cap of hull facets up to 70 sample spacings long. On a
closed surface the candidates stay short against the local spacing: measured, the longest edge
over the largest spacing of its vertices (a vertex's third shortest candidate edge) reached at
most 4.3 on the built-in shapes and the closed shared models, 9.9 at the real holes in
bunny.ply's base, and 18-60 over the openings of a hemisphere, a wavy square patch, a sphere
with a cap cut off, an open tube and bun000.ply.

Where no candidate spans an opening (the crust of denoised samples: its poles leave no hull
facet standing), the opening is a wide boundary loop instead (`wide_loops`): its enclosed area
over its length is that of a disk over `OPENING_SPACINGS` of its own edges across, and no
sample lies across it (`unsampled_loops`: a thin part's missing face, or a tear at a sharp
edge, has the samples the crust failed to join). The hole patches would cap it with chords:
a noisy open tube's rims came back closed, one of them by faces across the tube.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

#: A candidate whose longest edge exceeds this many local spacings spans an opening.
OPENING_SPACINGS = 8.0

#: `filter_crust(openings="auto")` keeps the openings open when their candidates hold at least
#: this share of the candidates' area. Measured: 0.0089 at bunny.ply's base (closed by default,
#: as before), 0.079-0.33 over the openings of the wavy patch, the cut sphere, the tube, the
#: hemisphere and bun000.ply (0.155).
OPENING_AREA_SHARE = 0.03

__all__ = ["OPENING_AREA_SHARE", "OPENING_SPACINGS", "area_share", "opening_faces",
           "pieces_clear_of", "unsampled_loops", "wide_loop_rim", "wide_loops"]

#: A probe across a loop is empty when no sample lies within this many of the loop's median
#: edge lengths.
EMPTY_EDGES = 2.0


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
    area = _twice_areas(points, faces)
    total = float(area.sum())
    return float(area[part].sum()) / total if total > 0 else 0.0


def wide_loops(points: np.ndarray, loops: list[np.ndarray],
               limit: float = OPENING_SPACINGS) -> tuple[np.ndarray, np.ndarray]:
    """Mark the boundary loops as wide as an opening, and give the area they enclose.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        Vertices, any units.
    loops : list of (L,) ndarray of int64
        Boundary loops, each as its vertices in order.
    limit : float
        A loop is wide when four times its enclosed area over its length (a disk's diameter,
        twice a strip's width: a tear along a sharp edge is long, not wide) exceeds `limit`
        of its median edge lengths. Default: `OPENING_SPACINGS`.

    Returns
    -------
    wide : (K,) ndarray of bool
    area : (K,) ndarray of float64
        The norm of each loop's vector area (half the sum of its edges' cross products): the
        least area any surface spanning the loop has, in the points' units squared.

    Examples
    --------
    >>> t = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    >>> circle = np.c_[np.cos(t), np.sin(t), np.zeros(40)]
    >>> wide, area = wide_loops(circle, [np.arange(40), np.arange(3)])
    >>> wide.tolist(), np.round(area, 2).tolist()
    ([True, False], [3.13, 0.0])
    """
    wide = np.zeros(len(loops), dtype=bool)
    area = np.zeros(len(loops))
    for i, loop in enumerate(loops):
        corner = points[loop] - points[loop].mean(axis=0)
        after = np.roll(corner, -1, axis=0)
        area[i] = 0.5 * float(np.linalg.norm(np.cross(corner, after).sum(axis=0)))
        edges = np.linalg.norm(after - corner, axis=1)
        wide[i] = 4.0 * area[i] > limit * float(np.median(edges)) * float(edges.sum())
    return wide, area


def unsampled_loops(points: np.ndarray, loops: list[np.ndarray]) -> np.ndarray:
    """Mark the loops that no sample lies across.

    Probes across a loop: its centroid and the points a quarter of the way from it to each
    loop vertex. The loop is unsampled when over half of them lie farther than `EMPTY_EDGES`
    of its median edge lengths from every point.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        The samples, any units.
    loops : list of (L,) ndarray of int64
        Boundary loops, each as its vertices in order.

    Returns
    -------
    (K,) ndarray of bool

    Examples
    --------
    >>> t = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    >>> rim = np.c_[np.cos(t), np.sin(t), np.zeros(40)]
    >>> inside = np.c_[0.5 * rim[:, :2], np.zeros(40)]
    >>> loops = [np.arange(40)]
    >>> unsampled_loops(rim, loops).tolist()
    [True]
    >>> unsampled_loops(np.vstack([rim, inside]), loops).tolist()
    [False]
    """
    if not loops:
        return np.zeros(0, dtype=bool)
    tree = cKDTree(points)
    empty = np.zeros(len(loops), dtype=bool)
    for i, loop in enumerate(loops):
        corner = points[loop]
        centre = corner.mean(axis=0)
        edge = float(np.median(np.linalg.norm(np.roll(corner, -1, axis=0) - corner, axis=1)))
        probes = np.vstack([centre, centre + 0.25 * (corner - centre)])
        near = tree.query(probes, distance_upper_bound=EMPTY_EDGES * edge)[0]
        empty[i] = np.count_nonzero(np.isinf(near)) > len(probes) / 2
    return empty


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


def wide_loop_rim(points: np.ndarray, faces: np.ndarray, candidate_share: float,
                  rim: np.ndarray | None, max_edges: int) -> tuple[np.ndarray | None, bool]:
    """Add the wide, unsampled boundary loops of `faces` to the openings' `rim`, if openings.

    They are openings when the candidates spanning openings and the area the wide loops
    enclose (over that of `faces` and theirs) hold at least `OPENING_AREA_SHARE` together.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        The samples, any units.
    faces : (F, 3) ndarray of int64
        The filtered mesh before its hole patches.
    candidate_share : float
        The share of the candidates' area spanning openings (`area_share`).
    rim : (N,) ndarray of bool or None
        The vertices of the openings found so far, or None.
    max_edges : int
        Longest loop that counts, in edges: no patch closes a longer one.

    Returns
    -------
    rim : (N,) ndarray of bool or None
        With the wide loops' vertices added when they are openings; None when there is none.
    kept : bool
        Whether there are openings to keep.
    """
    from ..quality import mesh_topology

    loops = [np.asarray(loop, dtype=np.int64)
             for loop in mesh_topology(faces, len(points)).boundary_loops
             if len(loop) <= max_edges]
    wide, enclosed = wide_loops(points, loops)
    if wide.any():
        wide[wide] = unsampled_loops(points, [loops[i] for i in np.flatnonzero(wide)])
    if not wide.any():
        return rim, rim is not None
    surface = 0.5 * float(_twice_areas(points, faces).sum())
    loop_area = float(enclosed[wide].sum())
    if candidate_share + loop_area / max(surface + loop_area, 1e-300) < OPENING_AREA_SHARE:
        return rim, rim is not None
    if rim is None:
        rim = np.zeros(len(points), dtype=bool)
    for i in np.flatnonzero(wide):
        rim[loops[i]] = True
    return rim, True


def _twice_areas(points: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(F,) twice each triangle's area."""
    corner = points[faces]
    return np.linalg.norm(np.cross(corner[:, 1] - corner[:, 0], corner[:, 2] - corner[:, 0]),
                          axis=1)


def _edge_pieces(faces: np.ndarray) -> np.ndarray:
    """(F,) label of each face's edge-connected piece, F >= 1."""
    edges = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    _, edge_id = np.unique(edges, axis=0, return_inverse=True)
    m, n_edges = len(faces), int(edge_id.max()) + 1
    # Faces and edges as one bipartite graph: its components are the pieces.
    graph = coo_matrix((np.ones(3 * m), (np.repeat(np.arange(m), 3), m + edge_id.ravel())),
                       shape=(m + n_edges, m + n_edges))
    return connected_components(graph, directed=False)[1][:m]
