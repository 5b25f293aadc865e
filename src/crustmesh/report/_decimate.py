"""Reduce a mesh or a point set for display only (never for metrics)."""

from __future__ import annotations

import numpy as np

__all__ = ["cluster_vertices", "subsample_points"]


def _cluster_once(vertices: np.ndarray, faces: np.ndarray, cell: float):
    lo = vertices.min(axis=0)
    cells = np.floor((vertices - lo) / cell).astype(np.int64)
    dims = cells.max(axis=0) + 1
    key = (cells[:, 0] * dims[1] + cells[:, 1]) * dims[2] + cells[:, 2]
    uniq, label = np.unique(key, return_inverse=True)
    label = label.reshape(-1)
    new_faces = label[faces]
    keep = (
        (new_faces[:, 0] != new_faces[:, 1])
        & (new_faces[:, 1] != new_faces[:, 2])
        & (new_faces[:, 2] != new_faces[:, 0])
    )
    new_faces = new_faces[keep]
    # Drop faces that became duplicates of one another.
    if len(new_faces):
        srt = np.sort(new_faces, axis=1)
        _, first = np.unique(srt, axis=0, return_index=True)
        new_faces = new_faces[np.sort(first)]
    counts = np.bincount(label, minlength=len(uniq)).astype(np.float64)
    centres = (
        np.stack(
            [np.bincount(label, weights=vertices[:, k], minlength=len(uniq)) for k in range(3)], 1
        )
        / counts[:, None]
    )
    return centres, new_faces


def cluster_vertices(
    vertices: np.ndarray, faces: np.ndarray, max_faces: int
) -> tuple[np.ndarray, np.ndarray]:
    """Decimate a mesh for display by vertex clustering on a uniform grid.

    Parameters
    ----------
    vertices : (N, 3) ndarray of float64
    faces : (K, 3) ndarray of int64
    max_faces : int
        Largest number of faces wanted.

    Returns
    -------
    vertices : (M, 3) ndarray of float64
        Cluster centroids (the mean of the vertices in each grid cell).
    faces : (L, 3) ndarray of int64
        The faces whose corners fell in three different cells, L <= max_faces, orientation kept.

    Notes
    -----
    The cell size is searched by bisection (on a log scale) for the finest grid whose result
    fits. Used vertices only; for display: topology is not preserved.
    """
    if len(faces) <= max_faces:
        return vertices, faces
    used = np.unique(faces)
    remap = np.full(len(vertices), -1, np.int64)
    remap[used] = np.arange(len(used))
    verts = vertices[used]
    tri = remap[faces]
    diag = float(np.linalg.norm(np.ptp(verts, axis=0))) or 1.0
    # Start near the expected cell size: area per face of a surface of ~diag^2 extent.
    lo_cell = diag * 1e-6
    hi_cell = diag
    best = _cluster_once(verts, tri, hi_cell)
    for _ in range(14):
        mid = np.sqrt(lo_cell * hi_cell)
        centres, new_faces = _cluster_once(verts, tri, mid)
        if len(new_faces) <= max_faces:
            hi_cell, best = mid, (centres, new_faces)
        else:
            lo_cell = mid
        if len(best[1]) >= 0.8 * max_faces:
            break
    return best


def subsample_points(points: np.ndarray, max_points: int, *, rng: int = 0) -> np.ndarray:
    """Return at most `max_points` rows of `points`, a fixed-seed random subset, in order."""
    if len(points) <= max_points:
        return points
    keep = np.sort(np.random.default_rng(rng).choice(len(points), max_points, replace=False))
    return points[keep]
