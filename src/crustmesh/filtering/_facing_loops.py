"""`join_facing_loops`: two boundary loops facing each other across a gap, joined by a strip.

At a concave junction (a column standing on a slab, the inner corner of a T or a cross) the
samples of the two walls that meet there are close, and their umbrellas can both leave the
corner out: when the gap runs all the way round the junction, the crust is two pieces, the
column's with an open end just above the corner and the slab's with an opening just beside it,
their boundary loops a spacing or two apart (measured on block.mat: loops of 49 and 51 edges
1-2 spacings apart). Closing each loop with its own disk (the minimum-area patch, or a Delaunay
patch) gives two closed shells back to back where the object is one; the strip of faces
between the two loops is the surface the samples miss.

1. **Pairs.** Two loops of different components face each other when every vertex of each
   lies within `REACH` mean loop edge lengths of the other loop; a loop joins at most one
   other (its nearest).
2. **Join.** The pair is closed together by `delaunay_patches` (faces of the samples'
   Delaunay triangulation chosen by a minimum cut, peeling around the loops where the mesh
   contradicts itself), taken only when the patch is an annulus: both loops' edges interior,
   no new boundary edge, the Euler characteristic unchanged, oriented manifold, no sample left
   out that the stray step would not put back, nothing crossing (exact predicates).

A pair the cut cannot join is left to the disks of the later steps. `filter_crust` runs it
before the minimum-area patches (step 8); on a mesh without boundary it costs nothing, and
where no two loops face each other one pass over the boundary vertices.
"""

from __future__ import annotations

import logging

import numpy as np
from scipy.spatial import cKDTree

from .._components import vertex_components
from ..quality import mesh_topology
from ._delaunay_patches import DelaunayPatches, delaunay_patches

logger = logging.getLogger(__name__)

__all__ = ["facing_loop_pairs", "join_facing_loops"]

#: Largest distance, in mean loop edge lengths, from a vertex of a loop to the loop it faces.
REACH = 3.0


def facing_loop_pairs(points: np.ndarray, faces: np.ndarray,
                      max_edges: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """Pairs of boundary loops, of different components, that face each other across a gap.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        The samples.
    faces : (F, 3) ndarray of int64
        A manifold mesh on `points`.
    max_edges : int
        Longest loop considered, in edges.

    Returns
    -------
    list of ((L1,) ndarray, (L2,) ndarray) of int64
        The loops of each pair, as `mesh_topology` walks them: every vertex of each within
        `REACH` mean edge lengths of the other (the mean over both loops).
    """
    n = len(points)
    loops = [np.asarray(loop, dtype=np.int64) for loop in mesh_topology(faces, n).boundary_loops
             if 3 <= len(loop) <= max_edges and loop[0] != loop[-1]]
    if len(loops) < 2:
        return []
    component = vertex_components(n, faces)
    lengths = [np.linalg.norm(points[lp] - points[np.roll(lp, 1)], axis=1) for lp in loops]
    owner = np.concatenate([np.full(len(lp), i) for i, lp in enumerate(loops)])
    corners = np.concatenate(loops)
    tree = cKDTree(points[corners])
    trees = [cKDTree(points[lp]) for lp in loops]
    best: dict[int, tuple[float, int]] = {}
    for i, lp in enumerate(loops):
        reach = REACH * float(lengths[i].mean())
        near = tree.query_ball_point(points[lp], reach)
        others = {int(owner[k]) for row in near for k in row} - {i}
        for j in others:
            if j < i or component[loops[j][0]] == component[lp[0]]:
                continue
            scale = float(np.concatenate([lengths[i], lengths[j]]).mean())
            gap = max(trees[j].query(points[lp])[0].max(),
                      trees[i].query(points[loops[j]])[0].max())
            if gap <= REACH * scale:
                for a, b in ((i, j), (j, i)):
                    if a not in best or gap / scale < best[a][0]:
                        best[a] = (gap / scale, b)
    pairs = [(loops[i], loops[j]) for i, (_, j) in sorted(best.items())
             if i < j and best.get(j, (0.0, -1))[1] == i]
    if pairs:
        logger.debug("facing_loop_pairs: %d pairs among %d loops", len(pairs), len(loops))
    return pairs


def join_facing_loops(points: np.ndarray, faces: np.ndarray, candidates: np.ndarray, *,
                      max_edges: int, avoid: np.ndarray | None = None) -> DelaunayPatches:
    """Join each pair of facing boundary loops (`facing_loop_pairs`) by a strip of faces.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        The samples.
    faces : (F, 3) ndarray of int64
        An oriented manifold mesh on `points` (outward), its faces Delaunay faces of the samples.
    candidates : (K, 3) ndarray of int64
        The candidate triangles the mesh was chosen from (the preferred strip faces).
    max_edges : int
        Longest loop considered, in edges.
    avoid : (N,) ndarray of bool, optional
        When given, the loops through one of these vertices (an opening's rim) are left open.

    Returns
    -------
    DelaunayPatches
        `n_loops` counts the loops closed: two per strip, and the loops its region reached,
        closed by disks with it.
    """
    pairs = facing_loop_pairs(points, faces, max_edges)
    if avoid is not None:
        pairs = [(a, b) for a, b in pairs if not (avoid[a].any() or avoid[b].any())]
    if not pairs:
        return DelaunayPatches(np.ones(len(faces), dtype=bool), np.empty((0, 3), np.int64), 0, 0)
    joined = delaunay_patches(points, faces, candidates, max_edges=max_edges, pairs=pairs,
                              avoid=avoid)
    logger.info("join_facing_loops: %d pairs of facing loops, %d loops closed with their strips",
                len(pairs), joined.n_loops)
    return joined
