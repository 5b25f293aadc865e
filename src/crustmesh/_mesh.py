"""The `Mesh` result: vertices, faces, per-element data and diagnostics."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._diagnostics import Diagnostics
from ._validation import as_faces, as_points
from .errors import InputError


@dataclass(eq=False)
class Mesh:
    """A triangle mesh whose vertices are (usually) the input samples.

    Parameters
    ----------
    vertices : (N, 3) array_like of float
        Vertex coordinates.
    faces : (K, 3) array_like of int
        Triangles as rows of vertex indices, counter-clockwise seen from outside.
    vertex_data : dict of str to (N, ...) ndarray, optional
        Per-vertex values, for example ``"pole_vector"`` (N, 3) or ``"polar_radius"`` (N, 2).
    face_data : dict of str to (K, ...) ndarray, optional
        Per-face values.
    diagnostics : Diagnostics, optional
        What produced the mesh.
    medial_axis : Mesh, optional
        A medial-axis approximation, when the method makes one (the Power Crust's power shape:
        inner poles as vertices with ``vertex_data["radius"]``, triangles joining them, and
        `edges` where the medial axis is a curve, as for tubes).
    edges : (E, 2) array_like of int, optional
        Segments that belong to no face, as rows of vertex indices. Default: none.
    """

    vertices: np.ndarray
    faces: np.ndarray
    vertex_data: dict[str, np.ndarray] = field(default_factory=dict)
    face_data: dict[str, np.ndarray] = field(default_factory=dict)
    diagnostics: Diagnostics | None = None
    medial_axis: Mesh | None = None
    edges: np.ndarray | None = None

    def __post_init__(self) -> None:
        self.vertices = as_points(self.vertices, "vertices", min_rows=0)
        self.faces = as_faces(self.faces, len(self.vertices))
        edges = np.empty((0, 2), np.int64) if self.edges is None else self.edges
        self.edges = as_faces(edges, len(self.vertices), "edges", corners=2)
        for name, values in self.vertex_data.items():
            if len(values) != len(self.vertices):
                raise InputError(
                    f"vertex_data[{name!r}] must have {len(self.vertices)} rows; got {len(values)}"
                )
        for name, values in self.face_data.items():
            if len(values) != len(self.faces):
                raise InputError(
                    f"face_data[{name!r}] must have {len(self.faces)} rows; got {len(values)}"
                )

    @classmethod
    def from_arrays(cls, vertices: ArrayLike, faces: ArrayLike) -> Mesh:
        """Build a mesh from bare arrays."""
        return cls(np.asarray(vertices), np.asarray(faces))

    @classmethod
    def from_trimesh(cls, mesh: Any) -> Mesh:
        """Build a mesh from a ``trimesh.Trimesh``, keeping its per-vertex data.

        See `crustmesh.interop.from_trimesh`.
        """
        from .interop import from_trimesh

        return from_trimesh(mesh)

    @classmethod
    def from_open3d(cls, mesh: Any) -> Mesh:
        """Build a mesh from an Open3D ``TriangleMesh``, keeping its vertex colours and normals.

        See `crustmesh.interop.from_open3d`.
        """
        from .interop import from_open3d

        return from_open3d(mesh)

    @classmethod
    def from_pyvista(cls, mesh: Any) -> Mesh:
        """Build a mesh from a ``pyvista.PolyData``, keeping its point and cell arrays.

        See `crustmesh.interop.from_pyvista`.
        """
        from .interop import from_pyvista

        return from_pyvista(mesh)

    def to_trimesh(self) -> Any:
        """Return this mesh as a ``trimesh.Trimesh`` (`crustmesh.interop.to_trimesh`)."""
        from .interop import to_trimesh

        return to_trimesh(self)

    def to_open3d(self) -> Any:
        """Return this mesh as an Open3D ``TriangleMesh`` (`crustmesh.interop.to_open3d`)."""
        from .interop import to_open3d

        return to_open3d(self)

    def to_pyvista(self) -> Any:
        """Return this mesh as a ``pyvista.PolyData`` (`crustmesh.interop.to_pyvista`)."""
        from .interop import to_pyvista

        return to_pyvista(self)

    @property
    def n_vertices(self) -> int:
        """Number of vertices."""
        return len(self.vertices)

    @property
    def n_faces(self) -> int:
        """Number of faces."""
        return len(self.faces)

    def __repr__(self) -> str:
        extra = ""
        if self.diagnostics is not None:
            d = self.diagnostics
            extra = f", method={d.method!r}, watertight={d.is_watertight}"
        if len(self.edges):
            extra = f", n_edges={len(self.edges)}" + extra
        return f"Mesh(n_vertices={self.n_vertices}, n_faces={self.n_faces}{extra})"
