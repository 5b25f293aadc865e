"""The one table of file formats: extension -> reader and writer functions.

Each format module registers its functions when it is imported (``crustmesh.io`` imports them
all). Extensions are matched case-insensitively, with the leading dot. Contracts:

- points reader: ``(path: Path, **options) -> PointCloud``; its options are named at
  registration (only ``variable`` exists today).
- mesh reader: ``(path: Path, *, faces: bool = True) -> Mesh``; ``faces=False`` may skip the
  faces. A format registered with a mesh reader only reads points through it.
- points writer: ``(fh: BinaryIO, points: (N, 3) float64 ndarray, *, binary: bool) -> None``,
  plus ``point_data: dict`` when registered with ``point_data=True``.
- mesh writer: ``(fh: BinaryIO, mesh: MeshArrays, *, binary: bool) -> None``.

Writers only serialise into an open binary file; making the write atomic is the caller's job.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import InputError, ReadError, WriteError
from ._pointcloud import PointCloud

__all__ = ["check_writable", "lookup", "register_reader", "register_writer",
           "supported_extensions"]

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
        ``(path, **options) -> PointCloud``. Default: the vertices `mesh` reads.
    mesh : callable, optional
        ``(path, *, faces=True) -> Mesh``.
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
        ``(fh, points, *, binary) -> None``.
    mesh : callable, optional
        ``(fh, mesh_arrays, *, binary) -> None``.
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


def check_writable(path: str | os.PathLike, kind: str = "mesh") -> Path:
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
    file = Path(os.fspath(path))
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
