"""Stereolithography ``.stl``, ASCII and binary.

STL stores a triangle soup: three corner coordinates per facet. The reader merges identical
coordinates (in order of first appearance) so the mesh is indexed; vertices no face uses cannot
be stored. Binary STL stores float32, so a float64 mesh written as binary STL comes back rounded
to float32; ASCII STL is written with 17 significant digits and comes back exactly.

A file is binary when its size is exactly ``84 + 50 * n`` for the facet count ``n`` in its
header (binary headers may themselves start with ``solid``), and ASCII when it starts with
``solid`` otherwise.
"""

from __future__ import annotations

import logging
import re
from pathlib import Path
from typing import BinaryIO

import numpy as np

from .._mesh import Mesh
from ..errors import InputError, ReadError
from ._common import (
    check_finite,
    merge_duplicate_vertices,
    parse_number,
    read_bytes,
    write_rows,
)
from ._pointcloud import PointCloud
from ._registry import register_reader, register_writer

logger = logging.getLogger(__name__)

_RECORD = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
_VERTEX = re.compile(rb"vertex[ \t]+(\S+)[ \t]+(\S+)[ \t]+(\S+)")


def _is_binary(data: bytes) -> bool:
    if len(data) >= 84:
        count = int(np.frombuffer(data, "<u4", 1, 80)[0])
        if 84 + 50 * count == len(data):
            return True
    # ASCII STL starts with "solid" and never holds NUL bytes; a binary header may say "solid".
    return not data.lstrip()[:5].lower() == b"solid" or b"\x00" in data[:1024]


def _read_binary(data: bytes, path: Path) -> np.ndarray:
    if len(data) < 84:
        raise ReadError(
            f"{path}: truncated binary STL: {len(data)} bytes, shorter than the 84-byte header"
        )
    count = int(np.frombuffer(data, "<u4", 1, 80)[0])
    need = 84 + 50 * count
    if len(data) < need:
        raise ReadError(
            f"{path}: truncated binary STL: the header declares {count} facets ({need} bytes) "
            f"but the file has {len(data)} bytes"
        )
    records = np.frombuffer(data, _RECORD, count, 84)
    corners = records["corners"].reshape(-1, 3).astype(np.float64)
    check_finite(corners, path, lambda row: f"facet {row // 3} corner {row % 3}")
    return corners


def _read_ascii(data: bytes, path: Path) -> np.ndarray:
    n_facets = data.count(b"endfacet")
    found = _VERTEX.findall(data)
    corners = None
    if len(found) == 3 * n_facets:
        try:
            corners = np.array(found, dtype="S").astype(np.float64).reshape(-1, 3)
        except ValueError:
            corners = None
        if corners is not None and not np.isfinite(corners).all():
            corners = None
    if corners is None:
        corners = _ascii_slow(data, path)
    return corners


def _ascii_slow(data: bytes, path: Path) -> np.ndarray:
    rows: list[list[float]] = []
    in_facet = False
    facet_start = 0
    facet = 0
    corners_in_facet = 0
    lineno = 0
    for lineno, raw in enumerate(data.decode("utf-8", errors="replace").splitlines(), start=1):
        words = raw.split()
        if not words:
            continue
        key = words[0].lower()
        if key == "facet":
            in_facet, facet_start, corners_in_facet = True, lineno, 0
        elif key == "vertex":
            if not in_facet:
                raise ReadError(f"{path}: line {lineno}: 'vertex' outside a facet")
            if len(words) < 4:
                raise ReadError(
                    f"{path}: line {lineno}: expected 'vertex x y z', got {raw.strip()!r}"
                )
            rows.append(
                [
                    parse_number(
                        words[1 + c], path, f"line {lineno}, facet {facet}, column {c + 1}"
                    )
                    for c in range(3)
                ]
            )
            corners_in_facet += 1
        elif key == "endfacet":
            if corners_in_facet != 3:
                raise ReadError(
                    f"{path}: line {facet_start}: facet {facet} has {corners_in_facet} vertices; "
                    "STL facets are triangles"
                )
            in_facet = False
            facet += 1
    if in_facet:
        raise ReadError(f"{path}: line {lineno}: file ends inside facet {facet} (truncated)")
    return np.array(rows, dtype=np.float64).reshape(-1, 3)


def _load(path: Path) -> tuple[np.ndarray, np.ndarray, str]:
    data = read_bytes(path)
    if not data.strip():
        raise ReadError(f"{path}: empty file, no points")
    binary = _is_binary(data)
    corners = _read_binary(data, path) if binary else _read_ascii(data, path)
    if len(corners) == 0:
        raise ReadError(f"{path}: STL file has no facets, no points")
    vertices, faces = merge_duplicate_vertices(corners)
    kind = "binary" if binary else "ascii"
    logger.debug(
        "%s: %s STL, %d facets, %d distinct vertices", path, kind, len(faces), len(vertices)
    )
    return vertices, faces, kind


def read_stl_mesh(path: Path) -> Mesh:
    """Read an STL file as an indexed mesh (identical corner coordinates merged).

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    Mesh
    """
    vertices, faces, _ = _load(path)
    return Mesh(vertices, faces)


def read_stl_points(path: Path) -> PointCloud:
    """Read the distinct corner coordinates of an STL file.

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    PointCloud
    """
    vertices, _, _ = _load(path)
    return PointCloud(vertices, source=str(path), format="stl", n_rows=len(vertices))


def _face_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    tri = vertices[faces]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    np.divide(normals, length, out=normals, where=length > 0)
    normals[length[:, 0] == 0] = 0.0
    return normals


def write_stl_mesh(fh: BinaryIO, mesh, *, binary: bool = True) -> None:
    """Write an STL triangle soup with unit facet normals.

    Parameters
    ----------
    fh : BinaryIO
        Open output.
    mesh : MeshArrays
        Validated vertices and faces.
    binary : bool
        Binary (float32 coordinates) if True, else ASCII (17 significant digits).
    """
    vertices, faces = mesh.vertices, mesh.faces
    normals = _face_normals(vertices, faces)
    if binary:
        if len(faces) >= 2**32:
            raise InputError(f"binary STL cannot hold {len(faces)} facets")
        header = b"binary STL written by crustmesh".ljust(80, b" ")
        fh.write(header)
        fh.write(np.uint32(len(faces)).astype("<u4").tobytes())
        records = np.zeros(len(faces), dtype=_RECORD)
        records["normal"] = normals
        records["corners"] = vertices[faces]
        fh.write(records.tobytes())
        return
    fh.write(b"solid crustmesh\n")
    if len(faces):
        table = np.concatenate([normals[:, None, :], vertices[faces]], axis=1).reshape(-1, 12)
        fmt = (
            "facet normal %.9g %.9g %.9g\n outer loop\n"
            "  vertex %.17g %.17g %.17g\n  vertex %.17g %.17g %.17g\n"
            "  vertex %.17g %.17g %.17g\n endloop\nendfacet"
        )
        write_rows(fh, table, fmt)
    fh.write(b"endsolid crustmesh\n")


register_reader(".stl", name="stl", points=read_stl_points, mesh=read_stl_mesh)
register_writer(".stl", name="stl", mesh=write_stl_mesh)
