"""Surface reconstruction methods of the crust family."""

from ._api import METHODS, finish_surface, reconstruct
from ._cocone import cocone_triangles
from ._crust import crust_triangles

__all__ = ["METHODS", "cocone_triangles", "crust_triangles", "finish_surface", "reconstruct"]
