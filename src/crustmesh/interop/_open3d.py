"""Open3D: ``geometry.PointCloud`` and ``geometry.TriangleMesh``, and their tensor versions."""

from __future__ import annotations

from typing import Any

import numpy as np

from .._mesh import Mesh
from ..errors import InputTypeError
from ._convert import color_to_float, color_to_uint8, require, type_name, vertex_field

__all__ = ["from_open3d", "to_open3d"]

_KINDS = ("PointCloud", "TriangleMesh")


def _kind(obj: Any, name: str) -> tuple[str, bool]:
    """("PointCloud" or "TriangleMesh", whether it is a tensor geometry)."""
    kind = type(obj).__name__
    if kind not in _KINDS:
        raise InputTypeError(
            f"{name}: {type_name(obj)} is not an Open3D PointCloud or TriangleMesh"
        )
    return kind, ".t." in f"{type(obj).__module__}."


def _numpy(tensor: Any) -> np.ndarray:
    return np.asarray(tensor.cpu().numpy() if hasattr(tensor, "cpu") else tensor.numpy())


def _tensor_map(obj: Any, kind: str) -> Any:
    return obj.point if kind == "PointCloud" else obj.vertex


def coordinates(obj: Any, name: str) -> np.ndarray:
    """(N, 3) points of a point cloud, vertices of a triangle mesh."""
    kind, tensor = _kind(obj, name)
    if tensor:
        return _numpy(_tensor_map(obj, kind)["positions"])
    return np.asarray(obj.points if kind == "PointCloud" else obj.vertices)


def point_data(obj: Any) -> dict[str, np.ndarray]:
    """Colours as uint8 ``"color"``, normals as ``"normal"``; a tensor geometry's other fields."""
    kind, tensor = _kind(obj, "points")
    data: dict[str, np.ndarray] = {}
    if tensor:
        attributes = _tensor_map(obj, kind)
        for key in attributes:
            if key == "positions":
                continue
            values = _numpy(attributes[key])
            if values.ndim == 2 and values.shape[1] == 1:
                values = values[:, 0]
            name = {"colors": "color", "normals": "normal"}.get(key, key)
            data[name] = color_to_uint8(values) if name == "color" else values
        return {key: np.ascontiguousarray(values) for key, values in data.items()}
    if kind == "PointCloud":
        colors = obj.colors if obj.has_colors() else None
        normals = obj.normals if obj.has_normals() else None
    else:
        colors = obj.vertex_colors if obj.has_vertex_colors() else None
        normals = obj.vertex_normals if obj.has_vertex_normals() else None
    if colors is not None:
        data["color"] = color_to_uint8(np.asarray(colors))
    if normals is not None:
        data["normal"] = np.array(normals, dtype=np.float64)
    return data


def from_open3d(obj: Any) -> Mesh:
    """Return an Open3D ``TriangleMesh`` (legacy or tensor) as a crustmesh `Mesh`.

    Parameters
    ----------
    obj : open3d.geometry.TriangleMesh or open3d.t.geometry.TriangleMesh
        The mesh.

    Returns
    -------
    Mesh
        Its vertices (N, 3) and triangles (K, 3); vertex colours as ``vertex_data["color"]``
        (N, 3) uint8, vertex normals as ``vertex_data["normal"]`` (N, 3), and a tensor mesh's
        other vertex attributes under their names.

    Raises
    ------
    InputTypeError
        If `obj` is not an Open3D triangle mesh.
    """
    kind, tensor = _kind(obj, "from_open3d")
    if kind != "TriangleMesh":
        raise InputTypeError(
            f"from_open3d needs an Open3D TriangleMesh; got {type_name(obj)} (a point cloud "
            "goes to crustmesh.reconstruct)"
        )
    faces = _numpy(obj.triangle["indices"]) if tensor else np.asarray(obj.triangles)
    return Mesh(coordinates(obj, "from_open3d"), faces.astype(np.int64),
                vertex_data=point_data(obj))


def to_open3d(mesh: Mesh) -> Any:
    """Return `mesh` as an ``open3d.geometry.TriangleMesh``.

    Parameters
    ----------
    mesh : Mesh
        The mesh; ``vertex_data["normal"]`` (N, 3) becomes the vertex normals and
        ``vertex_data["color"]`` (N, 3 or 4, uint8 or floats in [0, 1]) the vertex colours
        (alpha is dropped: Open3D has none). Other per-vertex data and the edges have no place
        in a legacy TriangleMesh and are left out.

    Returns
    -------
    open3d.geometry.TriangleMesh

    Raises
    ------
    BackendUnavailableError
        If Open3D is not installed (``pip install 'crustmesh[interop]'``).
    """
    o3d = require("open3d", "Mesh.to_open3d")
    vector3d, vector3i = o3d.utility.Vector3dVector, o3d.utility.Vector3iVector
    out = o3d.geometry.TriangleMesh(
        vector3d(np.ascontiguousarray(mesh.vertices, dtype=np.float64)),
        vector3i(np.ascontiguousarray(mesh.faces, dtype=np.int32)),
    )
    normal, color = vertex_field(mesh, "normal", (3,)), vertex_field(mesh, "color", (3, 4))
    if normal is not None:
        out.vertex_normals = vector3d(np.ascontiguousarray(normal, dtype=np.float64))
    if color is not None:
        out.vertex_colors = vector3d(np.ascontiguousarray(color_to_float(color)[:, :3]))
    return out
