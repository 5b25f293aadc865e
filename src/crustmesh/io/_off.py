"""Object File Format ``.off`` (Geomview): OFF and its COFF, NOFF, CNOFF, STOFF variants.

Layout: the keyword line (``OFF``, ``COFF`` ...; it may be missing), then ``n_vertices n_faces
[n_edges]`` (it may share the keyword's line), then one vertex per line (x y z, then normals,
colours or texture coordinates, which are ignored), then one face per line (``n i1 .. in``,
optionally followed by a colour, which is ignored). ``#`` starts a comment. Binary OFF and
4D / nD variants are rejected. meshio reads only plain triangle OFF, 2 times slower.

The vertex and face blocks are parsed by `numpy.loadtxt` when they hold no comment or blank
lines (the usual case); otherwise, and to report errors, line by line.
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
    has_blank_line,
    loadtxt_fast,
    parse_index,
    parse_xyz_fields,
    read_text,
    write_rows,
)
from ._registry import register_reader, register_writer

_KEYWORD = re.compile(r"^(ST)?(C)?(N)?(4)?(n)?OFF$")


def _header(lines, path: Path) -> tuple[int, int, int]:
    """Return (n_vertices, n_faces, the line number of the counts)."""
    numbers: list[str] = []
    for index, (lineno, _, words) in enumerate(lines):
        if index == 0 and not words[0].replace(".", "").replace("-", "").isdigit():
            match = _KEYWORD.match(words[0])
            if match is None:
                raise ReadError(f"{path}: line {lineno}: not an OFF file: expected 'OFF' (or "
                                f"COFF, NOFF, ...), got {words[0]!r}")
            if match.group(4) or match.group(5):
                raise ReadError(f"{path}: line {lineno}: {words[0]!r} (4D or nD OFF) is not "
                                "supported; only 3D OFF is")
            words = words[1:]
            if words[:1] and words[0].upper() == "BINARY":
                raise ReadError(f"{path}: line {lineno}: binary OFF is not supported; save as "
                                "ASCII OFF")
        numbers += words
        if len(numbers) >= 2:
            try:
                nv, nf = int(numbers[0]), int(numbers[1])
            except ValueError:
                raise ReadError(f"{path}: line {lineno}: expected 'n_vertices n_faces "
                                f"n_edges', got {' '.join(numbers)!r}") from None
            if nv <= 0 or nf < 0:
                what = "0 vertices, no points" if nv == 0 else f"negative counts {nv} {nf}"
                raise ReadError(f"{path}: line {lineno}: OFF file declares {what}")
            return nv, nf, lineno
    raise ReadError(f"{path}: OFF header has no 'n_vertices n_faces n_edges' line")


def _fast(body: bytes, nv: int, nf: int):
    vertices = loadtxt_fast(body, comments=None, max_rows=nv, finite=True)
    if vertices is None or nf == 0:
        return None if vertices is None else (vertices, np.zeros((0, 3), np.int64))
    rows = loadtxt_fast(body, usecols=None, comments=None, skiprows=nv, max_rows=nf)
    if rows is None or rows.shape[1] < 4:
        return None
    n = int(rows[0, 0])
    corners = rows[:, 1 : 1 + n]
    if (n < 3 or not (rows[:, 0] == n).all() or rows.shape[1] < 1 + n
            or (corners != np.round(corners)).any() or corners.min() < 0 or corners.max() >= nv):
        return None  # the slow path names the line
    return vertices, fan_triangulate(np.full(nf, n), corners.reshape(-1).astype(np.int64))


def _slow(lines, path: Path, nv: int, nf: int):
    vertices, counts, flat = [], [], []
    for lineno, raw, words in lines:
        if len(vertices) < nv:
            vertices.append(parse_xyz_fields(words, path, lineno, raw))
            continue
        if len(counts) == nf:
            break
        where = f"line {lineno}: face {len(counts)}"
        n = parse_index(words[0], path, f"{where} corner count")
        if n < 3 or len(words) < 1 + n:
            raise ReadError(f"{path}: {where} has {n} vertices; a face needs at least 3" if n < 3
                            else f"{path}: {where} declares {n} vertices but lists "
                            f"{len(words) - 1}: {raw.strip()!r}")
        index = [parse_index(token, path, where) for token in words[1 : 1 + n]]
        bad = [i for i in index if not 0 <= i < nv]
        if bad:
            raise ReadError(f"{path}: {where} has vertex index {bad[0]}, out of range for {nv} "
                            "vertices")
        counts.append(n)
        flat += index
    for what, have, declared in (("vertices", len(vertices), nv), ("faces", len(counts), nf)):
        if have < declared:
            raise ReadError(f"{path}: OFF header declares {declared} {what} but the file holds "
                            f"{have}")
    return np.array(vertices), fan_triangulate(np.array(counts, np.int64), flat)


def read_off(path: Path, *, faces: bool = True) -> Mesh:
    """Read an OFF mesh; polygons are fan-triangulated."""
    data = read_text(path)
    lines = data_lines(data)
    nv, nf, counts_line = _header(lines, path)
    nf = nf if faces else 0
    parts = data.split(b"\n", counts_line)
    body = parts[-1] if len(parts) > counts_line else b""
    result = _fast(body, nv, nf) if b"#" not in body and not has_blank_line(body.rstrip()) else None
    return Mesh(*(result or _slow(lines, path, nv, nf)))


def write_off(fh: BinaryIO, mesh, *, binary: bool = False) -> None:
    """Write an ASCII OFF mesh (17 significant digits: exact); `binary` is ignored."""
    fh.write(f"OFF\n{len(mesh.vertices)} {len(mesh.faces)} 0\n".encode("ascii"))
    write_rows(fh, mesh.vertices, "%.17g %.17g %.17g")
    write_rows(fh, np.column_stack([np.full(len(mesh.faces), 3), mesh.faces]), "%d %d %d %d")


register_reader(".off", name="off", mesh=read_off)
register_writer(".off", name="off", mesh=write_off)
