"""`mesh_quality` and the `QualityReport` it returns."""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_faces, as_points
from ..delaunay import native_module
from ._distance import DistanceReport, mesh_distance
from ._self_intersections import self_intersections
from ._topology import Topology, mesh_topology
from ._triangles import face_normals, face_quality

logger = logging.getLogger(__name__)

__all__ = ["HISTOGRAM_BINS", "PERCENTILES", "QualityReport", "mesh_quality"]

#: Percentiles reported for each per-face measure (0 and 100 are the minimum and maximum).
PERCENTILES = (0, 1, 5, 50, 95, 99, 100)

#: Fixed histogram bin edges for each per-face measure, so that reports can be compared.
HISTOGRAM_BINS: dict[str, np.ndarray] = {
    "min_angle_deg": np.linspace(0.0, 60.0, 31),
    "max_angle_deg": np.linspace(60.0, 180.0, 31),
    "aspect_ratio": np.array(
        [
            1.0,
            1.05,
            1.1,
            1.2,
            1.3,
            1.5,
            1.75,
            2.0,
            2.5,
            3.0,
            4.0,
            5.0,
            7.5,
            10.0,
            20.0,
            50.0,
            100.0,
            np.inf,
        ]
    ),
    "radius_ratio": np.linspace(0.0, 1.0, 21),
}

_MEASURES = ("min_angle_deg", "max_angle_deg", "aspect_ratio", "radius_ratio")


def _percentile_key(p: float) -> str:
    return {0: "min", 100: "max"}.get(p, f"p{p:g}")


