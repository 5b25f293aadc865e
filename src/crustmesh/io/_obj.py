"""Wavefront ``.obj``: vertex positions (``v``) and faces (``f``).

Texture coordinates, normals, groups, materials, lines and parameter-space vertices are
ignored. Face corners written ``v``, ``v/vt``, ``v//vn`` or ``v/vt/vn`` use the position index
only, so a mesh with UV seams keeps one vertex per position. Indices are 1-based and may refer
forward; negative ones count back from the last position defined before the face. Polygons are
fan-triangulated.

``v`` and ``f`` lines are gathered with a regular expression and parsed by `numpy.loadtxt`
(meshio's line loop measured 2.5 times slower); only when that fails (mixed polygon sizes,
negative indices, errors) is the file read line by line.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import BinaryIO

import numpy as np

from .._mesh import Mesh
from ..errors import ReadError
from ._common import (
    data_lines,
    fan_triangulate,
    loadtxt_fast,
    parse_index,
    parse_xyz_fields,
    read_text,
    write_rows,
)
from ._registry import register_reader, register_writer

_V_LINES = re.compile(rb"^[ \t]*v[ \t]+([^\r\n]*)", re.MULTILINE)
_F_LINES = re.compile(rb"^[ \t]*f[ \t]+([^\r\n]*)", re.MULTILINE)
_SLASHES = re.compile(rb"/[^ \t\r\n]*")


def _fast(v_lines: list[bytes], data: bytes, faces: bool):
    table = loadtxt_fast(b"\n".join(v_lines), max_rows=len(v_lines), finite=True)
    if table is None:
        return None
    f_lines = _F_LINES.findall(data) if faces else []
    if not f_lines:
        return table, np.zeros((0, 3), np.int64)
    corners = loadtxt_fast(_SLASHES.sub(b"", b"\n".join(f_lines)), usecols=None, dtype=np.int64)
    if (corners is None or len(corners) != len(f_lines) or corners.shape[1] < 3
            or corners.min() < 1 or corners.max() > len(table)):
        return None  # negative, zero or out-of-range indices: the slow path handles them
    counts = np.full(len(corners), corners.shape[1])
    return table, fan_triangulate(counts, corners.reshape(-1) - 1)


def _slow(data: bytes, path: Path, total: int, faces: bool):
    vertices, counts, flat = [], [], []
    for lineno, raw, words in data_lines(data):
        if words[0] == "v":
            vertices.append(parse_xyz_fields(words[1:], path, lineno, raw))
        elif words[0] == "f" and faces:
            if len(words) < 4:
                raise ReadError(f"{path}: line {lineno}: a face needs at least 3 vertices, got "
                                f"{len(words) - 1}: {raw.strip()!r}")
            for token in words[1:]:
                index = parse_index(token.split("/", 1)[0], path, f"line {lineno}")
                # Positive: absolute, may refer forward; negative: back from the last so far.
                resolved = index - 1 if index > 0 else len(vertices) + index
                if index == 0 or resolved < 0 or resolved >= total:
                    reason = ("is invalid (OBJ indices start at 1)" if index == 0 else
                              f"is out of range for {total} positions" if index > 0 else
                              f"is out of range; {len(vertices)} positions are defined before "
                              "this face")
                    raise ReadError(f"{path}: line {lineno}: vertex index {index} {reason}")
                flat.append(resolved)
            counts.append(len(words) - 1)
    return np.array(vertices).reshape(-1, 3), fan_triangulate(np.array(counts, np.int64), flat)


def read_obj(path: Path, *, faces: bool = True) -> Mesh:
    """Read an OBJ mesh: positions and fan-triangulated faces (position indices only)."""
    data = read_text(path)
    v_lines = _V_LINES.findall(data)
    if not v_lines:
        raise ReadError(f"{path}: OBJ file has no 'v' lines, no points")
    return Mesh(*(_fast(v_lines, data, faces) or _slow(data, path, len(v_lines), faces)))


def write_obj(fh: BinaryIO, mesh, *, binary: bool = False) -> None:
    """Write ``v`` (17 significant digits), ``vn`` from ``vertex_data["normal"]``, ``f``, ``l``.

    Loose edges (``mesh.edges``) become ``l`` lines; `binary` is ignored (OBJ is text).
    """
    fh.write(b"# written by crustmesh\n")
    write_rows(fh, mesh.vertices, "v %.17g %.17g %.17g")
    normal = np.asarray(mesh.vertex_data.get("normal", np.zeros((0, 0))))
    has_normals = normal.shape == mesh.vertices.shape and normal.dtype.kind in "iuf"
    if has_normals:
        write_rows(fh, normal.astype(np.float64), "vn %.17g %.17g %.17g")
        write_rows(fh, np.repeat(mesh.faces + 1, 2, axis=1), "f %d//%d %d//%d %d//%d")
    else:
        write_rows(fh, mesh.faces + 1, "f %d %d %d")
    write_rows(fh, mesh.edges + 1, "l %d %d")


register_reader(".obj", name="obj", mesh=read_obj)
register_writer(".obj", name="obj", mesh=write_obj)
