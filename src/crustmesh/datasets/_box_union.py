"""A closed polyhedron with known topology: the union of axis-aligned boxes."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def box_union(boxes: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Return the closed, outward triangle mesh of a union of axis-aligned boxes.

    The boxes' coordinates cut space into a grid of cells; the mesh is the faces between the
    cells inside the union and those outside, two triangles per grid square. Boxes that touch
    along a face merge; the genus is that of the union (a square frame of four bars: 1).

    Parameters
    ----------
    boxes : (B, 2, 3) array_like of float
        Each box as its lower and upper corner, ``[(x0, y0, z0), (x1, y1, z1)]``.

    Returns
    -------
    vertices : (V, 3) ndarray of float64
        The grid corners on the surface.
    faces : (F, 3) ndarray of int64
        Triangles, counter-clockwise seen from outside.

    Raises
    ------
    ValueError
        If `boxes` is not (B, 2, 3), or a box is empty or not finite.

    Examples
    --------
    >>> vertices, faces = box_union([[(0, 0, 0), (2, 1, 1)], [(0, 0, 1), (1, 1, 2)]])
    >>> len(vertices), len(faces)
    (16, 28)
    """
    boxes = np.asarray(boxes, dtype=float)
    if boxes.ndim != 3 or boxes.shape[1:] != (2, 3) or len(boxes) == 0:
        raise ValueError(f"boxes must have shape (B, 2, 3) with B >= 1; got {boxes.shape}")
    if not np.isfinite(boxes).all() or (boxes[:, 1] <= boxes[:, 0]).any():
        raise ValueError("every box needs finite corners with lower < upper on each axis")
    axes = [np.unique(boxes[:, :, k]) for k in range(3)]
    mid = np.meshgrid(*[(a[:-1] + a[1:]) / 2 for a in axes], indexing="ij")
    inside = np.zeros(mid[0].shape, dtype=bool)
    for lo, hi in boxes:
        inside |= np.all([(m > lo[k]) & (m < hi[k]) for k, m in enumerate(mid)], axis=0)
    padded = np.pad(inside, 1)
    index: dict[tuple[int, int, int], int] = {}
    vertices: list[list[float]] = []
    faces: list[list[int]] = []

    def vertex(corner) -> int:
        key = tuple(int(c) for c in corner)
        if key not in index:
            index[key] = len(vertices)
            vertices.append([axes[k][key[k]] for k in range(3)])
        return index[key]

    unit = np.eye(3, dtype=int)
    for cell in np.argwhere(inside):
        for d in range(3):
            u, v = unit[(d + 1) % 3], unit[(d + 2) % 3]
            for side in (1, -1):
                if padded[tuple(cell + 1 + side * unit[d])]:
                    continue
                base = cell + (unit[d] if side > 0 else 0)
                quad = [vertex(base), vertex(base + u), vertex(base + u + v), vertex(base + v)]
                if side < 0:
                    quad = quad[::-1]
                faces += [quad[:3], [quad[0], quad[2], quad[3]]]
    return np.array(vertices), np.array(faces, dtype=np.int64)
