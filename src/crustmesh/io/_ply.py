"""Stanford PLY: ASCII, binary_little_endian and binary_big_endian.

Reading takes the ``vertex`` element's x, y, z (from any PLY: meshes, point clouds, range scans
with extra elements such as ``range_grid``), and for meshes the ``face`` element's vertex index
lists, fan-triangulated. Other vertex properties become ``Mesh.vertex_data`` (``nx ny nz`` as
``"normal"``, ``red green blue [alpha]`` as ``"color"``, ``name_0 .. name_{k-1}`` as one (N, k)
array ``"name"``); other scalar face properties become ``Mesh.face_data``.

Binary elements whose properties are all scalars are read with one `numpy.frombuffer`; list
properties of fixed length (triangles) too, after a check that every count agrees; only
variable-length lists are walked record by record. ASCII elements are parsed by `numpy.loadtxt`
when each record is on its own line, and token by token (to report the line) otherwise.
"""

from __future__ import annotations

import logging
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import BinaryIO

import numpy as np

from .._mesh import Mesh
from ..errors import CrustmeshWarning, InputError, ReadError
from ._common import (
    check_face_indices,
    check_finite,
    fan_triangulate,
    loadtxt_fast,
    read_bytes,
    write_rows,
)
from ._pointcloud import PointCloud
from ._registry import register_reader, register_writer

logger = logging.getLogger(__name__)

_TYPES = {
    "char": "i1",
    "int8": "i1",
    "uchar": "u1",
    "uint8": "u1",
    "short": "i2",
    "int16": "i2",
    "ushort": "u2",
    "uint16": "u2",
    "int": "i4",
    "int32": "i4",
    "uint": "u4",
    "uint32": "u4",
    "float": "f4",
    "float32": "f4",
    "double": "f8",
    "float64": "f8",
}
_FORMATS = {"ascii": "", "binary_little_endian": "<", "binary_big_endian": ">"}
_END_HEADER = re.compile(rb"^end_header[ \t]*(\r\n|\n|\r|$)", re.MULTILINE)


@dataclass
class _Property:
    name: str
    code: str  # numpy type code without byte order, e.g. "f4"
    count_code: str | None = None  # list properties: the type of the count

    @property
    def is_list(self) -> bool:
        return self.count_code is not None


@dataclass
class _Element:
    name: str
    count: int
    properties: list[_Property] = field(default_factory=list)

    @property
    def scalar_only(self) -> bool:
        return not any(p.is_list for p in self.properties)


@dataclass
class _Header:
    format: str
    elements: list[_Element]
    data_offset: int
    n_lines: int


@dataclass
class _ListData:
    """A list property of one element: `counts` items per record, concatenated in `flat`."""

    counts: np.ndarray
    flat: np.ndarray


def _type_code(token: str, path: Path, lineno: int, prop: str, element: str) -> str:
    code = _TYPES.get(token)
    if code is None:
        names = ", ".join(sorted(_TYPES))
        raise ReadError(
            f"{path}: header line {lineno}: unsupported PLY property type {token!r} for "
            f"property {prop!r} of element {element!r}; supported types: {names}"
        )
    return code


