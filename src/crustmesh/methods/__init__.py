"""Surface reconstruction methods of the crust family."""

from ._api import HOLES, METHODS, reconstruct
from ._auto import Choice, choose
from ._crust import crust_triangles

__all__ = ["HOLES", "METHODS", "Choice", "choose", "crust_triangles", "reconstruct"]
