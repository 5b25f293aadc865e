"""Points and meshes from and to NumPy, Open3D, trimesh, PyVista, pandas and laspy.

Every crustmesh function that takes points accepts, besides an (N, 3) array:

- an Open3D ``geometry.PointCloud`` or ``geometry.TriangleMesh`` (its vertices), or a tensor
  ``t.geometry.PointCloud``;
- a trimesh ``PointCloud`` or ``Trimesh`` (its vertices);
- a PyVista ``PolyData`` (or any PyVista data set with ``points``);
- a laspy ``LasData`` (the scaled and offset x, y, z);
- a pandas ``DataFrame`` with columns x, y, z (any case);
- a crustmesh `PointCloud` (what `crustmesh.read_points` returns).

`point_cloud` also collects what the object holds per point besides coordinates (colours,
normals, intensity, other columns) as ``point_data``, with the names crustmesh's readers use:
``"color"`` (N, 3) or (N, 4) uint8, ``"normal"`` (N, 3) float64, and scalar or vector fields
under their own names. `crustmesh.reconstruct` keeps that data as ``Mesh.vertex_data`` where the
mesh's vertices are the input points.

The object's library is recognised by the module its type comes from, so nothing is imported
for it: the object's library is already loaded. `to_trimesh`, `to_open3d` and `to_pyvista` import
theirs when called and raise `BackendUnavailableError` (an ImportError) with the install hint
``pip install 'crustmesh[interop]'`` when it is missing. `Mesh.to_trimesh` and its siblings
forward here.
"""

from ._convert import coordinates, group_fields, is_foreign, point_cloud, point_data
from ._open3d import from_open3d, to_open3d
from ._pyvista import from_pyvista, to_pyvista
from ._trimesh import from_trimesh, to_trimesh

__all__ = [
    "coordinates",
    "from_open3d",
    "from_pyvista",
    "from_trimesh",
    "group_fields",
    "is_foreign",
    "point_cloud",
    "point_data",
    "to_open3d",
    "to_pyvista",
    "to_trimesh",
]