def _parse_header(data: bytes, path: Path) -> _Header:
    if not data.strip():
        raise ReadError(f"{path}: empty file, no points")
    if not data.startswith(b"ply"):
        raise ReadError(f"{path}: not a PLY file: it does not start with 'ply' (got {data[:16]!r})")
    match = _END_HEADER.search(data)
    if match is None:
        raise ReadError(f"{path}: PLY header has no 'end_header' line")
    header_text = data[: match.start()].decode("ascii", errors="replace")
    lines = header_text.splitlines()
    fmt: str | None = None
    elements: list[_Element] = []
    for lineno, line in enumerate(lines, start=1):
        words = line.split()
        if not words or words[0] in ("ply", "comment", "obj_info"):
            continue
        key = words[0]
        if key == "format":
            if len(words) < 2 or words[1] not in _FORMATS:
                got = words[1] if len(words) > 1 else ""
                raise ReadError(
                    f"{path}: header line {lineno}: unknown PLY format {got!r}; expected one of "
                    f"{', '.join(_FORMATS)}"
                )
            fmt = words[1]
        elif key == "element":
            if len(words) != 3 or not words[2].isdigit():
                raise ReadError(
                    f"{path}: header line {lineno}: expected 'element <name> <count>', got "
                    f"{line.strip()!r}"
                )
            elements.append(_Element(words[1], int(words[2])))
        elif key == "property":
            if not elements:
                raise ReadError(
                    f"{path}: header line {lineno}: property {line.strip()!r} before any element"
                )
            element = elements[-1]
            if len(words) >= 2 and words[1] == "list":
                if len(words) != 5:
                    raise ReadError(
                        f"{path}: header line {lineno}: expected 'property list <count type> "
                        f"<item type> <name>', got {line.strip()!r}"
                    )
                count_code = _type_code(words[2], path, lineno, words[4], element.name)
                if count_code[0] == "f":
                    raise ReadError(
                        f"{path}: header line {lineno}: list count type {words[2]!r} of property "
                        f"{words[4]!r} must be an integer type"
                    )
                code = _type_code(words[3], path, lineno, words[4], element.name)
                element.properties.append(_Property(words[4], code, count_code))
            else:
                if len(words) != 3:
                    raise ReadError(
                        f"{path}: header line {lineno}: expected 'property <type> <name>', got "
                        f"{line.strip()!r}"
                    )
                code = _type_code(words[1], path, lineno, words[2], element.name)
                element.properties.append(_Property(words[2], code))
        else:
            raise ReadError(f"{path}: header line {lineno}: unknown PLY keyword {key!r}")
    if fmt is None:
        raise ReadError(f"{path}: PLY header has no 'format' line")
    return _Header(fmt, elements, match.end(), len(lines) + 1)


def _element_index(header: _Header, name: str) -> int | None:
    for i, element in enumerate(header.elements):
        if element.name == name:
            return i
    return None


# ----------------------------------------------------------------------------- binary


def _read_binary(
    data: bytes, header: _Header, path: Path, upto: int
) -> dict[str, dict[str, np.ndarray | _ListData]]:
    """Decode the elements ``0 .. upto`` of a binary PLY body."""
    order = _FORMATS[header.format]
    offset = header.data_offset
    result: dict[str, dict[str, np.ndarray | _ListData]] = {}
    for element in header.elements[: upto + 1]:
        if element.scalar_only:
            values, offset = _binary_scalars(data, offset, element, order, path)
        else:
            values, offset = _binary_lists(data, offset, element, order, path)
        result[element.name] = values
    return result


def _truncated(path: Path, element: _Element, detail: str) -> ReadError:
    return ReadError(f"{path}: truncated binary PLY: element {element.name!r} {detail}")


def _binary_scalars(data: bytes, offset: int, element: _Element, order: str, path: Path):
    dtype = np.dtype([(f"p{i}", order + p.code) for i, p in enumerate(element.properties)])
    need = element.count * dtype.itemsize
    have = len(data) - offset
    if need > have:
        raise _truncated(
            path,
            element,
            f"declares {element.count} records of {dtype.itemsize} bytes ({need} bytes) but only "
            f"{have} bytes remain in the file",
        )
    records = np.frombuffer(data, dtype=dtype, count=element.count, offset=offset)
    values = {p.name: records[f"p{i}"] for i, p in enumerate(element.properties)}
    return values, offset + need


def _binary_lists(data: bytes, offset: int, element: _Element, order: str, path: Path):
    # Fast path: every list in every record has the length it has in the first record.
    if element.count == 0:
        return {
            p.name: _ListData(np.zeros(0, np.int64), np.zeros(0, p.code))
            if p.is_list
            else np.zeros(0, p.code)
            for p in element.properties
        }, offset
    fields = []
    pos = offset
    for i, prop in enumerate(element.properties):
        if prop.is_list:
            count_dtype = np.dtype(order + prop.count_code)
            if pos + count_dtype.itemsize > len(data):
                raise _truncated(path, element, "record 0 is cut off")
            n = int(np.frombuffer(data, count_dtype, 1, pos)[0])
            item = np.dtype(order + prop.code)
            fields.append((f"c{i}", count_dtype))
            if n > 0:
                fields.append((f"p{i}", item, (n,)))
            pos += count_dtype.itemsize + max(n, 0) * item.itemsize
        else:
            dtype = np.dtype(order + prop.code)
            fields.append((f"p{i}", dtype))
            pos += dtype.itemsize
    dtype = np.dtype(fields)
    need = element.count * dtype.itemsize
    if need <= len(data) - offset:
        records = np.frombuffer(data, dtype=dtype, count=element.count, offset=offset)
        uniform = all(
            (records[f"c{i}"] == records[f"c{i}"][0]).all()
            for i, p in enumerate(element.properties)
            if p.is_list
        )
        if uniform:
            values: dict[str, np.ndarray | _ListData] = {}
            for i, prop in enumerate(element.properties):
                if prop.is_list:
                    counts = records[f"c{i}"].astype(np.int64)
                    if f"p{i}" in records.dtype.names:
                        flat = records[f"p{i}"].reshape(-1)
                    else:
                        flat = np.zeros(0, prop.code)
                    values[prop.name] = _ListData(counts, flat)
                else:
                    values[prop.name] = records[f"p{i}"]
            return values, offset + need
    return _binary_lists_walk(data, offset, element, order, path)


