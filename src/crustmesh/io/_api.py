"""The public entry points: `read_points`, `read_mesh`, `write_mesh`, `write_points`."""

from __future__ import annotations

import logging
import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import interop
from .._mesh import Mesh
from .._validation import as_faces, as_points
from ..errors import CrustmeshWarning, InputError, InputTypeError, WriteError
from ._atomic import atomic_output
from ._pointcloud import PointCloud
from ._registry import lookup

__all__ = ["read_mesh", "read_points", "write_mesh", "write_points"]

logger = logging.getLogger(__name__)

PathLike = str | os.PathLike


@dataclass
class MeshArrays:
    """Validated arrays handed to mesh writers.

    Attributes
    ----------
    vertices : (N, 3) ndarray of float64
    faces : (K, 3) ndarray of int64
    vertex_data : dict of str to (N, ...) ndarray
    face_data : dict of str to (K, ...) ndarray
    edges : (E, 2) ndarray of int64
        Segments in no face (written by PLY and OBJ only).
    """

    vertices: np.ndarray
    faces: np.ndarray
    vertex_data: dict[str, np.ndarray] = field(default_factory=dict)
    face_data: dict[str, np.ndarray] = field(default_factory=dict)
    edges: np.ndarray = field(default_factory=lambda: np.empty((0, 2), np.int64))


def _path(path: PathLike) -> Path:
    try:
        return Path(os.fspath(path))
    except TypeError:
        raise InputTypeError(
            f"path must be a str or os.PathLike; got {type(path).__name__}"
        ) from None


def read_points(path: PathLike, *, variable: str | None = None) -> PointCloud:
    """Read a point cloud from a file, choosing the format by extension.

    Parameters
    ----------
    path : str or os.PathLike
        The file. Supported extensions: ``.pts`` (Power Crust), ``.xyz`` ``.txt`` ``.csv``
        (delimited text), ``.ply``, ``.off``, ``.obj``, ``.stl`` (the vertices of a mesh),
        ``.pcd`` (ascii, binary, binary_compressed), ``.mat`` (MATLAB v4-v7), ``.npy``,
        ``.npz``, and ``.las`` ``.laz`` (with the optional laspy).
    variable : str, optional
        For ``.mat`` and ``.npz``: the name of the N x 3 variable. Default: ``p``, else the only
        N x 3 numeric variable. Not accepted for other formats.

    Returns
    -------
    PointCloud
        ``points`` is a C-contiguous (N, 3) float64 array with N >= 1, all finite.
        ``point_data`` holds the per-point attributes of PLY, PCD and LAS files (``"color"``
        (N, 3) or (N, 4) uint8, ``"normal"`` (N, 3), ``"intensity"`` (N,), ...).

    Raises
    ------
    FileNotFoundError
        If `path` does not exist (the message names it).
    ReadError
        If the extension is not supported (the message lists those that are), or the file is
        malformed: empty, fewer than 3 columns, a non-number, NaN/inf (PCD drops these
        instead), truncated binary data, a header count larger than the file can hold (checked
        before anything is allocated), unsupported property types. The message names the
        file, the line (1-based) or field, and the offending value.
    ValueError
        If `variable` is given for a format that has no variables.

    See Also
    --------
    read_mesh, write_points

    Notes
    -----
    Text formats are parsed by one vectorised `numpy.loadtxt` pass (millions of lines per
    second); only after a failure is the file re-read line by line to report the bad line.
    Degenerate geometry (fewer than 4 distinct points, coplanar points) is not checked here:
    the reconstruction reports it.

    Examples
    --------
    >>> import numpy as np, tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> write_points(folder / "cube.xyz", np.indices((2, 2, 2)).reshape(3, -1).T)
    >>> cloud = read_points(folder / "cube.xyz")
    >>> cloud.points.shape, cloud.format
    ((8, 3), 'xyz')
    """
    file = _path(path)
    entry, reader = lookup(file, "read_points")
    options: dict[str, Any] = {}
    if variable is not None:
        if "variable" not in entry.points_options:
            raise InputError(
                f"variable= applies only to .mat and .npz files; got variable={variable!r} for "
                f"{file.suffix or 'a file without extension'}"
            )
        options["variable"] = variable
    if not file.exists():
        raise FileNotFoundError(2, f"no such file: {file}", str(file))
    cloud = reader(file, **options)
    logger.info("read %d points from %s", cloud.n_points, file)
    return cloud


def read_mesh(path: PathLike) -> Mesh:
    """Read a triangle mesh from a file, choosing the format by extension.

    Parameters
    ----------
    path : str or os.PathLike
        ``.ply`` (ASCII or binary), ``.obj``, ``.off`` or ``.stl`` (ASCII or binary).

    Returns
    -------
    Mesh
        ``vertices`` (N, 3) float64 and ``faces`` (K, 3) int64. Polygons are fan-triangulated.
        OBJ faces use position indices only (``v/vt/vn`` corners share the position). STL
        corners with identical coordinates are merged. PLY vertex properties other than x, y, z
        go to ``vertex_data`` (``"normal"``, ``"color"``, ...) and scalar face properties to
        ``face_data``. Vertices no face uses are kept.

    Raises
    ------
    FileNotFoundError
        If `path` does not exist.
    ReadError
        If the extension is not supported or the file is malformed; the message names the file,
        the line or element, and the value.

    See Also
    --------
    write_mesh, read_points
    """
    file = _path(path)
    _, reader = lookup(file, "read_mesh")
    if not file.exists():
        raise FileNotFoundError(2, f"no such file: {file}", str(file))
    mesh = reader(file)
    logger.info("read %d vertices and %d faces from %s", mesh.n_vertices, mesh.n_faces, file)
    return mesh


