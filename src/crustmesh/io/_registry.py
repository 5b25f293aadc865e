"""The table of file formats, and `read_points` ... `write_mesh`, which dispatch through it.

It maps each extension (matched case-insensitively, with the leading dot) to the reader and
writer functions of its format. Each format module registers them with `register_reader` and
`register_writer` when it is imported (``crustmesh.io`` imports them all); their parameters
state the functions' contracts. Readers are called only with a path that exists; writers only
serialise validated points or a validated `Mesh` into an open binary file, which the entry
points write through `atomic_output`.
"""

from __future__ import annotations

import logging
import os
import tempfile
import warnings
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import interop
from .._mesh import Mesh
from .._validation import as_points
from ..errors import CrustmeshWarning, InputError, InputTypeError, ReadError, WriteError
from ._atomic import atomic_output
from ._pointcloud import PointCloud

__all__ = ["check_writable", "lookup", "read_mesh", "read_points", "register_reader",
           "register_writer", "supported_extensions", "write_mesh", "write_points"]

logger = logging.getLogger(__name__)

PathLike = str | os.PathLike

_KINDS = ("read_points", "read_mesh", "write_points", "write_mesh")


@dataclass
class FormatEntry:
    """The functions registered for one extension (None where an operation is unsupported).

    ``name`` is reported as ``PointCloud.format``; ``points_options`` are the keyword options
    the points reader takes; ``point_data`` says whether the points writer stores attributes.
    """

    name: str
    read_points: Callable[..., Any] | None = None
    read_mesh: Callable[..., Any] | None = None
    write_points: Callable[..., Any] | None = None
    write_mesh: Callable[..., Any] | None = None
    points_options: frozenset[str] = field(default_factory=frozenset)
    point_data: bool = False


_FORMATS: dict[str, FormatEntry] = {}


def _entries(extensions: str | Iterable[str], name: str | None) -> list[FormatEntry]:
    found = []
    for extension in [extensions] if isinstance(extensions, str) else extensions:
        ext = extension.strip().lower()
        if not ext:
            raise InputError("extension must be a non-empty string such as '.ply'; got ''")
        ext = ext if ext.startswith(".") else "." + ext
        entry = _FORMATS.setdefault(ext, FormatEntry(name=name or ext[1:]))
        entry.name = name or entry.name
        found.append(entry)
    return found


def _points_through(mesh_reader: Callable[..., Any], entry: FormatEntry) -> Callable[..., Any]:
    def read(path: Path) -> PointCloud:
        mesh = mesh_reader(path, faces=False)
        return PointCloud(mesh.vertices, source=str(path), format=entry.name,
                          point_data=mesh.vertex_data)
    return read


def register_reader(
    extensions: str | Iterable[str],
    *,
    name: str | None = None,
    points: Callable[..., Any] | None = None,
    mesh: Callable[..., Any] | None = None,
    options: Iterable[str] = (),
) -> None:
    """Register reader functions for one or more file extensions.

    Parameters
    ----------
    extensions : str or iterable of str
        Extensions such as ``".ply"`` (the dot is optional; case is ignored).
    name : str, optional
        Format name reported in ``PointCloud.format``. Default: the extension without its dot.
    points : callable, optional
        ``(path: Path, **options) -> PointCloud``. Default: the vertices `mesh` reads with
        ``faces=False``.
    mesh : callable, optional
        ``(path: Path, *, faces: bool = True) -> Mesh``; ``faces=False`` may skip the faces.
    options : iterable of str
        Keyword options `points` accepts, such as ``("variable",)``.
    """
    for entry in _entries(extensions, name):
        if mesh is not None:
            entry.read_mesh = mesh
        if points is not None or mesh is not None:
            entry.read_points = points or _points_through(mesh, entry)
            entry.points_options = frozenset(options)


def register_writer(
    extensions: str | Iterable[str],
    *,
    name: str | None = None,
    points: Callable[..., Any] | None = None,
    mesh: Callable[..., Any] | None = None,
    point_data: bool = False,
) -> None:
    """Register writer functions for one or more file extensions.

    Parameters
    ----------
    extensions : str or iterable of str
        Extensions such as ``".ply"``.
    name : str, optional
        Format name. Default: the extension without its dot.
    points : callable, optional
        ``(fh: BinaryIO, points: (N, 3) float64 ndarray, *, binary: bool) -> None``.
    mesh : callable, optional
        ``(fh: BinaryIO, mesh: Mesh, *, binary: bool) -> None``.
    point_data : bool
        `points` also takes ``point_data`` (a dict of per-point arrays) and stores it.
    """
    for entry in _entries(extensions, name):
        if points is not None:
            entry.write_points, entry.point_data = points, point_data
        if mesh is not None:
            entry.write_mesh = mesh


def supported_extensions(kind: str) -> tuple[str, ...]:
    """Return the sorted extensions that support `kind`.

    Parameters
    ----------
    kind : {"read_points", "read_mesh", "write_points", "write_mesh"}
        The operation.

    Returns
    -------
    tuple of str
    """
    if kind not in _KINDS:
        raise InputError(f"kind must be one of {', '.join(map(repr, _KINDS))}; got {kind!r}")
    return tuple(sorted(ext for ext, entry in _FORMATS.items() if getattr(entry, kind)))


