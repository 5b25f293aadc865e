"""Wavefront ``.obj``: vertex positions (``v``) and faces (``f``).

Texture coordinates (``vt``), normals (``vn``), groups, materials, lines and parameter-space
vertices are ignored. Face corners written ``v``, ``v/vt``, ``v//vn`` or ``v/vt/vn`` use the
position index only, so a mesh with UV seams keeps one vertex per position. Indices are 1-based;
negative indices count back from the last position defined before the face. Polygons are
fan-triangulated.

``v`` and ``f`` lines are gathered with a regular expression over the whole file and parsed by
`numpy.loadtxt`; only when that fails (mixed polygon sizes, negative indices, errors) is the file
re-read line by line.
"""

from __future__ import annotations

import logging
import re
from pathlib import Path
from typing import BinaryIO

import numpy as np

from .._mesh import Mesh
from ..errors import ReadError
from ._common import (
    check_finite,
    fan_triangulate,
    fan_uniform,
    loadtxt_fast,
    parse_index,
    parse_xyz_fields,
    read_bytes,
    strip_bom,
    write_rows,
)
from ._pointcloud import PointCloud
from ._registry import register_reader, register_writer

logger = logging.getLogger(__name__)

_V_LINES = re.compile(rb"^[ \t]*v[ \t]+([^\r\n]*)", re.MULTILINE)
_F_LINES = re.compile(rb"^[ \t]*f[ \t]+([^\r\n]*)", re.MULTILINE)
_SLASHES = re.compile(rb"/[^ \t\r\n]*")


def _fast(data: bytes, need_faces: bool):
    v_lines = _V_LINES.findall(data)
    if not v_lines:
        return None
    table = loadtxt_fast(b"\n".join(v_lines), usecols=(0, 1, 2), comments="#")
    if table is None or len(table) != len(v_lines) or not np.isfinite(table).all():
        return None
    vertices = np.ascontiguousarray(table, dtype=np.float64)
    faces = np.zeros((0, 3), dtype=np.int64)
    if need_faces:
        f_lines = _F_LINES.findall(data)
        if f_lines:
            text = _SLASHES.sub(b"", b"\n".join(f_lines))
            corners = loadtxt_fast(text, usecols=None, comments="#", dtype=np.int64)
            if corners is None or len(corners) != len(f_lines) or corners.shape[1] < 3:
                return None
            if corners.min() < 1 or corners.max() > len(vertices):
                return None  # negative, zero or out-of-range indices: the slow path handles them
            faces = fan_uniform(corners - 1)
    return vertices, faces


def _slow(data: bytes, path: Path, need_faces: bool):
    vertices: list[list[float]] = []
    counts: list[int] = []
    flat: list[int] = []
    total = len(_V_LINES.findall(data))
    text = data.decode("utf-8", errors="replace")
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0]
        words = line.split()
        if not words:
            continue
        if words[0] == "v":
            vertices.append(parse_xyz_fields(words[1:], path, lineno, raw))
        elif words[0] == "f" and need_faces:
            corners = words[1:]
            if len(corners) < 3:
                raise ReadError(
                    f"{path}: line {lineno}: a face needs at least 3 vertices, got "
                    f"{len(corners)}: {raw.strip()!r}"
                )
            nv = len(vertices)
            for token in corners:
                head = token.split("/", 1)[0]
                index = parse_index(head, path, f"line {lineno}")
                if index == 0:
                    raise ReadError(
                        f"{path}: line {lineno}: vertex index 0 is invalid (OBJ "
                        f"indices start at 1): {raw.strip()!r}"
                    )
                if index > 0:  # absolute; may refer forward to a later "v" line
                    resolved = index - 1
                    if resolved >= total:
                        raise ReadError(
                            f"{path}: line {lineno}: vertex index {index} is out of range for "
                            f"{total} positions"
                        )
                else:  # relative to the positions defined so far
                    resolved = nv + index
                    if resolved < 0:
                        raise ReadError(
                            f"{path}: line {lineno}: vertex index {index} is out of range; "
                            f"{nv} positions are defined before this face"
                        )
                flat.append(resolved)
            counts.append(len(corners))
    points = np.array(vertices, dtype=np.float64).reshape(-1, 3)
    check_finite(points, path)
    faces = fan_triangulate(np.array(counts, dtype=np.int64), np.array(flat, dtype=np.int64))
    return points, faces.reshape(-1, 3)


def _load(path: Path, need_faces: bool) -> tuple[np.ndarray, np.ndarray]:
    data = strip_bom(read_bytes(path))
    if not data.strip():
        raise ReadError(f"{path}: empty file, no points")
    result = _fast(data, need_faces)
    if result is None:
        result = _slow(data, path, need_faces)
    if len(result[0]) == 0:
        raise ReadError(f"{path}: OBJ file has no 'v' lines, no points")
    return result


def read_obj_points(path: Path) -> PointCloud:
    """Read the vertex positions (``v`` lines) of an OBJ file.

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    PointCloud
    """
    points, _ = _load(path, need_faces=False)
    return PointCloud(points, source=str(path), format="obj", n_rows=len(points))


def read_obj_mesh(path: Path) -> Mesh:
    """Read an OBJ mesh: positions and fan-triangulated faces (position indices only).

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    Mesh
    """
    points, faces = _load(path, need_faces=True)
    logger.debug("%s: %d vertices, %d triangles", path, len(points), len(faces))
    return Mesh(points, faces)


def write_obj_mesh(fh: BinaryIO, mesh, *, binary: bool = False) -> None:
    """Write an OBJ mesh: ``v`` (17 significant digits), ``vn`` if normals, ``f``, ``l`` lines.

    Loose edges (``mesh.edges``) become ``l`` lines.

    Parameters
    ----------
    fh : BinaryIO
        Open output.
    mesh : MeshArrays
        Validated vertices, faces and vertex_data; ``vertex_data["normal"]`` of shape (N, 3) is
        written as ``vn`` lines.
    binary : bool
        Ignored: OBJ is text.
    """
    fh.write(b"# written by crustmesh\n")
    if len(mesh.vertices):
        write_rows(fh, mesh.vertices, "v %.17g %.17g %.17g")
    normal = mesh.vertex_data.get("normal")
    has_normals = (
        normal is not None
        and np.shape(normal) == (len(mesh.vertices), 3)
        and np.issubdtype(np.asarray(normal).dtype, np.number)
    )
    if has_normals and len(mesh.vertices):
        write_rows(fh, np.asarray(normal, dtype=np.float64), "vn %.17g %.17g %.17g")
    if len(mesh.faces):
        one = mesh.faces + 1
        if has_normals:
            table = np.repeat(one, 2, axis=1)
            write_rows(fh, table, "f %d//%d %d//%d %d//%d")
        else:
            write_rows(fh, one, "f %d %d %d")
    if len(mesh.edges):
        write_rows(fh, mesh.edges + 1, "l %d %d")


register_reader(".obj", name="obj", points=read_obj_points, mesh=read_obj_mesh)
register_writer(".obj", name="obj", mesh=write_obj_mesh)