@dataclass(frozen=True, repr=False)
class QualityReport:
    """Quality of a triangle mesh, as returned by `mesh_quality`.

    Attributes
    ----------
    n_vertices, n_faces : int
        Sizes of the arrays measured.
    topology : Topology
        Combinatorial facts (`mesh_topology`).
    area : float
        Total surface area, in squared vertex units.
    volume : float or None
        Signed enclosed volume (positive when the faces are oriented outwards), in cubed vertex
        units; None unless the mesh is watertight and oriented.
    bbox_diagonal : float
        Diagonal of the bounding box of the used vertices.
    n_zero_area_faces : int
        Faces with area at most ``ZERO_AREA_RTOL`` times their longest edge squared.
    triangles : dict
        For each of ``min_angle_deg``, ``max_angle_deg``, ``aspect_ratio``, ``radius_ratio``:
        ``{"percentiles": {"min", "p1", "p5", "p50", "p95", "p99", "max"}, "mean": float,
        "histogram": {"edges": [...], "counts": [...]}}`` over the faces of non-zero area (the
        zero-area faces are counted apart). Empty values are None.
    n_self_intersections : int or None
        Pairs of faces that intersect (`self_intersections`, CGAL); None when the faces are not
        an oriented manifold (the test needs one) or the native module is not built.
    pole_angle_deg : dict or None
        Unoriented angle between each face's normal and the pole vector at each of its corners:
        ``{"median", "p95", "mean", "max", "n"}`` in degrees; None without pole vectors.
    distance : DistanceReport or None
        Distances to the reference; None without one.
    """

    n_vertices: int
    n_faces: int
    topology: Topology
    area: float
    volume: float | None
    bbox_diagonal: float
    n_zero_area_faces: int
    triangles: dict[str, dict[str, Any]]
    n_self_intersections: int | None = None
    pole_angle_deg: dict[str, float] | None = None
    distance: DistanceReport | None = None

    def as_dict(self) -> dict[str, Any]:
        """Return the report as a JSON-ready dict (plain lists, no arrays).

        The topology comes without its per-element arrays (loop vertex lists, non-manifold
        vertices); ``topology.as_dict()`` has them.
        """
        return {
            "n_vertices": self.n_vertices,
            "n_faces": self.n_faces,
            "topology": self.topology.as_dict(include_arrays=False),
            "area": self.area,
            "volume": self.volume,
            "bbox_diagonal": self.bbox_diagonal,
            "n_zero_area_faces": self.n_zero_area_faces,
            "n_self_intersections": self.n_self_intersections,
            "triangles": {
                name: {
                    "percentiles": dict(m["percentiles"]),
                    "mean": m["mean"],
                    "histogram": {
                        "edges": [_json_float(x) for x in m["histogram"]["edges"]],
                        "counts": list(m["histogram"]["counts"]),
                    },
                }
                for name, m in self.triangles.items()
            },
            "pole_angle_deg": None if self.pole_angle_deg is None else dict(self.pole_angle_deg),
            "distance": None if self.distance is None else self.distance.as_dict(),
        }

    def sections(self) -> list[tuple[str, list[tuple[str, str]]]]:
        """Return the table's sections as (title, [(name, formatted value), ...])."""
        t = self.topology

        def yes(x: bool | None) -> str:
            return "n/a" if x is None else ("yes" if x else "no")

        lengths = [len(loop) for loop in t.boundary_loops]
        loops = str(t.n_boundary_loops)
        if lengths:
            loops += (
                f" (edges {', '.join(map(str, lengths[:8]))}{', ...' if len(lengths) > 8 else ''})"
            )
        topo = [
            (
                "vertices",
                f"{self.n_vertices} ({t.n_vertices_used} used, "
                f"{self.n_vertices - t.n_vertices_used} unused)",
            ),
            ("edges", str(t.n_edges)),
            ("faces", str(self.n_faces)),
            ("components", str(t.n_components)),
            ("Euler characteristic", str(t.euler_characteristic)),
            ("genus", "n/a" if t.genus is None else str(t.genus)),
            ("manifold", yes(t.is_manifold)),
            ("watertight", yes(t.is_watertight)),
            ("oriented", yes(t.is_oriented)),
            ("boundary edges", str(t.n_boundary_edges)),
            ("boundary loops", loops),
            ("non-manifold edges", str(t.n_nonmanifold_edges)),
            ("non-manifold vertices", str(t.n_nonmanifold_vertices)),
            ("duplicate faces", str(t.n_duplicate_faces)),
            ("degenerate faces", str(t.n_degenerate_faces)),
        ]
        geom = [
            ("surface area", f"{self.area:.6g}"),
            ("volume", "n/a (not watertight)" if self.volume is None else f"{self.volume:.6g}"),
            ("bbox diagonal", f"{self.bbox_diagonal:.6g}"),
            ("zero-area faces", str(self.n_zero_area_faces)),
            ("self-intersecting face pairs", self._self_intersections_text()),
        ]
        keys = [_percentile_key(p) for p in PERCENTILES]
        tri = [("measure", "  ".join(k.rjust(8) for k in keys))]
        for name, m in self.triangles.items():
            vals = [m["percentiles"][k] for k in keys]
            tri.append(
                (name, "  ".join("n/a".rjust(8) if v is None else f"{v:8.4g}" for v in vals))
            )
        out = [("Topology", topo), ("Geometry", geom), ("Triangle quality", tri)]
        if self.pole_angle_deg is not None:
            pa = self.pole_angle_deg
            out.append(
                (
                    "Normals vs pole vectors (degrees)",
                    [
                        ("median", f"{pa['median']:.3f}"),
                        ("95th percentile", f"{pa['p95']:.3f}"),
                        ("max", f"{pa['max']:.3f}"),
                        ("face corners", str(pa["n"])),
                    ],
                )
            )
        if self.distance is not None:
            out.append(("Distance to reference", self.distance.rows()))
        return out

    def _self_intersections_text(self) -> str:
        if self.n_self_intersections is not None:
            return str(self.n_self_intersections)
        t = self.topology
        if not (t.is_manifold and t.is_oriented):
            return "n/a (not an oriented manifold)"
        return "n/a (native module not built)"

    def to_table(self) -> str:
        """Return the report as an aligned plain-text table."""
        sections = self.sections()
        width = max(len(k) for _, rows in sections for k, _ in rows)
        lines = []
        for title, rows in sections:
            lines.append(title)
            lines.append("-" * len(title))
            lines += [f"  {k.ljust(width)}  {v}" for k, v in rows]
            lines.append("")
        return "\n".join(lines).rstrip() + "\n"

    def __repr__(self) -> str:
        t = self.topology
        parts = [
            f"n_vertices={self.n_vertices}",
            f"n_faces={self.n_faces}",
            f"watertight={t.is_watertight}",
            f"manifold={t.is_manifold}",
            f"genus={t.genus}",
            f"area={self.area:.6g}",
        ]
        if self.volume is not None:
            parts.append(f"volume={self.volume:.6g}")
        if self.n_self_intersections is not None:
            parts.append(f"n_self_intersections={self.n_self_intersections}")
        ma = self.triangles["min_angle_deg"]["percentiles"]["min"]
        if ma is not None:
            parts.append(f"min_angle_deg={ma:.3g}")
        if self.distance is not None and self.distance.hausdorff_rel is not None:
            parts.append(f"hausdorff_rel={self.distance.hausdorff_rel:.3e}")
        return "QualityReport(" + ", ".join(parts) + ")"


def _json_float(x: float) -> float | str:
    return "inf" if np.isinf(x) and x > 0 else float(x)


