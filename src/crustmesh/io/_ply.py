"""Stanford PLY: ASCII, binary_little_endian and binary_big_endian; the header through `plyfile`.

Reading takes the ``vertex`` element's x, y, z (from any PLY: meshes, point clouds, range scans
with extra elements such as ``range_grid``), and for meshes the ``face`` element's vertex index
lists, fan-triangulated, and an ``edge`` element's vertex1, vertex2. Other vertex properties
become ``vertex_data`` (``nx ny nz`` as ``"normal"``, ``red green blue [alpha]`` as ``"color"``,
``name_0 .. name_{k-1}`` as one (N, k) array ``"name"``); other scalar face properties become
``face_data``.

plyfile parses the header and decodes whatever is irregular (lists of varying length, records
spread over lines), with errors that name the element, record and property. Regular bodies
take a vectorised path first, because plyfile loops in Python over ASCII records and over
binary lists (and reads every element, where points need only the vertices): binary elements
whose lists all have one length are one `numpy.frombuffer`, and ASCII elements one
`numpy.loadtxt` each. Element counts are checked against the file size before anything is
allocated. Writing is ours too: plyfile writes list properties one record at a time.
"""

from __future__ import annotations

import io
import re
import warnings
from pathlib import Path
from typing import BinaryIO, NamedTuple

import numpy as np
import plyfile

from .. import interop
from .._mesh import Mesh
from ..errors import CrustmeshWarning, InputError, ReadError
from ._common import (
    check_finite,
    fan_triangulate,
    has_blank_line,
    loadtxt_fast,
    read_bytes,
    write_rows,
)
from ._pointcloud import PointCloud
from ._registry import register_reader, register_writer

_END_HEADER = re.compile(rb"^end_header[ \t]*(\r\n|\n|\r|$)", re.MULTILINE)


class _List(NamedTuple):
    """A list property of one element: `counts` items per record, concatenated in `flat`."""

    counts: np.ndarray
    flat: np.ndarray


def _is_list(prop: plyfile.PlyProperty) -> bool:
    return isinstance(prop, plyfile.PlyListProperty)


def _parse_header(data: bytes, path: Path) -> tuple[plyfile.PlyData, int, int]:
    """Return plyfile's header, the body's byte offset and the number of header lines."""
    if not data.strip():
        raise ReadError(f"{path}: empty file, no points")
    if not data.startswith(b"ply"):
        raise ReadError(f"{path}: not a PLY file: it does not start with 'ply' ({data[:16]!r})")
    if _END_HEADER.search(data) is None:
        raise ReadError(f"{path}: PLY header has no 'end_header' line")
    stream = io.BytesIO(data)
    try:
        ply = plyfile.PlyData._parse_header(stream)  # PlyData.read's first step
    except plyfile.PlyHeaderParseError as exc:
        lines = data[: stream.tell()].decode("ascii", errors="replace").splitlines()
        got = lines[exc.line - 1].strip() if exc.line and exc.line <= len(lines) else ""
        raise ReadError(f"{path}: header line {exc.line}: {exc.message} (got {got!r})") from None
    except UnicodeDecodeError as exc:
        raise ReadError(f"{path}: PLY header is not ASCII: {exc}") from None
    except ValueError as exc:  # plyfile's checks of the whole header: repeated names
        raise ReadError(f"{path}: invalid PLY header: {exc}") from None
    for element in ply.elements:
        if element.count < 0:
            raise ReadError(f"{path}: PLY element {element.name!r} has count {element.count}")
        for prop in filter(_is_list, element.properties):
            if prop.len_dtype[0] == "f":
                raise ReadError(f"{path}: list count type {str(prop).split()[2]!r} of property "
                                f"{prop.name!r} of element {element.name!r} must be an integer "
                                "type")
    return ply, stream.tell(), data[: stream.tell()].count(b"\n") or 1


def _check_sizes(ply: plyfile.PlyData, available: int, path: Path) -> None:
    """Refuse element counts the body cannot hold, before anything is allocated for them."""
    remaining = available + 1 if ply.text else available  # the last line may lack its newline
    for element in ply.elements:
        size = 2 * len(element.properties) if ply.text else sum(  # a value and a separator
            np.dtype(p.len_dtype if _is_list(p) else p.val_dtype).itemsize
            for p in element.properties)
        need = element.count * size
        if need > remaining:
            least = "at least " if ply.text or any(map(_is_list, element.properties)) else ""
            raise ReadError(
                f"{path}: truncated {'ASCII' if ply.text else 'binary'} PLY: element "
                f"{element.name!r} declares {element.count} records of {least}{size} bytes "
                f"({need} bytes) but only {max(remaining, 0)} bytes remain"
            )
        remaining -= need


