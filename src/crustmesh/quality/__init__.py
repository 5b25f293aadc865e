"""Mesh quality: topology, triangle shape, distances to a reference surface.

Every function takes plain arrays (``vertices`` (N, 3) float, ``faces`` (K, 3) int).

- `mesh_topology`: edges, boundary loops, manifoldness, components, Euler characteristic, genus.
- `face_quality`: per-face angles, aspect ratio, radius ratio and area.
- `self_intersections`: the pairs of faces that cross (CGAL, exact predicates).
- `mesh_distance`, `point_mesh_distance`, `sample_surface`: distances to points, a mesh or an
  exact distance function.
- `mesh_quality`: all of it in one `QualityReport` (``as_dict()``, ``to_table()``).
"""

from ._distance import DistanceReport, mesh_distance, point_mesh_distance, sample_surface
from ._report import HISTOGRAM_BINS, PERCENTILES, QualityReport, mesh_quality
from ._self_intersections import self_intersections
from ._topology import Topology, mesh_topology
from ._triangles import ZERO_AREA_RTOL, face_quality

__all__ = [
    "HISTOGRAM_BINS",
    "PERCENTILES",
    "ZERO_AREA_RTOL",
    "DistanceReport",
    "QualityReport",
    "Topology",
    "face_quality",
    "mesh_distance",
    "mesh_quality",
    "mesh_topology",
    "point_mesh_distance",
    "sample_surface",
    "self_intersections",
]
