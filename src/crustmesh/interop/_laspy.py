"""laspy ``LasData``: the scaled and offset x, y, z and every other dimension."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import InputTypeError
from ._convert import group_fields, type_name

#: The raw (unscaled integer) coordinates; x, y, z are their scaled values.
_RAW = ("X", "Y", "Z")


def _dimensions(obj: Any, name: str) -> list[str]:
    fmt = getattr(obj, "point_format", None)
    if fmt is None:
        raise InputTypeError(f"{name}: {type_name(obj)} has no point_format; expected LasData")
    return list(fmt.dimension_names)


def coordinates(obj: Any, name: str) -> np.ndarray:
    """(N, 3) float64 scaled x, y, z."""
    _dimensions(obj, name)
    with np.errstate(over="ignore", invalid="ignore"):  # a corrupt scale: validation says so
        return np.column_stack([np.asarray(obj.x), np.asarray(obj.y), np.asarray(obj.z)])


def point_data(obj: Any) -> dict[str, np.ndarray]:
    """Every dimension but X, Y, Z under its laspy name; red, green, blue as uint8 "color"."""
    fields = {n: np.asarray(obj[n]) for n in _dimensions(obj, "points") if n not in _RAW}
    return group_fields(fields)