def _empty(element: plyfile.PlyElement) -> dict:
    return {p.name: _List(np.zeros(0, np.int64), np.zeros(0, p.val_dtype)) if _is_list(p)
            else np.zeros(0, p.val_dtype) for p in element.properties}


def _binary_fast(data: bytes, ply: plyfile.PlyData, offset: int, upto: int) -> dict | None:
    """Decode elements ``0 .. upto`` when their lists each have one length; else None."""
    result = {}
    for element in ply.elements[: upto + 1]:
        if element.count == 0:
            result[element.name] = _empty(element)
            continue
        fields, pos = [], offset
        for prop in element.properties:
            item = np.dtype(ply.byte_order + prop.val_dtype)
            if not _is_list(prop):
                fields.append((prop.name, item))
                pos += item.itemsize
                continue
            len_dtype = np.dtype(ply.byte_order + prop.len_dtype)
            if pos + len_dtype.itemsize > len(data):
                return None
            n = max(int(np.frombuffer(data, len_dtype, 1, pos)[0]), 0)
            fields += [(prop.name + "\nlen", len_dtype), (prop.name, item, (n,))]
            pos += len_dtype.itemsize + n * item.itemsize
        dtype = np.dtype(fields)
        if element.count * dtype.itemsize > len(data) - offset:
            return None  # lists of varying lengths may still fit: plyfile decides
        records = np.frombuffer(data, dtype, element.count, offset)
        values = {}
        for prop in element.properties:
            values[prop.name] = records[prop.name]
            if _is_list(prop):
                counts = records[prop.name + "\nlen"].astype(np.int64)
                if (counts != counts[0]).any():
                    return None
                values[prop.name] = _List(counts, records[prop.name].reshape(-1))
        result[element.name] = values
        offset += element.count * dtype.itemsize
    return result


def _ascii_fast(data: bytes, ply: plyfile.PlyData, offset: int, upto: int) -> dict | None:
    """Decode elements ``0 .. upto`` when each record is one line of one shape; else None."""
    body = data[offset:]
    if has_blank_line(body.rstrip()):
        return None  # loadtxt skips blank lines: records and line numbers would not correspond
    result, line = {}, 0
    for element in ply.elements[: upto + 1]:
        if element.count == 0:
            result[element.name] = _empty(element)
            continue
        table = loadtxt_fast(body, usecols=None, comments=None, skiprows=line,
                             max_rows=element.count)
        if table is None:
            return None
        values, col = {}, 0
        for prop in element.properties:
            if col >= table.shape[1]:
                return None
            if not _is_list(prop):
                values[prop.name] = _cast(table[:, col], prop.val_dtype)
                col += 1
                continue
            counts, n = table[:, col], int(table[0, col])
            if (counts != n).any() or n < 0 or col + 1 + n > table.shape[1]:
                return None
            flat = _cast(table[:, col + 1 : col + 1 + n].reshape(-1), prop.val_dtype)
            values[prop.name] = None if flat is None else _List(counts.astype(np.int64), flat)
            col += 1 + n
        if col != table.shape[1] or any(v is None for v in values.values()):
            return None
        result[element.name] = values
        line += element.count
    return result


def _cast(values: np.ndarray, code: str) -> np.ndarray | None:
    """`values` as `code`; None where an integer property holds a non-integer or too big value."""
    if code[0] != "f":
        info = np.iinfo(code)
        if not (np.isfinite(values).all() and (values == np.round(values)).all()
                and values.min(initial=0) >= info.min and values.max(initial=0) <= info.max):
            return None
    return values.astype(code)