def _summary(values: np.ndarray, edges: np.ndarray) -> dict[str, Any]:
    finite = values[np.isfinite(values)]
    if len(finite):
        pct = np.percentile(finite, PERCENTILES)
        percentiles = {_percentile_key(p): float(v) for p, v in zip(PERCENTILES, pct, strict=True)}
        mean = float(finite.mean())
    else:
        percentiles = {_percentile_key(p): None for p in PERCENTILES}
        mean = None
    counts, _ = np.histogram(np.clip(finite, edges[0], None), bins=edges)
    return {
        "percentiles": percentiles,
        "mean": mean,
        "histogram": {"edges": edges.tolist(), "counts": [int(c) for c in counts]},
    }


def mesh_quality(
    vertices: ArrayLike,
    faces: ArrayLike,
    *,
    reference: Any = None,
    pole_vectors: ArrayLike | None = None,
    n_samples: int = 100_000,
    rng: int | np.random.Generator | None = 0,
) -> QualityReport:
    """Measure a triangle mesh: topology, area and volume, triangle shape, crossings, distances.

    Parameters
    ----------
    vertices : (N, 3) array_like of float
        Vertex coordinates.
    faces : (K, 3) array_like of int
        Triangles as rows of vertex indices.
    reference : (R, 3) array_like, Mesh, point cloud or distance function, optional
        The true surface to compare with; see `mesh_distance` for what is accepted and how each
        kind is measured. Default: None (no distances).
    pole_vectors : (N, 3) array_like of float, optional
        Unoriented normal estimates per vertex (for example ``p+ - s``); rows of zeros or NaN
        are skipped. Default: None.
    n_samples : int
        Area-weighted surface samples for the distances. Default: 100 000.
    rng : int, numpy.random.Generator or None
        Seed of the surface sampler. Default: 0 (repeatable).

    Returns
    -------
    QualityReport

    Raises
    ------
    ValueError, TypeError
        If an array has the wrong shape or type, or an index is out of range.

    See Also
    --------
    mesh_topology, face_quality, self_intersections, mesh_distance

    Examples
    --------
    >>> import numpy as np
    >>> tetra = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    >>> q = mesh_quality(tetra, [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
    >>> q.topology.is_watertight, round(q.volume, 6)
    (True, 0.166667)
    """
    verts = as_points(vertices, "vertices", min_rows=0)
    tri = as_faces(faces, len(verts))
    topo = mesh_topology(tri, len(verts))
    per_face = face_quality(verts, tri)
    zero = per_face["zero_area"]
    area = float(per_face["area"].sum())
    volume = None
    if topo.is_watertight and topo.is_oriented:
        a, b, c = verts[tri[:, 0]], verts[tri[:, 1]], verts[tri[:, 2]]
        volume = float(np.einsum("ij,ij->", a, np.cross(b - a, c - a)) / 6.0)
    used = np.unique(tri)
    bbox = (
        float(np.linalg.norm(verts[used].max(axis=0) - verts[used].min(axis=0)))
        if len(used)
        else 0.0
    )
    triangles = {name: _summary(per_face[name][~zero], HISTOGRAM_BINS[name]) for name in _MEASURES}
    n_crossing = None
    if topo.is_manifold and topo.is_oriented and native_module() is not None:
        n_crossing = len(self_intersections(verts, tri))
    pole_stats = None
    if pole_vectors is not None:
        pv = np.asarray(pole_vectors, dtype=np.float64)
        if pv.shape != verts.shape:
            raise ValueError(
                f"pole_vectors must have shape {verts.shape} (one per vertex); got {pv.shape}"
            )
        normals, _ = face_normals(verts, tri)
        vec = pv[tri]  # (K, 3, 3)
        length = np.linalg.norm(vec, axis=2)
        ok = np.isfinite(length) & (length > 0) & ~zero[:, None]
        with np.errstate(invalid="ignore", divide="ignore"):
            cos = np.abs(np.einsum("kj,kij->ki", normals, vec)) / length
        angles = np.degrees(np.arccos(np.clip(cos[ok], 0.0, 1.0)))
        if len(angles):
            pole_stats = {
                "median": float(np.median(angles)),
                "p95": float(np.percentile(angles, 95)),
                "mean": float(angles.mean()),
                "max": float(angles.max()),
                "n": int(len(angles)),
            }
    dist = None
    if reference is not None:
        dist = mesh_distance(verts, tri, reference, n_samples=n_samples, rng=rng)
    logger.debug("mesh_quality: %d faces, watertight %s", len(tri), topo.is_watertight)
    return QualityReport(
        n_vertices=len(verts),
        n_faces=len(tri),
        topology=topo,
        area=area,
        volume=volume,
        bbox_diagonal=bbox,
        n_zero_area_faces=int(zero.sum()),
        triangles=triangles,
        n_self_intersections=n_crossing,
        pole_angle_deg=pole_stats,
        distance=dist,
    )
