"""`remove_small_handles`: tunnels of a few sample spacings cut out and closed with disks.

At a sharp edge or corner the pole vectors of the samples next to it point between the two
faces, and the umbrellas of neighbouring samples can pick, besides the faces along the edge, a
few chord triangles under it whose normals point into the solid: the mesh is watertight and
manifold but carries a handle whose tunnel is one or two sample spacings wide (measured on
uniform samples of a cube, 20k points: one handle of 62 faces along an edge, the umbrellas'
own faces; the hole patches were disks). No surface feature that small can be resolved by the
samples, so such a handle is always spurious:

1. **Seeds.** The vertices of the faces that face away (by more than 90 degrees) from the
   area-weighted normal at one of their corners: a tunnel of a few faces turns its normals
   right round, while on the surface of a good sample the faces at a vertex lie within about
   30 degrees of each other, and at a cube's corner within 55 degrees of their mean.
2. **Test.** Around every vertex within `RINGS` rings of a seed, the faces whose vertices all
   lie within `RINGS` rings of it form a disk (Euler characteristic 1) on a surface without
   small handles; a characteristic below 0 means a handle (or several pinches) inside: such
   vertices are *bad*.
3. **Cut and close.** The faces at the bad vertices are taken out; when the genus of what is
   left (its loops counted as capped) is lower, the loops that leaves are closed by
   `delaunay_patches` (faces of the samples' Delaunay triangulation chosen by a
   minimum cut, each loop closed by a disk, nothing crossing). If that leaves handles, the
   zone grows by one ring and the cut runs once more.
4. **Accept** only when the total genus went down and neither a boundary edge nor a component
   was added; otherwise the mesh is returned unchanged, and the handles a cut would have
   removed (the drop of the capped genus at the first cut that had one) are reported as left.

`filter_crust` runs it after the hole patches (step 10).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..delaunay import require_native
from ..quality import mesh_topology
from ._delaunay_patches import delaunay_patches

logger = logging.getLogger(__name__)

__all__ = ["HandleRepair", "remove_small_handles"]

#: Rings around a vertex whose faces must form a disk.
RINGS = 2
#: Cuts tried, the zone one ring wider each time.
_ATTEMPTS = 2


@dataclass(frozen=True)
class HandleRepair:
    """What `remove_small_handles` changed.

    Attributes
    ----------
    keep : (F,) ndarray of bool
        Input faces still in the mesh.
    faces : (P, 3) ndarray of int64
        New faces (Delaunay patches), oriented like the mesh.
    n_handles : int
        Handles removed (the drop of the total genus); 0 when nothing changed.
    n_bad_vertices : int
        Vertices whose neighbourhood was not a disk.
    n_left : int
        Handles found but not removed (no cut's disks closed them); 0 when some were removed.
    """

    keep: np.ndarray
    faces: np.ndarray
    n_handles: int
    n_bad_vertices: int
    n_left: int = 0


def remove_small_handles(points: np.ndarray, faces: np.ndarray, candidates: np.ndarray, *,
                         max_edges: int) -> HandleRepair:
    """Cut out the handles a few sample spacings wide and close the cuts with disks.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        The samples.
    faces : (F, 3) ndarray of int64
        An oriented manifold mesh on `points` (outward), its faces Delaunay faces of the
        samples (the filtered crust or cocone, with its hole patches).
    candidates : (K, 3) ndarray of int64
        The candidate triangles the mesh was chosen from (the preferred patch faces).
    max_edges : int
        Longest boundary loop closed by a Delaunay patch, in edges.

    Returns
    -------
    HandleRepair

    Notes
    -----
    On a mesh without folds (every smooth, well-sampled surface) the cost is one pass over the
    faces. See the module notes for the steps.
    """
    n = len(points)
    unchanged = HandleRepair(np.ones(len(faces), dtype=bool), np.empty((0, 3), np.int64), 0, 0)
    if len(faces) == 0:
        return unchanged
    native = require_native("remove_small_handles")
    seeds = np.asarray(native.fold_vertices(np.ascontiguousarray(points, dtype=np.float64),
                                            np.ascontiguousarray(faces, dtype=np.int64)))
    if not len(seeds):
        return unchanged
    adjacency = _vertex_adjacency(faces, n)
    near = _within_rings(adjacency, seeds, RINGS)
    chi = _local_euler(faces, n, adjacency, near, RINGS)
    bad = near[chi < 0]
    if not len(bad):
        return unchanged
    before = mesh_topology(faces, n)
    if before.genus is None or before.genus == 0:
        return HandleRepair(unchanged.keep, unchanged.faces, 0, len(bad))
    zone, found = bad, 0
    for attempt in range(_ATTEMPTS):
        cut = ~np.isin(faces, zone).any(axis=1)
        capped = mesh_topology(faces[cut], n).genus  # the genus with every cut loop capped
        if capped is None or capped >= before.genus:
            zone = _within_rings(adjacency, zone, 1)
            continue  # the zone holds no handle (a pinch at its rim): no cut can help
        found = found or before.genus - capped
        opened = np.zeros(n, dtype=bool)
        opened[faces[~cut].ravel()] = True
        closing = delaunay_patches(points, faces[cut], candidates, max_edges=max_edges,
                                   near=opened)
        keep = cut.copy()
        keep[cut] = closing.keep
        after = mesh_topology(np.concatenate([faces[keep], closing.faces]), n)
        if (after.genus is not None and after.genus < before.genus
                and after.n_boundary_edges <= before.n_boundary_edges
                and after.n_components <= before.n_components):
            logger.info("remove_small_handles: %d handles removed at %d vertices (cut %d)",
                        before.genus - after.genus, len(bad), attempt)
            return HandleRepair(keep, closing.faces, before.genus - after.genus, len(bad))
        zone = _within_rings(adjacency, zone, 1)
    logger.info("remove_small_handles: %d vertices in no disk, no cut removed a handle (%d found)",
                len(bad), found)
    return HandleRepair(unchanged.keep, unchanged.faces, 0, len(bad), found)


def _vertex_adjacency(faces: np.ndarray, n: int) -> sp.csr_matrix:
    """(N, N) bool: vertices sharing an edge, and each vertex with itself."""
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    rows = np.concatenate([e[:, 0], e[:, 1], np.arange(n)])
    cols = np.concatenate([e[:, 1], e[:, 0], np.arange(n)])
    return sp.csr_matrix((np.ones(len(rows), dtype=bool), (rows, cols)), shape=(n, n))


def _within_rings(adjacency: sp.csr_matrix, vertices: np.ndarray, rings: int) -> np.ndarray:
    """Sorted vertices within `rings` edges of `vertices`."""
    mask = np.zeros(adjacency.shape[0], dtype=bool)
    mask[vertices] = True
    for _ in range(rings):
        mask = (adjacency @ mask.astype(np.int32)) > 0
    return np.flatnonzero(mask)


def _local_euler(faces: np.ndarray, n: int, adjacency: sp.csr_matrix, centres: np.ndarray,
                 rings: int) -> np.ndarray:
    """(C,) Euler characteristic of the faces within `rings` rings of each of `centres`.

    The complex of the faces whose three vertices all lie within `rings` edges of the centre
    (V - E + F over those faces, their edges and their vertices).
    """
    reach = sp.csr_matrix((np.ones(len(centres), dtype=np.int32),
                           (np.arange(len(centres)), centres)), shape=(len(centres), n))
    for _ in range(rings):
        reach = ((reach @ adjacency) > 0).astype(np.int32)
    # Only the faces some centre reaches matter.
    touched = np.zeros(n, dtype=bool)
    touched[reach.indices] = True
    rows = np.flatnonzero(touched[faces].all(axis=1))
    if not len(rows):
        return np.zeros(len(centres), dtype=np.int64)
    reach = reach.tocsc()
    local = faces[rows]
    inside = (reach[:, local[:, 0]].multiply(reach[:, local[:, 1]])
              .multiply(reach[:, local[:, 2]])).tocsr()  # (C, F') face within reach
    edges = np.concatenate([local[:, [0, 1]], local[:, [1, 2]], local[:, [2, 0]]])
    edges.sort(axis=1)
    _, edge_id = np.unique(edges[:, 0] * n + edges[:, 1], return_inverse=True)
    m = len(local)
    face_edge = sp.csr_matrix((np.ones(3 * m, dtype=np.int8),
                               (np.tile(np.arange(m), 3), edge_id.ravel())),
                              shape=(m, int(edge_id.max()) + 1))
    face_vertex = sp.csr_matrix((np.ones(3 * m, dtype=np.int8),
                                 (np.repeat(np.arange(m), 3), local.ravel())), shape=(m, n))
    n_faces = np.asarray(inside.sum(axis=1)).ravel()
    n_edges = np.diff((inside @ face_edge).tocsr().indptr)
    n_vertices = np.diff((inside @ face_vertex).tocsr().indptr)
    return n_vertices - n_edges + n_faces
