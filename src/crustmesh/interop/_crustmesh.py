"""crustmesh's own point containers: `PointCloud` (from `read_points`) and `datasets.Sample`."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import InputTypeError
from ._convert import type_name


def coordinates(obj: Any, name: str) -> np.ndarray:
    """Return the (N, 3) ``points`` of a PointCloud or Sample."""
    points = getattr(obj, "points", None)
    if points is None:
        raise InputTypeError(
            f"{name} must be an (N, 3) array or a point cloud; got {type_name(obj)} (a "
            "crustmesh object without points)"
        )
    return np.asarray(points)


def point_data(obj: Any) -> dict[str, np.ndarray]:
    """Return a PointCloud's ``point_data``, a Sample's outward ``normals`` as "normal"."""
    if hasattr(obj, "point_data"):
        return dict(obj.point_data)
    normals = getattr(obj, "normals", None)
    return {} if normals is None else {"normal": np.asarray(normals, dtype=np.float64)}
