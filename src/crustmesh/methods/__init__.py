"""Surface reconstruction methods of the crust family."""

from ._api import HOLES, METHODS, finish_surface, reconstruct
from ._auto import Choice, choose
from ._cocone import COCONE_ANGLE_DEG, cocone_triangles
from ._crust import crust_triangles

__all__ = ["COCONE_ANGLE_DEG", "HOLES", "METHODS", "Choice", "choose", "cocone_triangles",
           "crust_triangles", "finish_surface", "reconstruct"]
