"""Built-in shapes with known answers: sphere, torus and trefoil-knot tube, unions of boxes."""

from ._box_union import box_union
from ._shapes import (
    SHAPES,
    KnotTube,
    Sample,
    Shape,
    Sphere,
    Torus,
    knot,
    shape_by_name,
    sphere,
    torus,
)

__all__ = [
    "SHAPES",
    "KnotTube",
    "Sample",
    "Shape",
    "Sphere",
    "Torus",
    "box_union",
    "knot",
    "shape_by_name",
    "sphere",
    "torus",
]
