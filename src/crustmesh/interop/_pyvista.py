"""PyVista: ``PolyData`` (and, for points, any data set with ``points``)."""

from __future__ import annotations

from typing import Any

import numpy as np

from .._mesh import Mesh
from ..errors import InputError, InputTypeError
from ._convert import color_to_uint8, require, type_name

__all__ = ["from_pyvista", "to_pyvista"]

#: PyVista / VTK array names <-> crustmesh's (VTK's active normals are "Normals"; PyVista's
#: readers name PLY colours "RGB" or "RGBA").
_TO_CRUSTMESH = {"Normals": "normal", "RGB": "color", "RGBA": "color"}


def coordinates(obj: Any, name: str) -> np.ndarray:
    """(N, 3) points of the data set."""
    points = getattr(obj, "points", None)
    if points is None:
        raise InputTypeError(f"{name}: {type_name(obj)} has no points")
    return np.asarray(points)


def point_data(obj: Any) -> dict[str, np.ndarray]:
    """Every point array: "Normals" as ``"normal"``, "RGB"/"RGBA" as uint8 ``"color"``."""
    arrays = getattr(obj, "point_data", None) or {}
    data = {}
    for key in arrays.keys():
        values = np.asarray(arrays[key])
        name = _TO_CRUSTMESH.get(key, key)
        if name == "color":
            values = color_to_uint8(values)
        elif name == "normal":
            values = values.astype(np.float64)
        data[name] = np.ascontiguousarray(values)
    return data


def _cells(flat: np.ndarray) -> list[np.ndarray]:
    """VTK's padded cell array ``[n, i0 .. i(n-1), n, ...]`` as one index array per cell."""
    cells, at = [], 0
    while at < len(flat):
        n = int(flat[at])
        cells.append(flat[at + 1: at + 1 + n])
        at += n + 1
    return cells


def from_pyvista(obj: Any) -> Mesh:
    """Return a ``pyvista.PolyData`` as a crustmesh `Mesh`.

    Parameters
    ----------
    obj : pyvista.PolyData
        The surface; polygons and strips are triangulated (fans), polylines become edges.

    Returns
    -------
    Mesh
        Its points (N, 3) and triangles (K, 3); the point arrays as ``vertex_data``
        ("Normals" as ``"normal"``, "RGB"/"RGBA" as ``"color"`` uint8, the others under their
        names) and the cell arrays of an all-triangle surface without lines as ``face_data``.

    Raises
    ------
    InputTypeError
        If `obj` is not a PolyData (an UnstructuredGrid needs ``.extract_surface()`` first).
    """
    if type(obj).__name__ != "PolyData":
        raise InputTypeError(
            f"from_pyvista needs a pyvista.PolyData; got {type_name(obj)} (extract_surface() "
            "gives one)"
        )
    lines = np.asarray(obj.lines)
    segments = [np.column_stack([cell[:-1], cell[1:]]) for cell in _cells(lines) if len(cell) > 1]
    edges = np.concatenate(segments) if segments else np.empty((0, 2), np.int64)
    face_data = {}
    if obj.n_lines == obj.n_verts == obj.n_strips == 0 and obj.is_all_triangles:
        faces = np.asarray(obj.faces).reshape(-1, 4)[:, 1:]
        face_data = {key: np.asarray(obj.cell_data[key]) for key in obj.cell_data.keys()}
    else:
        surface = obj.triangulate()
        faces = np.asarray(surface.faces).reshape(-1, 4)[:, 1:]
    return Mesh(coordinates(obj, "from_pyvista"), faces.astype(np.int64),
                vertex_data=point_data(obj), face_data=face_data, edges=edges.astype(np.int64))


def to_pyvista(mesh: Mesh) -> Any:
    """Return `mesh` as a ``pyvista.PolyData`` with its per-vertex data as point arrays.

    Parameters
    ----------
    mesh : Mesh
        The mesh. Its triangles become polygons and its edges lines; ``vertex_data`` entries
        become point arrays (``"normal"`` as "Normals", the active normals; ``"color"`` as
        "RGB" or "RGBA" uint8, for ``plotter.add_mesh(..., rgb=True)``) and, when the mesh has
        no edges, ``face_data`` entries cell arrays.

    Returns
    -------
    pyvista.PolyData

    Raises
    ------
    BackendUnavailableError
        If PyVista is not installed (``pip install 'crustmesh[interop]'``).
    InputError
        If a ``vertex_data`` entry is not an (N,) or (N, k) array of numbers (VTK arrays are
        one value or one vector per point).
    """
    pv = require("pyvista", "Mesh.to_pyvista")

    def padded(cells: np.ndarray) -> np.ndarray:
        counts = np.full((len(cells), 1), cells.shape[1], dtype=np.int64)
        return np.hstack([counts, cells]).ravel()

    out = pv.PolyData(
        np.ascontiguousarray(mesh.vertices),
        faces=padded(mesh.faces) if len(mesh.faces) else None,
        lines=padded(mesh.edges) if len(mesh.edges) else None,
    )
    for key, raw in mesh.vertex_data.items():
        values = np.asarray(raw)
        if values.ndim not in (1, 2) or values.dtype.kind not in "biuf":
            raise InputError(
                f"vertex_data[{key!r}] must be an (N,) or (N, k) array of numbers for PyVista; "
                f"got shape {values.shape} dtype {values.dtype}"
            )
        if key == "color" and values.ndim == 2 and values.shape[1] in (3, 4):
            out.point_data["RGB" if values.shape[1] == 3 else "RGBA"] = color_to_uint8(values)
        elif key == "normal":
            out.point_data["Normals"] = values
            out.point_data.active_normals_name = "Normals"
        else:
            out.point_data[key] = values
    if not len(mesh.edges):
        for key, values in mesh.face_data.items():
            out.cell_data[key] = np.asarray(values)
    return out
