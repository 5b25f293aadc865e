"""Per-triangle shape measures: angles, aspect ratio, radius ratio, area."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_faces, as_points

__all__ = ["ZERO_AREA_RTOL", "face_quality", "face_normals"]

#: A face counts as zero-area when its area is at most this times its longest edge squared.
ZERO_AREA_RTOL = 1e-12


def face_normals(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return unit face normals and areas (validated arrays in, no checks here).

    Returns
    -------
    normals : (K, 3) ndarray of float64
        Right-handed unit normals; zero rows for zero-area faces.
    areas : (K,) ndarray of float64
    """
    a, b, c = vertices[faces[:, 0]], vertices[faces[:, 1]], vertices[faces[:, 2]]
    cross = np.cross(b - a, c - a)
    twice = np.linalg.norm(cross, axis=1)
    normals = np.zeros_like(cross)
    nz = twice > 0
    normals[nz] = cross[nz] / twice[nz, None]
    return normals, 0.5 * twice


def face_quality(vertices: ArrayLike, faces: ArrayLike) -> dict[str, np.ndarray]:
    """Measure the shape of every triangle.

    Parameters
    ----------
    vertices : (N, 3) array_like of float
        Vertex coordinates.
    faces : (K, 3) array_like of int
        Triangles as rows of vertex indices.

    Returns
    -------
    dict of str to (K,) ndarray
        ``"min_angle_deg"``, ``"max_angle_deg"``
            Smallest and largest interior angle, in degrees (60 for an equilateral triangle).
            NaN when an edge has zero length.
        ``"aspect_ratio"``
            Longest edge / (2 sqrt(3) inradius): 1 for an equilateral triangle, larger otherwise,
            infinite for a zero-area face.
        ``"radius_ratio"``
            2 inradius / circumradius: 1 for an equilateral triangle, in [0, 1], 0 for a
            zero-area face.
        ``"area"``
            Area in squared vertex units.
        ``"zero_area"``
            Boolean: True where the area is at most ``ZERO_AREA_RTOL`` times the longest edge
            squared (this includes faces with a repeated vertex).

        All but ``"zero_area"`` are float64.

    Raises
    ------
    ValueError, TypeError
        If the arrays have the wrong shape or type, or an index is out of range.

    Notes
    -----
    Angles use ``atan2(|u x v|, u . v)``, accurate for very thin triangles too. The inradius is
    2 area / perimeter and the circumradius abc / (4 area).

    Examples
    --------
    >>> import numpy as np
    >>> tri = np.array([[0, 0, 0], [1, 0, 0], [0.5, np.sqrt(3) / 2, 0]])
    >>> q = face_quality(tri, [[0, 1, 2]])
    >>> print(round(q["aspect_ratio"][0], 12), round(q["radius_ratio"][0], 12))
    1.0 1.0
    """
    verts = as_points(vertices, "vertices", min_rows=0)
    tri = as_faces(faces, len(verts))
    p = verts[tri]  # (K, 3, 3)
    e = np.roll(p, -1, axis=1) - p  # e[:, i] = p[i+1] - p[i]
    length = np.linalg.norm(e, axis=2)  # (K, 3): |p1-p0|, |p2-p1|, |p0-p2|
    cross = np.cross(e[:, 0], -e[:, 2])
    twice_area = np.linalg.norm(cross, axis=1)
    area = 0.5 * twice_area
    # Interior angle at vertex i between e[i] (to i+1) and -e[i-1] (to i-1).
    u = e
    v = -np.roll(e, 1, axis=1)
    cr = np.linalg.norm(np.cross(u, v), axis=2)
    dt = np.einsum("kij,kij->ki", u, v)
    with np.errstate(invalid="ignore", divide="ignore"):
        ang = np.degrees(np.arctan2(cr, dt))
        ang[(length == 0) | (np.roll(length, 1, axis=1) == 0)] = np.nan
        longest = length.max(axis=1)
        perimeter = length.sum(axis=1)
        inradius = np.where(perimeter > 0, twice_area / np.where(perimeter > 0, perimeter, 1), 0)
        zero = area <= ZERO_AREA_RTOL * longest**2
        aspect = np.where(zero, np.inf, longest / (2 * np.sqrt(3) * np.where(zero, 1, inradius)))
        circ = np.where(zero, np.inf, length.prod(axis=1) / (2 * np.where(zero, 1, twice_area)))
        radius_ratio = np.where(zero, 0.0, 2 * inradius / np.where(zero, 1, circ))
    has_nan = np.isnan(ang).any(axis=1)
    min_angle = np.where(has_nan, np.nan, np.min(np.where(has_nan[:, None], 0, ang), axis=1))
    max_angle = np.where(has_nan, np.nan, np.max(np.where(has_nan[:, None], 0, ang), axis=1))
    return {
        "min_angle_deg": min_angle,
        "max_angle_deg": max_angle,
        "aspect_ratio": aspect,
        "radius_ratio": np.clip(radius_ratio, 0.0, 1.0),
        "area": area,
        "zero_area": zero,
    }
