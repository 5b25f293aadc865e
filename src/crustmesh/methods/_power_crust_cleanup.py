"""Clean-up of the power crust's polygons into triangles other tools accept.

The power crust's faces are polygons of the power diagram. Nearly degenerate regular cells give
power vertices that coincide up to rounding, and fanning each polygon from one vertex turns them
into zero-area faces and needles. `clean_power_crust` (native, ``cpp/power_crust_cleanup.cpp``)
contracts the polygon edges shorter than a small fraction of the sample spacing, triangulates
each polygon for its largest smallest angle, then repairs the faces that keep an angle below
``min_angle_deg`` by edge collapses and flips that keep the link condition (the topology), turn no
face over and make no face cross another in its neighbourhood. It can also decimate the result
to a vertex count (CGAL's Surface_mesh_simplification, Lindstrom-Turk). Last, the pairs of
crossing faces left (CGAL's self_intersections over the whole mesh: a merge can fold two polygons
onto each other, and a polygon with a power vertex placed by hand is not planar, so its triangles
can cross its neighbours') are resolved by flips, collapses and vertex moves checked against the
whole mesh.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..delaunay import require_native

__all__ = ["MERGE_FRACTION", "MOVE_FRACTION", "CleanedCrust", "clean_power_crust",
           "sample_spacing"]

#: Polygon edges shorter than this times the sample spacing are contracted.
MERGE_FRACTION = 1e-3
#: A repair collapses edges up to, and a flip moves the surface by at most, this times the
#: spacing.
MOVE_FRACTION = 0.25


@dataclass(frozen=True, eq=False)
class CleanedCrust:
    """The cleaned triangle mesh.

    Attributes
    ----------
    vertices : (V, 3) ndarray of float64
    faces : (F, 3) ndarray of int64
        Oriented as the input polygons.
    face_polygon : (F,) ndarray of int64
        The input polygon each triangle lies in (or, after a collapse or decimation, came from).
    counts : dict of str to int
        ``merged`` vertices, ``dropped_polygons`` (merged into an edge or a point),
        ``kept_apart`` (short-edge vertices left unmerged because merging would change the
        topology), ``centre_fans`` (polygons fanned from an added centre vertex), repair
        ``collapses`` and ``flips``, ``decimated`` vertices, ``bad_left`` (faces still below
        the angle threshold), ``untangled`` (the flips, collapses and vertex moves that
        resolved crossing faces) and ``crossings_left`` (pairs of crossing faces none could
        resolve).
    timings : dict of str to float
        Seconds per native stage.
    """

    vertices: np.ndarray
    faces: np.ndarray
    face_polygon: np.ndarray
    counts: dict[str, int] = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=dict)


def sample_spacing(points: np.ndarray) -> float:
    """Return the median distance from a sample to its nearest other sample.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        Distinct samples, N >= 2.

    Returns
    -------
    float
        In the samples' units.

    Examples
    --------
    >>> sample_spacing(np.array([[0.0, 0, 0], [1, 0, 0], [3, 0, 0]]))
    1.0
    """
    from scipy.spatial import cKDTree

    from .._spatial import query_in_order

    distance, _ = query_in_order(cKDTree(points), points, k=2)
    return float(np.median(distance[:, 1]))


def clean_power_crust(
    vertices: np.ndarray,
    polygon_offsets: np.ndarray,
    polygon_vertices: np.ndarray,
    spacing: float,
    *,
    min_angle_deg: float = 1.0,
    target_vertices: int = 0,
) -> CleanedCrust:
    """Triangulate and clean a closed, oriented mesh of convex planar polygons.

    Parameters
    ----------
    vertices : (V, 3) ndarray of float64
        Polygon corners (the power-diagram vertices).
    polygon_offsets : (Q + 1,) ndarray of int64
        Polygon i is ``polygon_vertices[polygon_offsets[i]:polygon_offsets[i + 1]]``,
        counterclockwise seen from outside.
    polygon_vertices : (C,) ndarray of int64
        Rows of `vertices`.
    spacing : float
        The sample spacing (`sample_spacing`), in the vertices' units: edges shorter than
        ``MERGE_FRACTION * spacing`` are contracted, repairs move the surface by at most
        ``MOVE_FRACTION * spacing``.
    min_angle_deg : float
        Faces with a smaller angle, in degrees, are repaired. Default: 1.
    target_vertices : int
        Decimate to about this many vertices (0: no decimation). Default: 0.

    Returns
    -------
    CleanedCrust
        A closed oriented 2-manifold with the input's Euler characteristic and, unless
        ``counts["crossings_left"]`` says otherwise, no pair of crossing faces.

    Raises
    ------
    ValueError
        Non-finite vertices, offsets or indices out of range, a polygon of fewer than 3
        corners.

    Examples
    --------
    >>> cube = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], float)
    >>> quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    >>> offsets = np.arange(0, 25, 4, dtype=np.int64)
    >>> cleaned = clean_power_crust(cube, offsets, np.array(quads).ravel(), 1.0)
    >>> cleaned.faces.shape, cleaned.counts["merged"]
    ((12, 3), 0)
    """
    native = require_native("the power crust's clean-up")
    raw = native.clean_power_crust(
        np.ascontiguousarray(vertices, dtype=np.float64),
        np.ascontiguousarray(polygon_offsets, dtype=np.int64),
        np.ascontiguousarray(polygon_vertices, dtype=np.int64),
        MERGE_FRACTION * spacing, float(min_angle_deg), MOVE_FRACTION * spacing,
        int(target_vertices),
    )
    return CleanedCrust(raw["vertices"], raw["faces"], raw["face_polygon"],
                        dict(raw["counts"]), dict(raw["timings"]))