def _plyfile_read(data: bytes, ply: plyfile.PlyData, path: Path, n_lines: int) -> dict:
    """Decode the whole body with plyfile; translate its errors into ReadErrors."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # integer overflow in a bad value
            full = plyfile.PlyData.read(io.BytesIO(data), mmap=False)
    except plyfile.PlyElementParseError as exc:
        raise _element_error(exc, data, ply, path, n_lines) from None
    except (ValueError, TypeError, OverflowError) as exc:
        raise ReadError(f"{path}: not a readable PLY body: {exc}") from None
    result = {}
    for element in full.elements:
        values = {}
        for prop in element.properties:
            column = element.data[prop.name]
            if _is_list(prop):
                counts = np.fromiter(map(len, column), np.int64, len(column))
                flat = np.concatenate(list(column)) if len(column) else np.zeros(0)
                values[prop.name] = _List(counts, flat.astype(prop.val_dtype))
            else:
                values[prop.name] = np.asarray(column)
        result[element.name] = values
    return result


def _element_error(exc, data: bytes, ply: plyfile.PlyData, path: Path, n_lines: int):
    """Build a ReadError naming the element, record, property and (ASCII) line and value."""
    element, row, prop = exc.element, exc.row, exc.prop
    if element is None or row is None:
        return ReadError(f"{path}: {exc}")
    if exc.message == "early end-of-file":
        return ReadError(
            f"{path}: truncated {'ASCII' if ply.text else 'binary'} PLY: element "
            f"{element.name!r} declares {element.count} records but the file ends in record {row}"
        )
    where = f"element {element.name!r} record {row}" + (
        f" property {prop.name!r}" if prop is not None else "")
    if not ply.text:
        return ReadError(f"{path}: {where}: {exc.message}")
    before = ply.elements[: [e.name for e in ply.elements].index(element.name)]
    lineno = n_lines + sum(e.count for e in before) + row + 1
    lines = data.decode("ascii", errors="replace").splitlines()
    text = lines[lineno - 1].strip() if lineno <= len(lines) else ""
    if (exc.message == "malformed input" and prop is not None
            and not any(map(_is_list, element.properties))):
        tokens = text.split()
        column = [p.name for p in element.properties].index(prop.name)
        if column < len(tokens):
            return ReadError(f"{path}: line {lineno}: {where}: {tokens[column]!r} is not a number")
    return ReadError(f"{path}: line {lineno}: {where}: {exc.message}: {text!r}")


def read_ply(path: Path, *, faces: bool = True) -> Mesh:
    """Read a PLY mesh or point cloud: vertices and their other properties, faces, edges.

    ``faces`` is (0, 3) without a ``face`` element (or with `faces` False); ``edges`` holds an
    ``edge`` element's vertex1, vertex2.
    """
    points, mesh_faces, vertex_data, face_data, edges = _load(path, faces)
    return Mesh(points, mesh_faces, vertex_data=vertex_data, face_data=face_data, edges=edges)


def read_ply_points(path: Path) -> PointCloud:
    """Read the ``vertex`` element of a PLY file (without building a Mesh)."""
    points, _, vertex_data, _, _ = _load(path, False)
    return PointCloud(np.ascontiguousarray(points), source=str(path), format="ply",
                      point_data=vertex_data)


def _load(path: Path, faces: bool) -> tuple:
    data = read_bytes(path)
    ply, offset, n_lines = _parse_header(data, path)
    names = [e.name for e in ply.elements]
    if "vertex" not in names:
        raise ReadError(
            f"{path}: PLY file has no 'vertex' element (elements: {', '.join(names) or 'none'})")
    vi = names.index("vertex")
    vertex = ply.elements[vi]
    for axis in "xyz":
        prop = next((p for p in vertex.properties if p.name == axis), None)
        if prop is None:
            raise ReadError(f"{path}: PLY element 'vertex' has no property {axis!r} "
                            f"(properties: {', '.join(p.name for p in vertex.properties)})")
        if _is_list(prop):
            raise ReadError(f"{path}: PLY vertex property {axis!r} is a list, expected a scalar")
    if vertex.count == 0:
        raise ReadError(f"{path}: PLY element 'vertex' has 0 records, no points")
    _check_sizes(ply, len(data) - offset, path)
    upto = max([vi] + [names.index(n) for n in ("face", "edge") if faces and n in names])
    elements = (_ascii_fast if ply.text else _binary_fast)(data, ply, offset, upto)
    if elements is None:
        elements = _plyfile_read(data, ply, path, n_lines)
    points = np.column_stack([np.asarray(elements["vertex"][a], np.float64) for a in "xyz"])
    first = n_lines + 1 + sum(e.count for e in ply.elements[:vi])
    check_finite(points, path, lambda row: f"vertex {row}" + (
        f" (line {first + row})" if ply.text else ""))
    mesh_faces, face_data = np.zeros((0, 3), np.int64), {}
    if faces and "face" in names:
        mesh_faces, face_data = _faces(elements["face"], len(points), path)
    edges = _edges(elements.get("edge") if faces else None, len(points), path)
    return points, mesh_faces, _group_vertex_data(elements["vertex"]), face_data, edges


def _faces(values: dict, n_points: int, path: Path) -> tuple[np.ndarray, dict]:
    """Fan-triangulated ``face`` lists and the scalar face properties, repeated per triangle."""
    lists = [n for n, v in values.items() if isinstance(v, _List)]
    key = next((n for n in ("vertex_indices", "vertex_index") if n in lists),
               lists[0] if len(lists) == 1 else None)
    if key is None:
        raise ReadError(f"{path}: PLY element 'face' has no 'vertex_indices' list property "
                        f"(properties: {', '.join(values)})")
    counts, corners = values[key].counts, values[key].flat.astype(np.int64)
    if (counts < 3).any():
        row = int(np.flatnonzero(counts < 3)[0])
        raise ReadError(f"{path}: PLY face {row} has {int(counts[row])} vertices; a face needs "
                        "at least 3")
    outside = (corners < 0) | (corners >= n_points)
    if outside.any():
        bad = int(np.repeat(np.arange(len(counts)), counts)[np.flatnonzero(outside)[0]])
        start = int(counts[:bad].sum())
        raise ReadError(f"{path}: PLY face {bad} has vertex indices "
                        f"{corners[start : start + int(counts[bad])].tolist()}, out of range "
                        f"for {n_points} vertices")
    face_data = {n: np.repeat(v, counts - 2) for n, v in values.items() if n not in lists}
    return fan_triangulate(counts, corners), face_data


def _group_vertex_data(values: dict) -> dict[str, np.ndarray]:
    """Vertex properties but x, y, z; ``name_0 .. name_{k-1}`` as one (N, k) array "name".

    Normals and colours are joined by `crustmesh.interop.group_fields`.
    """
    fields = {n: v for n, v in values.items()
              if n not in ("x", "y", "z") and not isinstance(v, _List)}
    for name in [n for n in fields if n.endswith("_0") and n[:-2] not in fields]:
        stem = name[:-2]
        members = [n for n in fields if re.fullmatch(rf"{re.escape(stem)}_\d+", n)]
        group = [f"{stem}_{i}" for i in range(len(members))]
        if len(members) > 1 and set(members) == set(group):
            fields[stem] = np.column_stack([fields.pop(member) for member in group])
    return interop.group_fields(fields)


def _edges(values: dict | None, n_points: int, path: Path) -> np.ndarray:
    """(E, 2) int64 rows of an ``edge`` element's vertex1, vertex2 ((0, 2) without one)."""
    if values is None:
        return np.zeros((0, 2), dtype=np.int64)
    if any(isinstance(values.get(k), (_List, type(None))) for k in ("vertex1", "vertex2")):
        raise ReadError(f"{path}: PLY element 'edge' needs scalar properties 'vertex1' and "
                        f"'vertex2' (properties: {', '.join(values)})")
    edges = np.column_stack([values["vertex1"], values["vertex2"]])
    if not np.issubdtype(edges.dtype, np.integer):
        raise ReadError(f"{path}: PLY edge vertex indices must be integers; got {edges.dtype}")
    edges = edges.astype(np.int64)
    outside = ((edges < 0) | (edges >= n_points)).any(axis=1)
    if outside.any():
        row = int(np.flatnonzero(outside)[0])
        raise ReadError(f"{path}: PLY edge {row} has vertex indices {edges[row].tolist()}, out "
                        f"of range for {n_points} vertices")
    return edges