def _mesh_arrays(mesh: Any) -> MeshArrays:
    if not (hasattr(mesh, "vertices") and hasattr(mesh, "faces")):
        raise InputTypeError(
            f"mesh must be a Mesh or have .vertices and .faces; got {type(mesh).__name__}"
        )
    vertices = as_points(mesh.vertices, "mesh.vertices", min_rows=0)
    faces = as_faces(mesh.faces, len(vertices), "mesh.faces")
    vertex_data = dict(getattr(mesh, "vertex_data", None) or {})
    face_data = dict(getattr(mesh, "face_data", None) or {})
    for name, data, rows in (
        ("vertex_data", vertex_data, len(vertices)),
        ("face_data", face_data, len(faces)),
    ):
        for key, values in data.items():
            if len(np.asarray(values)) != rows:
                raise InputError(
                    f"mesh.{name}[{key!r}] must have {rows} rows; got {len(np.asarray(values))}"
                )
    edges = getattr(mesh, "edges", None)
    edges = as_faces(np.empty((0, 2), np.int64) if edges is None else edges, len(vertices),
                     "mesh.edges", corners=2)
    return MeshArrays(vertices, faces, vertex_data, face_data, edges)


def write_mesh(path: PathLike, mesh: Any, *, binary: bool = True) -> None:
    """Write a triangle mesh, choosing the format by extension; atomically.

    Parameters
    ----------
    path : str or os.PathLike
        ``.ply``, ``.obj``, ``.off`` or ``.stl``.
    mesh : Mesh or object with ``vertices`` (N, 3) and ``faces`` (K, 3)
        The mesh. For PLY, ``vertex_data`` / ``face_data`` arrays of shape (N,) or (N, k) with
        int, float or bool values are written as extra properties (``"normal"`` as
        ``nx ny nz``); for OBJ, ``vertex_data["normal"]`` is written as ``vn`` lines. Its
        ``edges`` (segments in no face) are written as a PLY ``edge`` element or OBJ ``l``
        lines; OFF and STL have no place for them.
    binary : bool
        PLY: binary little-endian if True, ASCII if False. STL: binary (float32 coordinates) if
        True, ASCII if False. OBJ and OFF are always text. Default: True.

    Raises
    ------
    WriteError
        If the extension is not supported, `mesh` is not a valid mesh (wrong shapes, indices
        out of range, non-finite vertices) or writing fails. The message names `path`; the file
        is written to a temporary file in the same folder and renamed into place only when
        complete, so an existing `path` is left untouched on failure.

    See Also
    --------
    read_mesh

    Notes
    -----
    Text output uses 17 significant digits, so float64 coordinates read back exactly.
    """
    file = _path(path)
    _, writer = lookup(file, "write_mesh")
    try:
        arrays = _mesh_arrays(mesh)
    except InputError as exc:
        raise WriteError(f"{file}: nothing written: {exc}") from exc
    with atomic_output(file) as fh:
        writer(fh, arrays, binary=binary)
    logger.info(
        "wrote %d vertices and %d faces to %s", len(arrays.vertices), len(arrays.faces), file
    )


def write_points(
    path: PathLike, points: ArrayLike, *, binary: bool = True, point_data: dict | None = None
) -> None:
    """Write points, choosing the format by extension; atomically.

    Parameters
    ----------
    path : str or os.PathLike
        ``.ply`` (a vertex-only PLY), ``.xyz`` or ``.pts`` (one ``x y z`` line per point, 17
        significant digits), or ``.npy``.
    points : (N, 3) array_like of float, PointCloud, or a point cloud of another library
        The points, for example poles or medial-axis vertices. Must be finite. A `PointCloud`
        brings its ``point_data`` unless `point_data` is given, and so do Open3D, trimesh,
        PyVista, laspy and pandas point clouds (`crustmesh.interop.point_data`).
    binary : bool
        PLY only: binary little-endian if True, ASCII if False. Default: True.
    point_data : dict of str to (N,) or (N, k) array_like, optional
        Per-point attributes, written as PLY vertex properties (``"color"`` uint8 as
        ``red green blue [alpha]``, ``"normal"`` as ``nx ny nz``). Formats without a place for
        them skip them with a `CrustmeshWarning`. Default: none.

    Raises
    ------
    WriteError
        If the extension is not supported, `points` is not a finite (N, 3) array, a
        `point_data` array has the wrong number of rows, or writing fails; the message names
        `path` and an existing file is left untouched.

    See Also
    --------
    read_points
    """
    file = _path(path)
    entry, writer = lookup(file, "write_points")
    if point_data is None:
        point_data = interop.point_data(points)
    try:
        array = as_points(points, "points", min_rows=0)
        data = {key: np.asarray(values) for key, values in point_data.items()}
        for key, values in data.items():
            if len(values) != len(array):
                raise InputError(
                    f"point_data[{key!r}] must have {len(array)} rows; got {len(values)}"
                )
    except InputError as exc:
        raise WriteError(f"{file}: nothing written: {exc}") from exc
    options: dict[str, Any] = {}
    if entry.point_data:
        options["point_data"] = data
    elif data:
        warnings.warn(
            f"{file}: point_data {sorted(data)} not written: {file.suffix} files hold only "
            "x, y, z (.ply keeps them)",
            CrustmeshWarning,
            stacklevel=2,
        )
    with atomic_output(file) as fh:
        writer(fh, array, binary=binary, **options)
    logger.info("wrote %d points to %s", len(array), file)
