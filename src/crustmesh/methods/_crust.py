"""The Crust: Delaunay triangles of samples and poles whose three vertices are samples."""

from __future__ import annotations

import numpy as np

from .._rows import lexsorted_rows
from ..delaunay import Triangulation, native_module, use_parallel
from ..poles import Poles, merge_poles

#: Default `merge_tolerance` of the crust: on the analytic shapes and the shared data it adds
#: about 0.1% candidate triangles and removes none, and the filtered meshes keep their topology.
CRUST_MERGE_TOLERANCE = 0.1


def crust_triangles(
    triangulation: Triangulation,
    poles: Poles,
    pole_tetrahedra: np.ndarray,
    merge_tolerance: float = CRUST_MERGE_TOLERANCE,
) -> tuple[np.ndarray, int]:
    """Triangles of Delaunay(samples ∪ poles) whose three vertices are samples.

    Parameters
    ----------
    triangulation : Triangulation
        Delaunay triangulation of the samples (its backend is used again here).
    poles : Poles
        The samples' poles.
    pole_tetrahedra : (P,) ndarray of int64
        Sorted distinct tetrahedra whose circumcentres are the finite poles to add.
    merge_tolerance : float
        Poles within ``merge_tolerance * lfs`` of a larger kept pole are left out, lfs being
        the smallest polar radius of the samples claiming the pole (`merge_poles`). Leaving
        poles out can only add candidate triangles: every empty ball of the full crust stays
        empty. 0 keeps every pole (the original algorithm).

    Returns
    -------
    faces : (K, 3) ndarray of int64
        Triangles as rows of the input points, each listed once, vertices ascending, rows in
        lexicographic order.
    n_poles : int
        Poles inserted into the second triangulation, after merging.

    Notes
    -----
    Poles farther than two bounding-box diagonals from the box's centre (circumcentres of
    nearly flat hull tetrahedra) are moved toward a vertex of their tetrahedron until they are
    that far: the shrunken ball lies inside the original empty ball, so it is still empty of
    samples, and the second triangulation keeps a sane numerical range. With CGAL the second
    triangulation (up to 3N points) lives only in native code; only the kept triangles cross
    into Python. Merged duplicates are left out.
    """
    vm = triangulation.vertex_map
    samples = np.flatnonzero(vm == np.arange(len(vm)))
    table = poles.pole_table(pole_tetrahedra)
    centres = _bounded_poles(triangulation.points, table.centres, table.anchors)
    if merge_tolerance > 0 and len(centres):
        keeper = merge_poles(centres, table.radii, merge_tolerance * table.feature_sizes)
        centres = centres[keeper == np.arange(len(keeper))]
    combined = np.concatenate([triangulation.points[samples], centres])
    if triangulation.backend == "cgal":
        local = native_module().sample_triangles(combined, len(samples), use_parallel())
    else:
        local = _scipy_sample_triangles(combined, len(samples))
    faces = np.sort(samples[local], axis=1)
    # Rows in lexicographic order: the triangulation's own order can change from call to call
    # within one process, and the filter breaks its ties by position.
    faces = lexsorted_rows(faces)
    return faces, len(centres)


def _bounded_poles(pts: np.ndarray, centres: np.ndarray, anchors: np.ndarray) -> np.ndarray:
    """Poles (P, 3) farther than two diagonals from the box centre moved toward their sample."""
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    middle, limit = (lo + hi) / 2, 2.0 * np.linalg.norm(hi - lo)
    poles = centres.copy()
    far = np.linalg.norm(poles - middle, axis=1) > limit
    if far.any():
        anchor = pts[anchors[far]]
        ray = poles[far] - anchor
        # Solve |anchor + t * ray - middle| = limit for t in (0, 1).
        rel = anchor - middle
        a = np.einsum("ij,ij->i", ray, ray)
        b = 2 * np.einsum("ij,ij->i", ray, rel)
        c = np.einsum("ij,ij->i", rel, rel) - limit**2
        t = (-b + np.sqrt(b * b - 4 * a * c)) / (2 * a)
        poles[far] = anchor + t[:, None] * ray
    return poles


def _scipy_sample_triangles(points: np.ndarray, n_samples: int) -> np.ndarray:
    from scipy.spatial import Delaunay

    simplices = Delaunay(points).simplices
    faces = np.concatenate(
        [
            simplices[:, [1, 2, 3]],
            simplices[:, [0, 2, 3]],
            simplices[:, [0, 1, 3]],
            simplices[:, [0, 1, 2]],
        ]
    )
    faces = faces[(faces < n_samples).all(axis=1)]
    return np.unique(np.sort(faces, axis=1), axis=0).astype(np.int64)