def _binary_lists_walk(data: bytes, offset: int, element: _Element, order: str, path: Path):
    """Variable-length lists: find each record's offsets in a loop, then gather vectorised."""
    byteorder = "big" if order == ">" else "little"
    size = len(data)
    props = element.properties
    plan = []  # per property: (is_list, count size, signed count, item size)
    for prop in props:
        if prop.is_list:
            cd = np.dtype(prop.count_code)
            plan.append((True, cd.itemsize, cd.kind == "i", np.dtype(prop.code).itemsize))
        else:
            plan.append((False, np.dtype(prop.code).itemsize, False, 0))
    starts = [[] for _ in props]
    counts = [[] for _ in props]
    pos = offset
    for record in range(element.count):
        for j, (is_list, csize, signed, isize) in enumerate(plan):
            if is_list:
                if pos + csize > size:
                    raise _truncated(
                        path,
                        element,
                        f"declares {element.count} records but the file ends in record {record}",
                    )
                n = int.from_bytes(data[pos : pos + csize], byteorder, signed=signed)
                if n < 0:
                    raise ReadError(
                        f"{path}: element {element.name!r} record {record}: list "
                        f"{props[j].name!r} has negative length {n}"
                    )
                pos += csize
                starts[j].append(pos)
                counts[j].append(n)
                pos += n * isize
            else:
                starts[j].append(pos)
                pos += csize
        if pos > size:
            raise _truncated(
                path,
                element,
                f"declares {element.count} records but the file ends in record {record}",
            )
    raw = np.frombuffer(data, dtype=np.uint8)
    values: dict[str, np.ndarray | _ListData] = {}
    for j, prop in enumerate(props):
        item = np.dtype(order + prop.code)
        begin = np.asarray(starts[j], dtype=np.int64)
        if prop.is_list:
            n = np.asarray(counts[j], dtype=np.int64)
            total = int(n.sum())
            first = np.repeat(begin, n)
            within = np.arange(total, dtype=np.int64) - np.repeat(np.cumsum(n) - n, n)
            item_starts = first + within * item.itemsize
        else:
            n = None
            item_starts = begin
        gather = item_starts[:, None] + np.arange(item.itemsize)
        flat = raw[gather].reshape(-1).view(item) if len(item_starts) else np.zeros(0, item)
        values[prop.name] = _ListData(n, flat) if n is not None else flat
    return values, pos


# ----------------------------------------------------------------------------- ascii


def _read_ascii(
    data: bytes, header: _Header, path: Path, upto: int
) -> dict[str, dict[str, np.ndarray | _ListData]]:
    """Decode elements ``0 .. upto`` of an ASCII PLY body."""
    body = data[header.data_offset :]
    # The fast path assumes one record per line, with no blank lines in between.
    if not re.search(rb"(?:^|\n)[ \t\r]*\n", body.rstrip()):
        result = {}
        line = 0
        for element in header.elements[: upto + 1]:
            values = _ascii_fast(body, line, element)
            if values is None:
                break
            result[element.name] = values
            line += element.count
        else:
            return result
    return _ascii_slow(body, header, path, upto)


def _ascii_fast(body: bytes, first_line: int, element: _Element):
    if element.count == 0:
        return {
            p.name: _ListData(np.zeros(0, np.int64), np.zeros(0, p.code))
            if p.is_list
            else np.zeros(0, p.code)
            for p in element.properties
        }
    table = loadtxt_fast(
        body, usecols=None, comments=None, skiprows=first_line, max_rows=element.count
    )
    if table is None or table.shape[0] != element.count:
        return None
    try:
        return _split_table(table, element)
    except ValueError:  # a non-integer where an integer belongs: let the slow path say where
        return None


