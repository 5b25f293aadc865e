"""Distances between a mesh and a reference: points, another mesh, or an exact distance function."""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.spatial import cKDTree

from .._validation import as_faces, as_points
from ..errors import InputError, InputTypeError
from ._triangles import face_normals

logger = logging.getLogger(__name__)

__all__ = [
    "DistanceReport",
    "closest_point_on_triangles",
    "mesh_distance",
    "point_mesh_distance",
    "sample_surface",
]

_CHUNK = 1 << 18  # candidate pairs evaluated at once
_K_MAX = 256  # beyond this many nearest centroids, scan the whole size class


def _update(
    pts: np.ndarray,
    corners: np.ndarray,
    idx: np.ndarray,
    rows: np.ndarray,
    cols: np.ndarray,
    faces: np.ndarray,
    width: int,
    best: np.ndarray,
    best_face: np.ndarray,
    best_point: np.ndarray,
) -> None:
    """Evaluate candidate pairs exactly and keep each query's best, in place.

    Pair i is query ``idx[rows[i]]`` against face ``faces[i]``; ``cols[i] < width`` is its slot
    in a (len(idx), width) grid used to find each row's minimum.
    """
    if len(rows) == 0:
        return
    q = pts[idx[rows]]
    cp = closest_point_on_triangles(q, corners[faces, 0], corners[faces, 1], corners[faces, 2])
    d = np.linalg.norm(cp - q, axis=1)
    grid = np.full((len(idx), width), np.inf)
    slot = np.full((len(idx), width), -1, np.int64)
    grid[rows, cols] = d
    slot[rows, cols] = np.arange(len(rows))
    j = np.argmin(grid, axis=1)
    row_best = grid[np.arange(len(idx)), j]
    better = row_best < best[idx]
    pick = slot[np.flatnonzero(better), j[better]]
    target = idx[better]
    best[target] = d[pick]
    best_face[target] = faces[pick]
    best_point[target] = cp[pick]


