"""The cloud's convex hull from its tiles: each core's hull vertices, then one hull of those.

A vertex of the cloud's hull is a vertex of the hull of every subset holding it, so the union of
the cores' hull vertices holds every vertex of the cloud's hull, and the hull of that union is
the cloud's. The cores' hulls run one per tile on the workers; the hull of their union runs once,
on a worker too, and goes to two ``.npy`` files the tiles read slices of: the driver never holds
it (on a torus most samples are hull vertices).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import DegenerateInputError

__all__ = ["HULL_FILES", "cloud_hull", "core_hull_candidates", "hull_pole_vectors"]

#: File names, in the tiles' folder, of the hull vertices' file positions (H,) int64, ascending,
#: and of their pole vectors (H, 3) float64.
HULL_FILES = ("hull-positions.npy", "hull-vectors.npy")


def core_hull_candidates(points_path: str, begin: int, end: int) -> np.ndarray:
    """Return the file positions of a core's points that may lie on the cloud's hull.

    Parameters
    ----------
    points_path : str
        ``.npy`` file of the points (N, 3) float64 in tile order, read memory-mapped.
    begin, end : int
        The core's range of file positions.

    Returns
    -------
    (c,) ndarray of int64
        Positions of the core's hull vertices, ascending; all of the core's positions when its
        points span no 3D hull (fewer than four, or flat).
    """
    from scipy.spatial import ConvexHull, QhullError

    core = np.asarray(np.load(points_path, mmap_mode="r")[begin:end])
    try:
        vertices = ConvexHull(core).vertices
    except QhullError:
        return np.arange(begin, end, dtype=np.int64)
    return begin + np.sort(vertices).astype(np.int64)


def cloud_hull(points_path: str, folder: str, *candidates: np.ndarray) -> int:
    """Compute the cloud's convex hull from the cores' candidates and write it to `folder`.

    Parameters
    ----------
    points_path : str
        ``.npy`` file of the points (N, 3) float64 in tile order.
    folder : str
        Where the `HULL_FILES` go.
    *candidates : (c,) ndarray of int64
        Each core's `core_hull_candidates`.

    Returns
    -------
    int
        Vertices H of the hull.

    Raises
    ------
    DegenerateInputError
        If the points have no 3D hull (all coplanar or collinear).
    """
    from scipy.spatial import ConvexHull, QhullError

    points = np.load(points_path, mmap_mode="r")
    union = np.concatenate(candidates) if candidates else np.empty(0, dtype=np.int64)
    chosen = np.asarray(points[union])
    try:
        hull = ConvexHull(chosen)
    except QhullError as exc:
        raise DegenerateInputError(
            "the points have no 3D convex hull (all coplanar or collinear)") from exc
    positions = np.sort(union[hull.vertices])
    facets = np.sort(union[hull.simplices], axis=1)
    vectors = hull_pole_vectors(chosen[hull.vertices].mean(axis=0), positions,
                                points[facets.ravel()].reshape(-1, 3, 3), facets)
    for name, values in zip(HULL_FILES, (positions, vectors), strict=True):
        final = Path(folder) / name
        partial = final.with_name(final.stem + ".partial.npy")
        np.save(partial, values)
        partial.replace(final)
    return len(positions)


def hull_pole_vectors(inside: np.ndarray, vertices: np.ndarray, corners: np.ndarray,
                      facets: np.ndarray) -> np.ndarray:
    """(H, 3) the whole run's pole vectors of the hull's vertices.

    The unit sum of the unit outer normals of the hull triangles around each, as the pole kernel
    computes it (a vertex's cell is unbounded there, and p+ is at infinity).

    Parameters
    ----------
    inside : (3,) ndarray of float64
        A point inside the hull (the outer side of a triangle is away from it).
    vertices : (H,) ndarray of int64
        The hull's vertices (any ids), ascending.
    corners : (F, 3, 3) ndarray of float64
        The hull triangles' corners, in the order of `facets`.
    facets : (F, 3) ndarray of int64
        The hull triangles as vertex ids.
    """
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    normal = np.cross(b - a, c - a)
    inward = np.einsum("ij,ij->i", normal, inside - a) > 0
    normal[inward] *= -1.0
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    total = np.zeros((len(vertices), 3))
    slot = np.searchsorted(vertices, facets)
    for k in range(3):
        np.add.at(total, slot[:, k], normal)
    return total / np.linalg.norm(total, axis=1, keepdims=True)