def _split_table(table: np.ndarray, element: _Element):
    values: dict[str, np.ndarray | _ListData] = {}
    col = 0
    for prop in element.properties:
        if col >= table.shape[1]:
            return None
        if prop.is_list:
            counts = table[:, col]
            n = counts[0]
            if not (counts == n).all() or n < 0 or n != int(n):
                return None
            n = int(n)
            items = table[:, col + 1 : col + 1 + n]
            if items.shape[1] != n:
                return None
            values[prop.name] = _ListData(
                counts.astype(np.int64), _cast(items.reshape(-1), prop.code)
            )
            col += 1 + n
        else:
            values[prop.name] = _cast(table[:, col], prop.code)
            col += 1
    if col != table.shape[1]:
        return None
    return values


def _cast(values: np.ndarray, code: str) -> np.ndarray:
    if code[0] == "f":
        return values.astype(code)
    if not np.isfinite(values).all() or (values != np.round(values)).any():
        raise ValueError("non-integer value for an integer property")
    return values.astype(code)


def _tokens(body: bytes, first_lineno: int):
    for lineno, line in enumerate(
        body.decode("ascii", errors="replace").splitlines(), start=first_lineno
    ):
        for token in line.split():
            yield lineno, token


def _ascii_slow(body: bytes, header: _Header, path: Path, upto: int):
    stream = _tokens(body, header.n_lines + 1)
    result = {}
    for element in header.elements[: upto + 1]:
        columns: list[list] = [[] for _ in element.properties]
        list_counts: list[list[int]] = [[] for _ in element.properties]
        for record in range(element.count):
            for j, prop in enumerate(element.properties):
                where = f"element {element.name!r} record {record} property {prop.name!r}"
                if prop.is_list:
                    lineno, token = _next(stream, path, element, record)
                    n = _ascii_int(token, path, lineno, where + " (list length)")
                    if n < 0:
                        raise ReadError(f"{path}: line {lineno}: {where}: negative list length {n}")
                    list_counts[j].append(n)
                    for _ in range(n):
                        lineno, token = _next(stream, path, element, record)
                        columns[j].append(_ascii_value(token, prop.code, path, lineno, where))
                else:
                    lineno, token = _next(stream, path, element, record)
                    columns[j].append(_ascii_value(token, prop.code, path, lineno, where))
        values: dict[str, np.ndarray | _ListData] = {}
        for j, prop in enumerate(element.properties):
            flat = np.array(columns[j], dtype=prop.code)
            if prop.is_list:
                values[prop.name] = _ListData(np.array(list_counts[j], dtype=np.int64), flat)
            else:
                values[prop.name] = flat
        result[element.name] = values
    return result


def _next(stream, path: Path, element: _Element, record: int):
    try:
        return next(stream)
    except StopIteration:
        raise ReadError(
            f"{path}: file ends in element {element.name!r} record {record} of "
            f"{element.count} declared"
        ) from None


def _ascii_int(token: str, path: Path, lineno: int, where: str) -> int:
    try:
        return int(token)
    except ValueError:
        raise ReadError(f"{path}: line {lineno}: {where}: {token!r} is not an integer") from None


def _ascii_value(token: str, code: str, path: Path, lineno: int, where: str):
    if code[0] == "f":
        try:
            return float(token)
        except ValueError:
            raise ReadError(f"{path}: line {lineno}: {where}: {token!r} is not a number") from None
    return _ascii_int(token, path, lineno, where)


# ----------------------------------------------------------------------------- reading


