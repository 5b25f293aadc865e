"""Built-in analytic shapes with known answers: sphere, torus and trefoil-knot tube."""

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
    "knot",
    "shape_by_name",
    "sphere",
    "torus",
]