_CODE_NAMES = {"i1": "char", "u1": "uchar", "i2": "short", "u2": "ushort", "i4": "int",
               "u4": "uint", "f4": "float", "f8": "double"}


def _ply_code(values: np.ndarray) -> str | None:
    """Return the PLY type of `values` (64-bit integers as int when they fit), or None."""
    kind, size = values.dtype.kind, values.dtype.itemsize
    if kind in "bf":
        return "u1" if kind == "b" else "f4" if size <= 4 else "f8"
    if kind in "iu" and f"{kind}{size}" in _CODE_NAMES:
        return f"{kind}{size}"
    if kind in "iu" and (values.size == 0 or (values.min() >= -(2**31)
                                              and values.max() < 2**31)):
        return "i4"
    return None


def _columns(data: dict, n_rows: int, what: str) -> list[tuple[str, str, np.ndarray]]:
    """Per-element arrays as (name, PLY type, column) scalar properties; warns for the rest."""
    cols: list[tuple[str, str, np.ndarray]] = []
    taken = {"x", "y", "z", "vertex_indices"}
    for key, raw in data.items():
        values = np.asarray(raw)
        code = _ply_code(values)
        stem = re.sub(r"\s+", "_", str(key))
        width = values.shape[1] if values.ndim == 2 else 1
        names = [stem] if values.ndim == 1 else [f"{stem}_{i}" for i in range(width)]
        if stem == "normal" and width == 3 and values.ndim == 2:
            names = ["nx", "ny", "nz"]
        if stem in ("color", "colour") and width in (3, 4) and code == "u1":
            names = ["red", "green", "blue", "alpha"][:width]
        problem = (f"expected a ({n_rows},) or ({n_rows}, k) array of numbers, got shape "
                   f"{values.shape} dtype {values.dtype}"
                   if values.ndim not in (1, 2) or len(values) != n_rows or code is None else
                   f"its property names {names} clash with others"
                   if taken.intersection(names) else None)
        if problem:
            warnings.warn(f"{what}[{key!r}] not written to PLY: {problem}", CrustmeshWarning,
                          stacklevel=5)
            continue
        taken.update(names)
        cols += [(name, code, column) for name, column in zip(
            names, values.reshape(n_rows, width).T, strict=True)]
    return cols


