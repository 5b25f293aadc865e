"""trimesh: ``PointCloud`` and ``Trimesh``."""

from __future__ import annotations

from typing import Any

import numpy as np

from .._mesh import Mesh
from ..errors import InputTypeError
from ._convert import color_to_uint8, group_fields, require, type_name, vertex_field

__all__ = ["from_trimesh", "to_trimesh"]


def coordinates(obj: Any, name: str) -> np.ndarray:
    """(N, 3) vertices of a PointCloud or Trimesh."""
    vertices = getattr(obj, "vertices", None)
    if vertices is None:
        raise InputTypeError(f"{name}: {type_name(obj)} has no vertices (expected a trimesh "
                             "PointCloud or Trimesh)")
    return np.asarray(vertices)


def point_data(obj: Any) -> dict[str, np.ndarray]:
    """Vertex colours as ``"color"`` (N, 4) uint8, stored vertex normals, vertex_attributes."""
    n = len(coordinates(obj, "points"))
    fields = {str(k): np.asarray(v) for k, v in (getattr(obj, "vertex_attributes", None)
                                                 or {}).items() if len(v) == n}
    visual = getattr(obj, "visual", None)
    data = group_fields({k: v for k, v in fields.items() if k != "color"})
    if getattr(visual, "kind", None) == "vertex":
        data["color"] = np.ascontiguousarray(color_to_uint8(visual.vertex_colors))
    # Normals only where the object holds them (loaded or assigned): trimesh computes them from
    # the faces on request, and that is no data of the source's.
    cache = getattr(obj, "_cache", None)
    if cache is not None and "vertex_normals" in cache:
        data["normal"] = np.array(obj.vertex_normals, dtype=np.float64)
    return data


def from_trimesh(obj: Any) -> Mesh:
    """Return a ``trimesh.Trimesh`` as a crustmesh `Mesh`.

    Parameters
    ----------
    obj : trimesh.Trimesh
        The mesh.

    Returns
    -------
    Mesh
        Its vertices (N, 3) and faces (K, 3); vertex colours as ``vertex_data["color"]``
        (N, 4) uint8, vertex normals (where the mesh holds them rather than computing them) as
        ``vertex_data["normal"]``, ``vertex_attributes`` and ``face_attributes`` under their
        names.

    Raises
    ------
    InputTypeError
        If `obj` is not a Trimesh.
    """
    if not hasattr(obj, "faces") or type(obj).__name__ != "Trimesh":
        raise InputTypeError(
            f"from_trimesh needs a trimesh.Trimesh; got {type_name(obj)} (a point cloud goes "
            "to crustmesh.reconstruct)"
        )
    faces = np.asarray(obj.faces, dtype=np.int64).reshape(-1, 3)
    face_data = {str(k): np.asarray(v) for k, v in obj.face_attributes.items()
                 if len(v) == len(faces)}
    return Mesh(coordinates(obj, "from_trimesh"), faces, vertex_data=point_data(obj),
                face_data=face_data)


def to_trimesh(mesh: Mesh) -> Any:
    """Return `mesh` as a ``trimesh.Trimesh``, vertices and face order kept (``process=False``).

    Parameters
    ----------
    mesh : Mesh
        The mesh; ``vertex_data["normal"]`` becomes the vertex normals,
        ``vertex_data["color"]`` (N, 3 or 4) the vertex colours, the other ``vertex_data`` and
        ``face_data`` entries ``vertex_attributes`` and ``face_attributes``. The edges have no
        place in a Trimesh and are left out.

    Returns
    -------
    trimesh.Trimesh

    Raises
    ------
    BackendUnavailableError
        If trimesh is not installed (``pip install 'crustmesh[interop]'``).
    """
    trimesh = require("trimesh", "Mesh.to_trimesh")
    normal, color = vertex_field(mesh, "normal", (3,)), vertex_field(mesh, "color", (3, 4))
    others = {k: v for k, v in mesh.vertex_data.items() if k not in ("normal", "color")}
    return trimesh.Trimesh(
        vertices=mesh.vertices, faces=mesh.faces, vertex_normals=normal,
        vertex_colors=None if color is None else color_to_uint8(color),
        vertex_attributes=others, face_attributes=dict(mesh.face_data), process=False,
    )