def lookup(path: Path, kind: str) -> tuple[FormatEntry, Callable[..., Any]]:
    """Return the entry and the function for `kind` registered for the suffix of `path`.

    Raises
    ------
    ReadError or WriteError
        If there is none (for a read or a write); the message lists the supported extensions.
    """
    if kind.startswith("read") and path.is_dir():
        raise ReadError(f"{path}: is a directory, not a file")
    ext = path.suffix.lower()
    entry = _FORMATS.get(ext)
    if entry is None or getattr(entry, kind) is None:
        hint = ""
        other = [k for k in _KINDS if entry and k.startswith(kind[:4]) and getattr(entry, k)]
        if other:
            hint = f" ({ext} files are supported by {' and '.join(other)})"
        error = ReadError if kind.startswith("read") else WriteError
        raise error(f"{path}: {kind} does not support {repr(ext) if ext else 'no extension'}"
                    f"{hint}; supported: {', '.join(supported_extensions(kind))}")
    return entry, getattr(entry, kind)


def check_writable(path: PathLike, kind: str = "mesh") -> Path:
    """Refuse an output path before any work: a format with no writer, a folder that is missing.

    Parameters
    ----------
    path : str or os.PathLike
        The file to be written later.
    kind : {"mesh", "points", "file"}
        What will be written: a mesh (`write_mesh`'s formats), points (`write_points`'s), or
        any file (reports, JSON, figures: the extension is not checked). Default: "mesh".

    Returns
    -------
    Path
        `path` as a Path.

    Raises
    ------
    WriteError
        If the extension has no writer of that kind (the message lists the supported ones),
        `path` is a folder, or its folder does not exist or does not take a new file (checked
        by creating and removing an empty temporary file there).
    """
    kinds = ("mesh", "points", "file")
    if kind not in kinds:
        raise ValueError(f"kind must be one of {', '.join(map(repr, kinds))}; got {kind!r}")
    file = _path(path)
    if kind != "file":
        lookup(file, f"write_{kind}")
    folder = file.parent
    if file.is_dir():
        raise WriteError(f"{file}: is a folder, not a file")
    if not folder.is_dir():
        what = "is not a folder" if folder.exists() else "does not exist"
        raise WriteError(f"{file}: cannot write: the folder {folder} {what}")
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=f".{file.name}.", suffix=".check"):
            pass
    except OSError as exc:
        raise WriteError(f"{file}: cannot write in the folder {folder}: {exc}") from exc
    return file


def _path(path: PathLike) -> Path:
    try:
        return Path(os.fspath(path))
    except TypeError:
        raise InputTypeError(
            f"path must be a str or os.PathLike; got {type(path).__name__}"
        ) from None


def _dispatch(path: PathLike, kind: str) -> tuple[Path, FormatEntry, Callable]:
    """`path` as a Path, its format's entry and function for `kind`; a read needs the file."""
    file = _path(path)
    entry, function = lookup(file, kind)
    if kind.startswith("read") and not file.exists():
        raise FileNotFoundError(2, "no such file", str(file))
    return file, entry, function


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
    file, entry, reader = _dispatch(path, "read_points")
    if variable is not None and "variable" not in entry.points_options:
        raise InputError(
            f"variable= applies only to .mat and .npz files; got variable={variable!r} for "
            f"{file.suffix or 'a file without extension'}"
        )
    cloud = reader(file, **({} if variable is None else {"variable": variable}))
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
    file, _, reader = _dispatch(path, "read_mesh")
    mesh = reader(file)
    logger.info("read %d vertices and %d faces from %s", mesh.n_vertices, mesh.n_faces, file)
    return mesh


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
    file, _, writer = _dispatch(path, "write_mesh")
    if not (hasattr(mesh, "vertices") and hasattr(mesh, "faces")):
        raise WriteError(f"{file}: nothing written: mesh must be a Mesh or have .vertices and "
                         f".faces; got {type(mesh).__name__}")
    try:
        mesh = Mesh(mesh.vertices, mesh.faces, dict(getattr(mesh, "vertex_data", None) or {}),
                    dict(getattr(mesh, "face_data", None) or {}), edges=getattr(mesh, "edges",
                                                                                None))
    except InputError as exc:  # Mesh names vertices, faces ...: they are the argument's
        raise WriteError(f"{file}: nothing written: mesh.{exc}") from exc
    with atomic_output(file) as fh:
        writer(fh, mesh, binary=binary)
    logger.info("wrote %d vertices and %d faces to %s", mesh.n_vertices, mesh.n_faces, file)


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
    file, entry, writer = _dispatch(path, "write_points")
    if point_data is None:
        point_data = interop.point_data(points)
    try:
        cloud = PointCloud(as_points(points, "points", min_rows=0), str(file), entry.name,
                           point_data={k: np.asarray(v) for k, v in point_data.items()})
    except InputError as exc:
        raise WriteError(f"{file}: nothing written: {exc}") from exc
    options: dict[str, Any] = {}
    if entry.point_data:
        options["point_data"] = cloud.point_data
    elif cloud.point_data:
        warnings.warn(
            f"{file}: point_data {sorted(cloud.point_data)} not written: {file.suffix} files "
            "hold only x, y, z (.ply keeps them)",
            CrustmeshWarning,
            stacklevel=2,
        )
    with atomic_output(file) as fh:
        writer(fh, cloud.points, binary=binary, **options)
    logger.info("wrote %d points to %s", cloud.n_points, file)