def _write(fh: BinaryIO, vertices: np.ndarray, faces: np.ndarray | None, vertex_data: dict,
           face_data: dict, binary: bool, edges: np.ndarray | None = None) -> None:
    elements = [("vertex", [(a, "f8", vertices[:, i]) for i, a in enumerate("xyz")]
                 + _columns(vertex_data, len(vertices), "vertex_data"))]
    if faces is not None:
        if len(vertices) > 2**31 - 1:
            raise InputError(f"PLY int indices cannot address {len(vertices)} vertices")
        elements.append(("face", [("n", "u1", np.full(len(faces), 3))]
                         + [(f"v{i}", "i4", faces[:, i]) for i in range(3)]
                         + _columns(face_data, len(faces), "face_data")))
    if edges is not None and len(edges):
        elements.append(("edge", [(f"vertex{i + 1}", "i4", edges[:, i]) for i in range(2)]))
    lines = ["ply", f"format {'binary_little_endian' if binary else 'ascii'} 1.0",
             "comment written by crustmesh"]
    for name, cols in elements:
        lines.append(f"element {name} {len(cols[0][2])}")
        if name == "face":
            lines.append("property list uchar int vertex_indices")
            cols = cols[4:]
        lines += [f"property {_CODE_NAMES[code]} {prop}" for prop, code, _ in cols]
    fh.write(("\n".join(lines) + "\nend_header\n").encode("ascii"))
    for _, cols in elements:
        if binary:
            block = np.empty(len(cols[0][2]), [(f"c{i}", "<" + c[1]) for i, c in enumerate(cols)])
            for i, (_, _, values) in enumerate(cols):
                block[f"c{i}"] = values
            fh.write(block.data)
        else:
            fmt = " ".join("%.17g" if c == "f8" else "%.9g" if c == "f4" else "%d"
                           for _, c, _ in cols)
            write_rows(fh, np.column_stack([v.astype(np.float64) for _, _, v in cols]), fmt)


def write_ply_mesh(fh: BinaryIO, mesh, *, binary: bool = True) -> None:
    """Write a mesh as PLY: double x y z, extra vertex/face properties, int index lists.

    Loose edges (``mesh.edges``) become an ``edge`` element of int vertex1, vertex2. ASCII
    output has 17 significant digits (exact).
    """
    _write(fh, mesh.vertices, mesh.faces, mesh.vertex_data, mesh.face_data, binary, mesh.edges)


def write_ply_points(fh: BinaryIO, points: np.ndarray, *, binary: bool = True,
                     point_data: dict | None = None) -> None:
    """Write (N, 3) points as a PLY ``vertex`` element with `point_data` as its properties."""
    _write(fh, points, None, point_data or {}, {}, binary)


register_reader(".ply", name="ply", points=read_ply_points, mesh=read_ply)
register_writer(".ply", name="ply", points=write_ply_points, mesh=write_ply_mesh,
                point_data=True)