def _load(path: Path, need_faces: bool):
    data = read_bytes(path)
    header = _parse_header(data, path)
    vi = _element_index(header, "vertex")
    if vi is None:
        names = ", ".join(e.name for e in header.elements) or "none"
        raise ReadError(f"{path}: PLY file has no 'vertex' element (elements: {names})")
    vertex = header.elements[vi]
    present = {p.name for p in vertex.properties}
    for axis in "xyz":
        if axis not in present:
            raise ReadError(
                f"{path}: PLY element 'vertex' has no property {axis!r} "
                f"(properties: {', '.join(p.name for p in vertex.properties)})"
            )
        prop = next(p for p in vertex.properties if p.name == axis)
        if prop.is_list:
            raise ReadError(f"{path}: PLY vertex property {axis!r} is a list, expected a scalar")
    if vertex.count == 0:
        raise ReadError(f"{path}: PLY element 'vertex' has 0 records, no points")
    fi = _element_index(header, "face") if need_faces else None
    ei = _element_index(header, "edge") if need_faces else None
    upto = max(vi, fi if fi is not None else -1, ei if ei is not None else -1)
    if header.format == "ascii":
        elements = _read_ascii(data, header, path, upto)
    else:
        elements = _read_binary(data, header, path, upto)
    values = elements["vertex"]
    points = np.column_stack([np.asarray(values[a], dtype=np.float64) for a in "xyz"])
    if header.format == "ascii":
        first = header.n_lines + 1 + sum(e.count for e in header.elements[:vi])
        check_finite(points, path, lambda row: f"vertex {row} (line {first + row})")
    else:
        check_finite(points, path, lambda row: f"vertex {row}")
    return header, elements, np.ascontiguousarray(points), fi


def read_ply_points(path: Path) -> PointCloud:
    """Read the x, y, z of the ``vertex`` element of a PLY file.

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    PointCloud
    """
    header, _, points, _ = _load(path, need_faces=False)
    logger.debug("%s: %s PLY, %d vertices", path, header.format, len(points))
    return PointCloud(points, source=str(path), format="ply", n_rows=len(points))


def _group_vertex_data(values: dict) -> dict[str, np.ndarray]:
    names = [n for n, v in values.items() if n not in ("x", "y", "z") and isinstance(v, np.ndarray)]
    out: dict[str, np.ndarray] = {}
    used: set[str] = set()

    def take(key: str, group: list[str]) -> None:
        out[key] = np.column_stack([np.asarray(values[g]) for g in group])
        used.update(group)

    if all(n in names for n in ("nx", "ny", "nz")):
        take("normal", ["nx", "ny", "nz"])
    rgb = ["red", "green", "blue"]
    if all(n in names for n in rgb):
        take("color", rgb + (["alpha"] if "alpha" in names else []))
    # name_0, name_1, ... name_{k-1} back into one (N, k) array.
    pattern = re.compile(r"^(.+)_(\d+)$")
    stems: dict[str, list[int]] = {}
    for n in names:
        m = pattern.match(n)
        if m and n not in used:
            stems.setdefault(m.group(1), []).append(int(m.group(2)))
    for stem, idx in stems.items():
        if sorted(idx) == list(range(len(idx))) and len(idx) > 1 and stem not in names:
            take(stem, [f"{stem}_{i}" for i in range(len(idx))])
    for n in names:
        if n not in used:
            out[n] = np.array(values[n])
    return {k: np.ascontiguousarray(v) for k, v in out.items()}


def read_ply_mesh(path: Path) -> Mesh:
    """Read a PLY mesh: vertices, fan-triangulated faces, extra vertex and face properties.

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    Mesh
        ``faces`` is (0, 3) when the file has no ``face`` element; ``edges`` holds an ``edge``
        element's vertex1, vertex2.
    """
    header, elements, points, fi = _load(path, need_faces=True)
    vertex_data = _group_vertex_data(elements["vertex"])
    face_data: dict[str, np.ndarray] = {}
    faces = np.zeros((0, 3), dtype=np.int64)
    if fi is not None:
        face_values = elements["face"]
        lists = [n for n, v in face_values.items() if isinstance(v, _ListData)]
        key = next((n for n in ("vertex_indices", "vertex_index") if n in lists), None)
        if key is None and len(lists) == 1:
            key = lists[0]
        if key is None:
            raise ReadError(
                f"{path}: PLY element 'face' has no 'vertex_indices' list property "
                f"(properties: {', '.join(face_values)})"
            )
        lst = face_values[key]
        if lst.counts.size and lst.counts.min() < 3:
            row = int(np.flatnonzero(lst.counts < 3)[0])
            raise ReadError(
                f"{path}: PLY face {row} has {int(lst.counts[row])} vertices; a face needs at "
                "least 3"
            )
        corners = lst.flat.astype(np.int64)
        if corners.size and (corners.min() < 0 or corners.max() >= len(points)):
            face_of = np.repeat(np.arange(len(lst.counts)), lst.counts)
            bad = int(face_of[np.flatnonzero((corners < 0) | (corners >= len(points)))[0]])
            start = int(lst.counts[:bad].sum())
            raise ReadError(
                f"{path}: PLY face {bad} has vertex indices "
                f"{corners[start : start + int(lst.counts[bad])].tolist()}, out of range for "
                f"{len(points)} vertices"
            )
        faces = fan_triangulate(lst.counts, corners)
        check_face_indices(faces, len(points), path)
        per_triangle = lst.counts - 2  # face data repeats over the triangles of a polygon
        for n, v in face_values.items():
            if isinstance(v, np.ndarray):
                face_data[n] = np.repeat(v, per_triangle)
    edges = _edges(elements.get("edge"), len(points), path)
    logger.debug("%s: %s PLY, %d vertices, %d faces, %d edges", path, header.format, len(points),
                 len(faces), len(edges))
    return Mesh(points, faces, vertex_data=vertex_data, face_data=face_data, edges=edges)