def _scan(
    pts: np.ndarray,
    corners: np.ndarray,
    centroid: np.ndarray,
    radius: np.ndarray,
    members: np.ndarray,
    active: np.ndarray,
    best: np.ndarray,
    best_face: np.ndarray,
    best_point: np.ndarray,
) -> None:
    """Check every triangle of a size class whose lower bound beats the best so far (rare)."""
    block = max(1, _CHUNK // len(members))
    c, r = centroid[members], radius[members]
    for start in range(0, len(active), block):
        idx = active[start : start + block]
        lower = np.linalg.norm(pts[idx, None, :] - c[None, :, :], axis=2) - r[None, :]
        rows, cols = np.nonzero(lower < best[idx, None])
        _update(
            pts, corners, idx, rows, cols, members[cols], len(members), best, best_face, best_point
        )


def sample_surface(
    vertices: ArrayLike, faces: ArrayLike, n: int, *, rng: int | np.random.Generator | None = 0
) -> tuple[np.ndarray, np.ndarray]:
    """Draw points uniformly by area on a triangle mesh.

    Parameters
    ----------
    vertices : (N, 3) array_like of float
        Vertex coordinates.
    faces : (K, 3) array_like of int
        Triangles.
    n : int
        Number of points, >= 0.
    rng : int, numpy.random.Generator or None
        Seed or generator. Default: 0, so the same mesh always gives the same points.

    Returns
    -------
    points : (n, 3) ndarray of float64
    face_index : (n,) ndarray of int64
        The face each point lies on.

    Raises
    ------
    ValueError
        If `n` is negative, or ``n > 0`` and the mesh has no area.
    """
    verts = as_points(vertices, "vertices", min_rows=0)
    tri = as_faces(faces, len(verts))
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
        raise InputError(f"n must be an integer >= 0; got {n!r}")
    gen = np.random.default_rng(rng)
    _, area = face_normals(verts, tri)
    total = float(area.sum())
    if n == 0:
        return np.empty((0, 3)), np.empty(0, np.int64)
    if not total > 0:
        raise InputError(f"cannot sample a mesh with no area ({len(tri)} faces, total area 0)")
    cdf = np.cumsum(area)
    face = np.searchsorted(cdf, gen.random(n) * cdf[-1], side="right")
    face = np.minimum(face, len(tri) - 1).astype(np.int64)
    r1 = np.sqrt(gen.random(n))
    r2 = gen.random(n)
    a, b, c = verts[tri[face, 0]], verts[tri[face, 1]], verts[tri[face, 2]]
    pts = (1 - r1)[:, None] * a + (r1 * (1 - r2))[:, None] * b + (r1 * r2)[:, None] * c
    return pts, face


def _closest_on_segments(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    den = np.einsum("ij,ij->i", ab, ab)
    t = np.einsum("ij,ij->i", p - a, ab) / np.where(den > 0, den, 1.0)
    t = np.clip(np.where(den > 0, t, 0.0), 0.0, 1.0)
    return a + t[:, None] * ab


def closest_point_on_triangles(
    points: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray
) -> np.ndarray:
    """Return the closest point of triangle (a_i, b_i, c_i) to ``points[i]``, row by row.

    Parameters
    ----------
    points, a, b, c : (M, 3) ndarray of float64
        Query points and triangle corners (validated by the caller).

    Returns
    -------
    (M, 3) ndarray of float64

    Notes
    -----
    Classifies each point against the Voronoi regions of the triangle's corners, edges and face
    from dot products (the standard barycentric region test), and projects it accordingly.
    Zero-area triangles, where the face region is empty, take the nearest of their three edges.
    """
    ab, ac = b - a, c - a
    ap = points - a
    d1 = np.einsum("ij,ij->i", ab, ap)
    d2 = np.einsum("ij,ij->i", ac, ap)
    d00 = np.einsum("ij,ij->i", ab, ab)
    d01 = np.einsum("ij,ij->i", ab, ac)
    d11 = np.einsum("ij,ij->i", ac, ac)
    d3, d4 = d1 - d00, d2 - d01  # the same products taken from b
    d5, d6 = d1 - d01, d2 - d11  # and from c
    vc = d1 * d4 - d3 * d2
    vb = d5 * d2 - d1 * d6
    va = d3 * d6 - d5 * d4
    e_bc = (d4 - d3) + (d5 - d6)
    with np.errstate(invalid="ignore", divide="ignore"):
        t_ab = d1 / (d1 - d3)
        t_ac = d2 / (d2 - d6)
        t_bc = (d4 - d3) / e_bc
        den = va + vb + vc
        v_in, w_in = vb / den, vc / den
    conds = [
        (d1 <= 0) & (d2 <= 0),
        (d3 >= 0) & (d4 <= d3),
        (vc <= 0) & (d1 >= 0) & (d3 <= 0),
        (d6 >= 0) & (d5 <= d6),
        (vb <= 0) & (d2 >= 0) & (d6 <= 0),
        (va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0),
    ]
    v = np.select(conds, [0.0, 1.0, t_ab, 0.0, 0.0, 1.0 - t_bc], v_in)
    w = np.select(conds, [0.0, 0.0, 0.0, 1.0, t_ac, t_bc], w_in)
    out = a + v[:, None] * ab + w[:, None] * ac
    # Zero-area triangles: the region test is unreliable, take the nearest edge instead.
    gram = d00 * d11 - d01 * d01
    bad = ~(np.isfinite(v) & np.isfinite(w)) | (gram <= 1e-14 * d00 * d11)
    if bad.any():
        p = points[bad]
        cands = np.stack(
            [
                _closest_on_segments(p, a[bad], b[bad]),
                _closest_on_segments(p, b[bad], c[bad]),
                _closest_on_segments(p, c[bad], a[bad]),
            ],
            axis=1,
        )
        d2s = np.sum((cands - p[:, None, :]) ** 2, axis=2)
        out[bad] = cands[np.arange(len(p)), np.argmin(d2s, axis=1)]
    return out


def point_mesh_distance(
    points: ArrayLike, vertices: ArrayLike, faces: ArrayLike
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Compute the exact distance from points to the surface of a triangle mesh.

    Parameters
    ----------
    points : (M, 3) array_like of float
        Query points.
    vertices : (N, 3) array_like of float
        Mesh vertex coordinates.
    faces : (K, 3) array_like of int
        Triangles, K >= 1.

    Returns
    -------
    distances : (M,) ndarray of float64
        Euclidean distance from each point to its closest point on the mesh, in vertex units.
    face_index : (M,) ndarray of int64
        The face holding that closest point.
    closest : (M, 3) ndarray of float64
        The closest points.

    Raises
    ------
    ValueError
        If the mesh has no faces, or an array has the wrong shape.

    Notes
    -----
    Exact up to rounding, with a KD-tree candidate search: the triangles are grouped by their
    size (the largest distance R from a triangle's centroid to its corners, in power-of-two
    classes) and each group gets a KD-tree of centroids. A triangle whose centroid is at
    distance D from the query is at least D - R away, so querying the k nearest centroids of a
    group, and doubling k while the k-th is closer than the best distance so far plus the group's
    largest R, finds the true closest triangle. Points near the surface (the usual case) need one
    query of 8 centroids per group; a point that sees much of the surface at almost the same
    distance (near the centre of a sphere) falls back, after 256 centroids, to checking every
    triangle of the group whose lower bound beats its best distance.
    """
    pts = as_points(points, "points", min_rows=0)
    verts = as_points(vertices, "vertices", min_rows=0)
    tri = as_faces(faces, len(verts))
    if len(tri) == 0:
        raise InputError("faces must hold at least one triangle to measure distances to")
    m = len(pts)
    corners = verts[tri]  # (K, 3, 3)
    centroid = corners.mean(axis=1)
    radius = np.linalg.norm(corners - centroid[:, None, :], axis=2).max(axis=1)
    positive = radius[radius > 0]
    scale = float(np.median(positive)) if len(positive) else 1.0
    with np.errstate(divide="ignore"):
        size_class = np.clip(np.floor(np.log2(np.maximum(radius, 1e-300) / scale)), -30, 40)
    best = np.full(m, np.inf)
    best_face = np.zeros(m, np.int64)
    best_point = np.zeros((m, 3))
    if m == 0:
        return best, best_face, best_point
    # Start from the nearest corner: an upper bound that lets the first queries skip far faces.
    corner_tree = cKDTree(corners.reshape(-1, 3))
    d0, i0 = corner_tree.query(pts)
    best[:] = d0
    best_face[:] = i0 // 3
    best_point[:] = corners.reshape(-1, 3)[i0]
    # Large triangles first: they are few, and they give good upper bounds early.
    for cls in np.unique(size_class)[::-1]:
        members = np.flatnonzero(size_class == cls)
        tree = cKDTree(centroid[members])
        r_max = float(radius[members].max())
        n_members = len(members)
        active = np.arange(m)
        k = min(8, n_members)
        while len(active):
            still = []
            for start in range(0, len(active), _CHUNK // k):
                idx = active[start : start + _CHUNK // k]
                dk, ik = tree.query(pts[idx], k=k)
                dk = dk.reshape(len(idx), k)
                ik = ik.reshape(len(idx), k)
                rows, cols = np.nonzero(dk <= (best[idx] + r_max)[:, None])
                _update(
                    pts,
                    corners,
                    idx,
                    rows,
                    cols,
                    members[ik[rows, cols]],
                    k,
                    best,
                    best_face,
                    best_point,
                )
                if k < n_members:
                    # Unseen triangles are at least dk[:, -1] - r_max away.
                    still.append(idx[dk[:, -1] - r_max < best[idx]])
            active = np.concatenate(still) if still else np.empty(0, np.int64)
            if k >= _K_MAX and len(active):
                _scan(pts, corners, centroid, radius, members, active, best, best_face, best_point)
                break
            k = min(2 * k, n_members)
    return best, best_face, best_point


def _stats(d: np.ndarray) -> dict[str, float]:
    return {
        "mean": float(np.mean(d)),
        "rms": float(np.sqrt(np.mean(d * d))),
        "median": float(np.median(d)),
        "p95": float(np.percentile(d, 95)),
        "max": float(np.max(d)),
    }


@dataclass(frozen=True, repr=False)
class DistanceReport:
    """Distances between a mesh and a reference, as returned by `mesh_distance`.

    Every distance is in the mesh's units; the ``*_rel`` values are divided by
    `bbox_diagonal`, the diagonal of the reference's bounding box.

    Attributes
    ----------
    reference_kind : {"points", "mesh", "function"}
        What the reference was.
    method : str
        How each direction was measured, in words.
    n_mesh_samples, n_reference_samples : int
        Points measured in each direction (0 when a direction could not be measured).
    mesh_to_reference, reference_to_mesh : dict or None
        ``mean``, ``rms``, ``median``, ``p95`` and ``max`` of the one-sided distances. None for
        the reverse direction of a distance function that cannot be sampled.
    hausdorff : float or None
        Symmetric Hausdorff distance (the larger one-sided maximum).
    chamfer : float or None
        Mean of the two one-sided means.
    normal_consistency : float or None
        Mean ``|cos|`` between the face normal at the mesh samples and the reference's normal at the
        nearest reference point (1 = parallel). None when the reference has no normals.
    bbox_diagonal : float
        The normaliser.
    """

    reference_kind: str
    method: str
    n_mesh_samples: int
    n_reference_samples: int
    mesh_to_reference: dict[str, float]
    reference_to_mesh: dict[str, float] | None
    hausdorff: float | None
    chamfer: float | None
    normal_consistency: float | None
    bbox_diagonal: float

    @property
    def hausdorff_rel(self) -> float | None:
        """Hausdorff distance / bounding-box diagonal."""
        return None if self.hausdorff is None else self.hausdorff / self.bbox_diagonal

    @property
    def chamfer_rel(self) -> float | None:
        """Chamfer distance / bounding-box diagonal."""
        return None if self.chamfer is None else self.chamfer / self.bbox_diagonal

    def _rel(self, stats: dict[str, float] | None) -> dict[str, float] | None:
        if stats is None:
            return None
        return {k: v / self.bbox_diagonal for k, v in stats.items()}

    def as_dict(self) -> dict[str, Any]:
        """Return the report as a JSON-ready dict (absolute and relative values)."""
        return {
            "reference_kind": self.reference_kind,
            "method": self.method,
            "n_mesh_samples": self.n_mesh_samples,
            "n_reference_samples": self.n_reference_samples,
            "bbox_diagonal": self.bbox_diagonal,
            "mesh_to_reference": dict(self.mesh_to_reference),
            "reference_to_mesh": None
            if self.reference_to_mesh is None
            else dict(self.reference_to_mesh),
            "hausdorff": self.hausdorff,
            "chamfer": self.chamfer,
            "normal_consistency": self.normal_consistency,
            "relative": {
                "mesh_to_reference": self._rel(self.mesh_to_reference),
                "reference_to_mesh": self._rel(self.reference_to_mesh),
                "hausdorff": self.hausdorff_rel,
                "chamfer": self.chamfer_rel,
            },
        }

    def rows(self) -> list[tuple[str, str]]:
        """Return (name, formatted value) pairs for tables."""

        def fmt(x: float | None) -> str:
            if x is None:
                return "n/a"
            return f"{x:.4g} ({x / self.bbox_diagonal:.3e} diag)"

        out = [("reference", f"{self.reference_kind}: {self.method}")]
        out.append(("bbox diagonal", f"{self.bbox_diagonal:.6g}"))
        for name, stats, n in (
            ("mesh -> ref", self.mesh_to_reference, self.n_mesh_samples),
            ("ref -> mesh", self.reference_to_mesh, self.n_reference_samples),
        ):
            if stats is None:
                out.append((name, "n/a (the reference cannot be sampled)"))
                continue
            out.append((f"{name} samples", str(n)))
            for key in ("mean", "median", "p95", "max"):
                out.append((f"{name} {key}", fmt(stats[key])))
        out.append(("Hausdorff", fmt(self.hausdorff)))
        out.append(("Chamfer", fmt(self.chamfer)))
        nc = self.normal_consistency
        out.append(("normal consistency", "n/a" if nc is None else f"{nc:.4f}"))
        return out

    def __repr__(self) -> str:
        rows = self.rows()
        width = max(len(k) for k, _ in rows)
        body = "\n".join(f"  {k.rjust(width)}: {v}" for k, v in rows)
        return f"DistanceReport(\n{body}\n)"


def _bbox_diag(points: np.ndarray) -> float:
    if len(points) == 0:
        return 0.0
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


def _unit(v: np.ndarray) -> np.ndarray:
    norm = np.linalg.norm(v, axis=1, keepdims=True)
    return np.divide(v, norm, out=np.zeros_like(v), where=norm > 0)


def _function_normals(reference: Any, points: np.ndarray, diag: float) -> np.ndarray | None:
    """Return unit gradients of ``reference.signed_distance`` at `points` (central differences)."""
    fn = getattr(reference, "signed_distance", None)
    if not callable(fn):
        return None
    h = 1e-6 * (diag if diag > 0 else 1.0)
    grad = np.empty_like(points)
    for axis in range(3):
        step = np.zeros(3)
        step[axis] = h
        grad[:, axis] = (
            np.asarray(fn(points + step), float) - np.asarray(fn(points - step), float)
        ) / (2 * h)
    return _unit(grad)


def _is_mesh(obj: Any) -> bool:
    return hasattr(obj, "vertices") and hasattr(obj, "faces")


def mesh_distance(
    vertices: ArrayLike,
    faces: ArrayLike,
    reference: Any,
    *,
    n_samples: int = 100_000,
    rng: int | np.random.Generator | None = 0,
) -> DistanceReport:
    """Measure how far a mesh is from a reference surface, both ways.

    Parameters
    ----------
    vertices : (N, 3) array_like of float
        Mesh vertex coordinates.
    faces : (K, 3) array_like of int
        Mesh triangles, K >= 1.
    reference : (R, 3) array_like, Mesh, point cloud or distance function
        What to compare with:

        - an (R, 3) array of points, or an object with ``.points`` (and optionally ``.normals``,
          (R, 3)) such as ``crustmesh.io.PointCloud``;
        - a mesh: any object with ``.vertices`` and ``.faces``, such as `crustmesh.Mesh`;
        - an exact distance function: any object with ``.distance(points) -> (M,)`` unsigned
          distances, such as the shapes of ``crustmesh.datasets``. If it also has
          ``.sample(n, rng=...)`` (returning an object with ``.points``) the reverse direction is
          measured too; ``.signed_distance`` gives it normals, and ``.bbox_diagonal()`` or
          ``.bounds()`` its size.
    n_samples : int
        Area-weighted random points drawn on each sampled surface, in addition to its vertices.
        Default: 100 000.
    rng : int, numpy.random.Generator or None
        Seed or generator of the sampler. Default: 0 (repeatable).

    Returns
    -------
    DistanceReport

    Raises
    ------
    ValueError
        If the mesh has no faces or the reference is empty or has the wrong shape.
    TypeError
        If `reference` is none of the above.

    Notes
    -----
    The mesh is represented by its used vertices plus `n_samples` area-weighted points.

    - Mesh to points: distance to the nearest reference point (``scipy.spatial.cKDTree``); this
      overestimates the distance to the surface the points came from by up to their spacing.
    - Anything to a mesh: the exact point-to-triangle distance of `point_mesh_distance`, so
      mesh-to-mesh distances are exact for the sample points; only the sampling limits them
      (a maximum found on samples is a lower bound of the true one, typically within the sample
      spacing squared over the curvature radius).
    - Mesh to a distance function: the function's own (exact) value at the samples.

    The normal consistency uses the area samples only (the vertices have no single face normal).
    When the reference has no size of its own (a distance function without bounds) the mesh's
    bounding-box diagonal normalises the distances.
    """
    verts = as_points(vertices, "vertices", min_rows=0)
    tri = as_faces(faces, len(verts))
    if len(tri) == 0:
        raise InputError("faces must hold at least one triangle to measure distances")
    gen = np.random.default_rng(rng)
    used = np.unique(tri)
    area_pts, area_face = sample_surface(verts, tri, n_samples, rng=gen)
    mesh_pts = np.concatenate([verts[used], area_pts])
    mesh_normals, _ = face_normals(verts, tri)
    sample_normals = mesh_normals[area_face]
    n_vert = len(used)

    ref_normals_at: np.ndarray | None = None
    ref_to_mesh: np.ndarray | None = None
    n_ref = 0
    if hasattr(reference, "distance") and callable(reference.distance) and not _is_mesh(reference):
        kind = "function"
        d_ab = np.asarray(reference.distance(mesh_pts), dtype=np.float64).reshape(-1)
        if len(d_ab) != len(mesh_pts):
            raise InputError(
                f"reference.distance must return one value per point; got {len(d_ab)} "
                f"for {len(mesh_pts)} points"
            )
        diag = None
        if callable(getattr(reference, "bbox_diagonal", None)):
            diag = float(reference.bbox_diagonal())
        elif callable(getattr(reference, "bounds", None)):
            lo, hi = reference.bounds()
            diag = float(np.linalg.norm(np.asarray(hi, float) - np.asarray(lo, float)))
        method = "mesh->ref: exact distance function"
        if callable(getattr(reference, "sample", None)):
            sample = reference.sample(n_samples, rng=gen)
            ref_pts = as_points(getattr(sample, "points", sample), "reference samples")
            ref_to_mesh, _, _ = point_mesh_distance(ref_pts, verts, tri)
            n_ref = len(ref_pts)
            method += "; ref->mesh: exact point-to-triangle from reference samples"
            if diag is None:
                diag = _bbox_diag(ref_pts)
        if diag is None or not diag > 0:
            diag = _bbox_diag(mesh_pts)
        ref_normals_at = _function_normals(reference, area_pts, diag)
    elif _is_mesh(reference):
        kind = "mesh"
        rv = as_points(reference.vertices, "reference.vertices", min_rows=0)
        rf = as_faces(reference.faces, len(rv), "reference.faces")
        if len(rf) == 0:
            raise InputError("reference mesh must have at least one face")
        d_ab, face_ab, _ = point_mesh_distance(mesh_pts, rv, rf)
        r_used = np.unique(rf)
        r_area_pts, _ = sample_surface(rv, rf, n_samples, rng=gen)
        ref_pts = np.concatenate([rv[r_used], r_area_pts])
        ref_to_mesh, _, _ = point_mesh_distance(ref_pts, verts, tri)
        n_ref = len(ref_pts)
        ref_fn, _ = face_normals(rv, rf)
        ref_normals_at = ref_fn[face_ab[n_vert:]]
        diag = _bbox_diag(rv[r_used])
        method = (
            "exact point-to-triangle both ways (KD-tree candidate search), "
            "on vertices + area samples"
        )
    else:
        points_attr = getattr(reference, "points", None)
        normals_attr = getattr(reference, "normals", None) if points_attr is not None else None
        try:
            ref_pts = as_points(reference if points_attr is None else points_attr, "reference")
        except TypeError as exc:
            raise InputTypeError(
                "reference must be an (R, 3) array of points, a mesh (.vertices, .faces), a "
                "point cloud (.points) or an object with .distance(points); "
                f"got {type(reference).__name__}"
            ) from exc
        kind = "points"
        tree = cKDTree(ref_pts)
        d_ab, nearest = tree.query(mesh_pts)
        ref_to_mesh, _, _ = point_mesh_distance(ref_pts, verts, tri)
        n_ref = len(ref_pts)
        if normals_attr is not None:
            rn = np.asarray(normals_attr, dtype=np.float64)
            if rn.shape == ref_pts.shape:
                ref_normals_at = _unit(rn)[nearest[n_vert:]]
        diag = _bbox_diag(ref_pts)
        method = "mesh->ref: nearest reference point (cKDTree); ref->mesh: exact point-to-triangle"
    if not diag > 0:
        diag = _bbox_diag(mesh_pts) or 1.0

    stats_ab = _stats(d_ab)
    stats_ba = _stats(ref_to_mesh) if ref_to_mesh is not None and len(ref_to_mesh) else None
    hausdorff = max(stats_ab["max"], stats_ba["max"]) if stats_ba else None
    chamfer = 0.5 * (stats_ab["mean"] + stats_ba["mean"]) if stats_ba else None
    nc = None
    if ref_normals_at is not None and len(area_pts):
        cosines = np.abs(np.einsum("ij,ij->i", sample_normals, ref_normals_at))
        valid = (np.linalg.norm(sample_normals, axis=1) > 0) & (
            np.linalg.norm(ref_normals_at, axis=1) > 0
        )
        if valid.any():
            nc = float(np.mean(cosines[valid]))
    logger.debug("mesh_distance: %s reference, hausdorff %s", kind, hausdorff)
    return DistanceReport(
        reference_kind=kind,
        method=method,
        n_mesh_samples=len(mesh_pts),
        n_reference_samples=n_ref,
        mesh_to_reference=stats_ab,
        reference_to_mesh=stats_ba,
        hausdorff=hausdorff,
        chamfer=chamfer,
        normal_consistency=nc,
        bbox_diagonal=float(diag),
    )
