"""Object File Format ``.off`` (Geomview): OFF and its COFF, NOFF, CNOFF, STOFF variants.

Layout: the keyword line (``OFF``, ``COFF`` ...), then ``n_vertices n_faces [n_edges]`` (it may
share the keyword's line), then one vertex per line (x y z, then normals, colours or texture
coordinates, which are ignored), then one face per line (``n i1 .. in``, optionally followed by a
colour, which is ignored). ``#`` starts a comment. Binary OFF and 4D / nD variants are rejected.

The vertex and face blocks are parsed by `numpy.loadtxt` when they hold no comment or blank
lines (the usual case); otherwise, and to report errors, line by line.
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
    check_face_indices,
    check_finite,
    fan_triangulate,
    fan_uniform,
    has_blank_line,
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

_KEYWORD = re.compile(r"^(ST)?(C)?(N)?(4)?(n)?OFF$")


def _lines(data: bytes):
    for lineno, raw in enumerate(data.decode("utf-8", errors="replace").splitlines(), start=1):
        cut = raw.find("#")
        yield lineno, raw, (raw if cut < 0 else raw[:cut]).split()


def _header(data: bytes, path: Path) -> tuple[int, int, int]:
    """Return (n_vertices, n_faces, index of the first body line, 0-based)."""
    if not data.strip():
        raise ReadError(f"{path}: empty file, no points")
    keyword_seen = False
    numbers: list[str] = []
    pos = 0
    lineno = 0
    while pos < len(data) and len(numbers) < 2:
        end = data.find(b"\n", pos)
        end = len(data) if end < 0 else end
        raw = data[pos:end].decode("utf-8", errors="replace")
        lineno += 1
        pos = end + 1
        words = raw.split("#", 1)[0].split()
        if not words:
            continue
        if not keyword_seen:
            keyword_seen = True
            match = _KEYWORD.match(words[0])
            if match is None:
                if words[0].replace(".", "").replace("-", "").isdigit():
                    numbers = []  # no keyword: tolerate a bare "nv nf ne" line
                    keyword_seen = True
                else:
                    raise ReadError(
                        f"{path}: line {lineno}: not an OFF file: expected 'OFF' (or COFF, NOFF, "
                        f"...), got {words[0]!r}"
                    )
            else:
                if match.group(4) or match.group(5):
                    raise ReadError(
                        f"{path}: line {lineno}: {words[0]!r} (4D or nD OFF) is not supported; "
                        "only 3D OFF is"
                    )
                words = words[1:]
                if words and words[0].upper() == "BINARY":
                    raise ReadError(
                        f"{path}: line {lineno}: binary OFF is not supported; save as ASCII OFF"
                    )
        numbers.extend(words)
        if len(numbers) >= 2:
            try:
                nv, nf = int(numbers[0]), int(numbers[1])
            except ValueError:
                raise ReadError(
                    f"{path}: line {lineno}: expected 'n_vertices n_faces n_edges', got "
                    f"{' '.join(numbers)!r}"
                ) from None
            if nv < 0 or nf < 0:
                raise ReadError(f"{path}: line {lineno}: negative counts {nv} {nf}")
            return nv, nf, lineno
    raise ReadError(f"{path}: OFF header has no 'n_vertices n_faces n_edges' line")


def _load(path: Path, need_faces: bool) -> tuple[np.ndarray, np.ndarray]:
    data = strip_bom(read_bytes(path))
    nv, nf, body_line = _header(data, path)
    if nv == 0:
        raise ReadError(f"{path}: OFF file declares 0 vertices, no points")
    # Fast path: no comment or blank lines after the header, so blocks are line ranges.
    lines_start = _offset_of_line(data, body_line)
    body = data[lines_start:].rstrip()
    result = None
    if b"#" not in body and not has_blank_line(body):
        result = _load_fast(data, body_line, nv, nf if need_faces else 0, path)
    if result is None:
        result = _load_slow(data, body_line, nv, nf if need_faces else 0, path)
    return result


def _offset_of_line(data: bytes, n_lines: int) -> int:
    pos = 0
    for _ in range(n_lines):
        pos = data.find(b"\n", pos) + 1
        if pos == 0:
            return len(data)
    return pos


def _load_fast(data: bytes, skip: int, nv: int, nf: int, path: Path):
    table = loadtxt_fast(data, usecols=(0, 1, 2), comments=None, skiprows=skip, max_rows=nv)
    if table is None or len(table) != nv or not np.isfinite(table).all():
        return None
    vertices = np.ascontiguousarray(table, dtype=np.float64)
    if nf == 0:
        return vertices, np.zeros((0, 3), dtype=np.int64)
    rows = loadtxt_fast(data, usecols=None, comments=None, skiprows=skip + nv, max_rows=nf)
    if rows is None or len(rows) != nf or rows.shape[1] < 4:
        return None
    n = rows[0, 0]
    if n < 3 or n != int(n) or not (rows[:, 0] == n).all() or rows.shape[1] < 1 + int(n):
        return None
    corners = rows[:, 1 : 1 + int(n)]
    if (corners != np.round(corners)).any() or corners.min() < 0 or corners.max() >= nv:
        return None  # the slow path names the line
    faces = fan_uniform(corners.astype(np.int64))
    return vertices, faces


def _load_slow(data: bytes, body_line: int, nv: int, nf: int, path: Path):
    vertices: list[list[float]] = []
    counts: list[int] = []
    flat: list[int] = []
    for lineno, raw, words in _lines(data):
        if lineno <= body_line or not words:
            continue
        if len(vertices) < nv:
            vertices.append(parse_xyz_fields(words, path, lineno, raw))
            continue
        if len(counts) >= nf:
            break
        n = parse_index(words[0], path, f"line {lineno}, face {len(counts)} corner count")
        if n < 3:
            raise ReadError(
                f"{path}: line {lineno}: face {len(counts)} has {n} vertices; a face needs at "
                "least 3"
            )
        if len(words) < 1 + n:
            raise ReadError(
                f"{path}: line {lineno}: face {len(counts)} declares {n} vertices but lists "
                f"{len(words) - 1}: {raw.strip()!r}"
            )
        idx = [
            parse_index(words[1 + k], path, f"line {lineno}, face {len(counts)}") for k in range(n)
        ]
        bad = [i for i in idx if i < 0 or i >= nv]
        if bad:
            raise ReadError(
                f"{path}: line {lineno}: face {len(counts)} has vertex index {bad[0]}, out of "
                f"range for {nv} vertices"
            )
        counts.append(n)
        flat.extend(idx)
    if len(vertices) < nv:
        raise ReadError(
            f"{path}: OFF header declares {nv} vertices but the file holds {len(vertices)}"
        )
    if len(counts) < nf:
        raise ReadError(f"{path}: OFF header declares {nf} faces but the file holds {len(counts)}")
    points = np.array(vertices, dtype=np.float64).reshape(-1, 3)
    check_finite(points, path)
    faces = fan_triangulate(np.array(counts, dtype=np.int64), np.array(flat, dtype=np.int64))
    return points, faces.reshape(-1, 3)


def read_off_points(path: Path) -> PointCloud:
    """Read the vertices of an OFF file.

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    PointCloud
    """
    points, _ = _load(path, need_faces=False)
    return PointCloud(points, source=str(path), format="off", n_rows=len(points))


def read_off_mesh(path: Path) -> Mesh:
    """Read an OFF mesh; polygons are fan-triangulated.

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    Mesh
    """
    points, faces = _load(path, need_faces=True)
    check_face_indices(faces, len(points), path)
    logger.debug("%s: %d vertices, %d triangles", path, len(points), len(faces))
    return Mesh(points, faces)


def write_off_mesh(fh: BinaryIO, mesh, *, binary: bool = False) -> None:
    """Write an ASCII OFF mesh (17 significant digits: exact).

    Parameters
    ----------
    fh : BinaryIO
        Open output.
    mesh : MeshArrays
        Validated vertices and faces.
    binary : bool
        Ignored: only ASCII OFF is written.
    """
    fh.write(f"OFF\n{len(mesh.vertices)} {len(mesh.faces)} 0\n".encode("ascii"))
    write_rows(fh, mesh.vertices, "%.17g %.17g %.17g")
    if len(mesh.faces):
        table = np.column_stack([np.full(len(mesh.faces), 3, dtype=np.int64), mesh.faces])
        write_rows(fh, table, "%d %d %d %d")


register_reader(".off", name="off", points=read_off_points, mesh=read_off_mesh)
register_writer(".off", name="off", mesh=write_off_mesh)