def _edges(values: dict | None, n_points: int, path: Path) -> np.ndarray:
    """(E, 2) int64 rows of an ``edge`` element's vertex1, vertex2 ((0, 2) without one)."""
    if values is None:
        return np.zeros((0, 2), dtype=np.int64)
    if not {"vertex1", "vertex2"} <= set(values) or any(
        isinstance(values[k], _ListData) for k in ("vertex1", "vertex2")
    ):
        raise ReadError(
            f"{path}: PLY element 'edge' needs scalar properties 'vertex1' and 'vertex2' "
            f"(properties: {', '.join(values)})"
        )
    edges = np.column_stack([np.asarray(values[k]) for k in ("vertex1", "vertex2")])
    if not np.issubdtype(edges.dtype, np.integer):
        raise ReadError(f"{path}: PLY edge vertex indices must be integers; got {edges.dtype}")
    edges = edges.astype(np.int64)
    outside = (edges < 0) | (edges >= n_points)
    if outside.any():
        row = int(np.flatnonzero(outside.any(axis=1))[0])
        raise ReadError(
            f"{path}: PLY edge {row} has vertex indices {edges[row].tolist()}, out of range for "
            f"{n_points} vertices"
        )
    return edges


# ----------------------------------------------------------------------------- writing

_CODE_NAMES = {
    "i1": "char",
    "u1": "uchar",
    "i2": "short",
    "u2": "ushort",
    "i4": "int",
    "u4": "uint",
    "f4": "float",
    "f8": "double",
}


def _ply_code(values: np.ndarray) -> str | None:
    kind = values.dtype.kind
    if kind == "b":
        return "u1"
    if kind == "f":
        return "f4" if values.dtype.itemsize <= 4 else "f8"
    if kind in "iu":
        code = f"{kind}{values.dtype.itemsize}"
        if code in _CODE_NAMES:
            return code
        # 64-bit integers: PLY has none; keep them as int32 when the values fit.
        if values.size == 0 or (values.min() >= -(2**31) and values.max() < 2**31):
            return "i4"
    return None


def _columns(data: dict, n_rows: int, what: str) -> list[tuple[str, str, np.ndarray]]:
    """Flatten per-element arrays into named PLY scalar properties."""
    cols: list[tuple[str, str, np.ndarray]] = []
    taken = {"x", "y", "z", "vertex_indices"}
    for key, raw in data.items():
        values = np.asarray(raw)
        code = _ply_code(values)
        if values.ndim not in (1, 2) or len(values) != n_rows or code is None:
            warnings.warn(
                f"{what}[{key!r}] not written to PLY: expected a ({n_rows},) or ({n_rows}, k) "
                f"array of numbers, got shape {values.shape} dtype {values.dtype}",
                CrustmeshWarning,
                stacklevel=5,
            )
            continue
        stem = re.sub(r"\s+", "_", str(key))
        if values.ndim == 1:
            names = [stem]
            values = values[:, None]
        elif stem == "normal" and values.shape[1] == 3:
            names = ["nx", "ny", "nz"]
        elif stem in ("color", "colour") and values.shape[1] in (3, 4) and code == "u1":
            names = ["red", "green", "blue", "alpha"][: values.shape[1]]
        else:
            names = [f"{stem}_{i}" for i in range(values.shape[1])]
        if taken.intersection(names):
            warnings.warn(
                f"{what}[{key!r}] not written to PLY: its property names {names} clash with others",
                CrustmeshWarning,
                stacklevel=5,
            )
            continue
        taken.update(names)
        for i, name in enumerate(names):
            cols.append((name, code, values[:, i]))
    return cols


