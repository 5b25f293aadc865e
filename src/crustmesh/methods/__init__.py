"""Surface reconstruction methods of the crust family."""

from ._api import METHODS, reconstruct
from ._crust import crust_triangles

__all__ = ["METHODS", "crust_triangles", "reconstruct"]
