"""Voronoi poles of surface samples: medial-axis estimates and normal directions."""

from ._poles import Poles, compute_poles
from ._voronoi import circumcentres

__all__ = ["Poles", "circumcentres", "compute_poles"]