def _write(
    fh: BinaryIO,
    vertices: np.ndarray,
    faces: np.ndarray | None,
    vertex_data: dict,
    face_data: dict,
    binary: bool,
    edges: np.ndarray | None = None,
) -> None:
    vcols = [(a, "f8", vertices[:, i]) for i, a in enumerate("xyz")]
    vcols += _columns(vertex_data, len(vertices), "vertex_data")
    fcols: list[tuple[str, str, np.ndarray]] = []
    if faces is not None:
        if len(vertices) > 2**31 - 1:
            raise InputError(f"PLY int indices cannot address {len(vertices)} vertices")
        fcols = _columns(face_data, len(faces), "face_data")
    fmt = "binary_little_endian" if binary else "ascii"
    lines = ["ply", f"format {fmt} 1.0", "comment written by crustmesh"]
    lines.append(f"element vertex {len(vertices)}")
    lines += [f"property {_CODE_NAMES[code]} {name}" for name, code, _ in vcols]
    if faces is not None:
        lines.append(f"element face {len(faces)}")
        lines.append("property list uchar int vertex_indices")
        lines += [f"property {_CODE_NAMES[code]} {name}" for name, code, _ in fcols]
    ecols = []
    if edges is not None and len(edges):
        ecols = [(f"vertex{i + 1}", "i4", edges[:, i]) for i in range(2)]
        lines.append(f"element edge {len(edges)}")
        lines += [f"property int {name}" for name, _, _ in ecols]
    lines.append("end_header")
    fh.write(("\n".join(lines) + "\n").encode("ascii"))
    if binary:
        _write_binary_block(fh, vcols, len(vertices))
        if faces is not None:
            cols = [("n", "u1", np.full(len(faces), 3))]
            cols += [(f"v{i}", "i4", faces[:, i]) for i in range(3)] + fcols
            _write_binary_block(fh, cols, len(faces))
        if ecols:
            _write_binary_block(fh, ecols, len(edges))
    else:
        _write_ascii_block(fh, vcols)
        if faces is not None:
            cols = [("n", "i4", np.full(len(faces), 3))]
            cols += [(f"v{i}", "i4", faces[:, i]) for i in range(3)] + fcols
            _write_ascii_block(fh, cols)
        if ecols:
            _write_ascii_block(fh, ecols)


def _write_binary_block(fh: BinaryIO, cols: list, n: int) -> None:
    dtype = np.dtype([(f"c{i}", "<" + code) for i, (_, code, _) in enumerate(cols)])
    block = np.empty(n, dtype=dtype)
    for i, (_, _, values) in enumerate(cols):
        block[f"c{i}"] = values
    fh.write(block.tobytes())


def _write_ascii_block(fh: BinaryIO, cols: list) -> None:
    if not cols or len(cols[0][2]) == 0:
        return
    table = np.column_stack([np.asarray(v, dtype=np.float64) for _, _, v in cols])
    fmt = ["%.17g" if code == "f8" else "%.9g" if code == "f4" else "%d" for _, code, _ in cols]
    write_rows(fh, table, " ".join(fmt))


def write_ply_mesh(fh: BinaryIO, mesh, *, binary: bool = True) -> None:
    """Write a mesh as PLY: double x y z, extra vertex/face properties, int index lists.

    Loose edges (``mesh.edges``) become an ``edge`` element of int vertex1, vertex2.

    Parameters
    ----------
    fh : BinaryIO
        Open output.
    mesh : MeshArrays
        Validated vertices, faces, vertex_data, face_data.
    binary : bool
        Binary little-endian if True, else ASCII (17 significant digits: exact).
    """
    _write(fh, mesh.vertices, mesh.faces, mesh.vertex_data, mesh.face_data, binary, mesh.edges)


def write_ply_points(fh: BinaryIO, points: np.ndarray, *, binary: bool = True) -> None:
    """Write points as a PLY ``vertex`` element of double x y z.

    Parameters
    ----------
    fh : BinaryIO
        Open output.
    points : (N, 3) ndarray of float64
        Coordinates.
    binary : bool
        Binary little-endian if True, else ASCII.
    """
    _write(fh, points, None, {}, {}, binary)


register_reader(".ply", name="ply", points=read_ply_points, mesh=read_ply_mesh)
register_writer(".ply", name="ply", points=write_ply_points, mesh=write_ply_mesh)
