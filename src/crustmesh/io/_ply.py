"""Stanford PLY: ASCII, binary_little_endian and binary_big_endian; the header through `plyfile`.

Reading takes the ``vertex`` element's x, y, z (from any PLY: meshes, point clouds, range scans
with extra elements such as ``range_grid``), and for meshes the ``face`` element's vertex index
lists, fan-triangulated, and an ``edge`` element's vertex1, vertex2. Other vertex properties
become ``vertex_data`` (``nx ny nz`` as ``"normal"``, ``red green blue [alpha]`` as ``"color"``,
``name_0 .. name_{k-1}`` as one (N, k) array ``"name"``); other scalar face properties become
``Mesh.face_data``.

plyfile parses the header and decodes whatever is irregular (lists of varying length, records
spread over lines), with errors that name the element, record and property. Regular bodies
take a vectorised path first, because plyfile loops in Python over ASCII records and over
binary lists: binary elements whose lists all have one length are one `numpy.frombuffer`
(plyfile's own memory-mapped read), and ASCII elements are one `numpy.loadtxt` each. Element
counts are checked against the file size before anything is allocated.
"""

from __future__ import annotations

import io
import logging
import re
import warnings
from pathlib import Path
from typing import BinaryIO, NamedTuple

import numpy as np
import plyfile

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

logger = logging.getLogger(__name__)

_END_HEADER = re.compile(rb"^end_header[ \t]*(\r\n|\n|\r|$)", re.MULTILINE)


class _ListData(NamedTuple):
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
        # PlyData.read's first step; the body is decoded below.
        ply = plyfile.PlyData._parse_header(stream)
    except plyfile.PlyHeaderParseError as exc:
        lines = data[: stream.tell()].decode("ascii", errors="replace").splitlines()
        got = lines[exc.line - 1].strip() if exc.line and exc.line <= len(lines) else ""
        raise ReadError(f"{path}: header line {exc.line}: {exc.message} (got {got!r})") from None
    except UnicodeDecodeError as exc:
        raise ReadError(f"{path}: PLY header is not ASCII: {exc}") from None
    except ValueError as exc:  # plyfile's checks of the whole header: repeated names
        raise ReadError(f"{path}: invalid PLY header: {exc}") from None
    n_lines = data[: stream.tell()].count(b"\n") or 1
    for element in ply.elements:
        if element.count < 0:
            raise ReadError(f"{path}: PLY element {element.name!r} has count {element.count}")
        for prop in element.properties:
            if _is_list(prop) and prop.len_dtype[0] == "f":
                raise ReadError(
                    f"{path}: list count type {str(prop).split()[2]!r} of property "
                    f"{prop.name!r} of element {element.name!r} must be an integer type"
                )
    return ply, stream.tell(), n_lines


def _check_sizes(ply: plyfile.PlyData, available: int, path: Path) -> None:
    """Refuse element counts the body cannot hold, before anything is allocated for them."""
    remaining = available + 1 if ply.text else available  # the last line may lack its newline
    for element in ply.elements:
        has_lists = any(_is_list(p) for p in element.properties)
        if ply.text:  # a value and its separator take two characters at least
            size = 2 * len(element.properties)
        else:
            size = sum(
                np.dtype(p.len_dtype if _is_list(p) else p.val_dtype).itemsize
                for p in element.properties
            )
        need = element.count * size
        if need > remaining:
            least = "at least " if ply.text or has_lists else ""
            raise ReadError(
                f"{path}: truncated {'ASCII' if ply.text else 'binary'} PLY: element "
                f"{element.name!r} declares {element.count} records of {least}{size} bytes "
                f"({need} bytes) but only {max(remaining, 0)} bytes remain"
            )
        remaining -= need


def _empty(element: plyfile.PlyElement) -> dict:
    return {
        p.name: _ListData(np.zeros(0, np.int64), np.zeros(0, p.val_dtype))
        if _is_list(p) else np.zeros(0, p.val_dtype)
        for p in element.properties
    }


def _binary_fast(data: bytes, ply: plyfile.PlyData, offset: int, path: Path, upto: int):
    """Decode elements ``0 .. upto`` when their lists each have one length; else None."""
    order = ply.byte_order
    result = {}
    for element in ply.elements[: upto + 1]:
        if element.count == 0:
            result[element.name] = _empty(element)
            continue
        fields, pos = [], offset
        for prop in element.properties:
            if _is_list(prop):
                len_dtype = np.dtype(order + prop.len_dtype)
                if pos + len_dtype.itemsize > len(data):
                    return None
                n = int(np.frombuffer(data, len_dtype, 1, pos)[0])
                item = np.dtype(order + prop.val_dtype)
                fields += [(prop.name + "\nlen", len_dtype), (prop.name, item, (max(n, 0),))]
                pos += len_dtype.itemsize + max(n, 0) * item.itemsize
            else:
                fields.append((prop.name, order + prop.val_dtype))
                pos += np.dtype(fields[-1][1]).itemsize
        dtype = np.dtype(fields)
        if element.count * dtype.itemsize > len(data) - offset:
            return None  # lists of varying lengths may still fit: plyfile decides
        records = np.frombuffer(data, dtype, element.count, offset)
        values = {}
        for prop in element.properties:
            if _is_list(prop):
                counts = records[prop.name + "\nlen"]
                if (counts != counts[0]).any():
                    return None
                flat = records[prop.name].reshape(-1)
                values[prop.name] = _ListData(counts.astype(np.int64), flat)
            else:
                values[prop.name] = records[prop.name]
        result[element.name] = values
        offset += element.count * dtype.itemsize
    return result


def _ascii_fast(data: bytes, ply: plyfile.PlyData, offset: int, upto: int):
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
        if table is None or table.shape[0] != element.count:
            return None
        values = _split_table(table, element)
        if values is None:
            return None
        result[element.name] = values
        line += element.count
    return result


def _split_table(table: np.ndarray, element: plyfile.PlyElement):
    values: dict[str, np.ndarray | _ListData] = {}
    col = 0
    for prop in element.properties:
        if col >= table.shape[1]:
            return None
        if _is_list(prop):
            counts = table[:, col]
            n = counts[0]
            if not (counts == n).all() or n < 0 or n != int(n):
                return None
            items = table[:, col + 1 : col + 1 + int(n)]
            if items.shape[1] != n:
                return None
            flat = _cast(items.reshape(-1), prop.val_dtype)
            values[prop.name] = None if flat is None else _ListData(counts.astype(np.int64), flat)
            col += 1 + int(n)
        else:
            values[prop.name] = _cast(table[:, col], prop.val_dtype)
            col += 1
    if col != table.shape[1] or any(v is None for v in values.values()):
        return None
    return values


def _cast(values: np.ndarray, code: str) -> np.ndarray | None:
    """`values` as `code`; None where an integer property holds a non-integer or too big value."""
    if code[0] != "f":
        info = np.iinfo(code)
        if not (np.isfinite(values).all() and (values == np.round(values)).all()
                and values.min(initial=0) >= info.min and values.max(initial=0) <= info.max):
            return None
    return values.astype(code)


def _plyfile_read(data: bytes, ply: plyfile.PlyData, path: Path, n_lines: int):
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
                counts = np.fromiter((len(v) for v in column), np.int64, len(column))
                flat = (np.concatenate(list(column)) if len(column) else np.zeros(0))
                values[prop.name] = _ListData(counts, flat.astype(prop.val_dtype))
            else:
                values[prop.name] = np.asarray(column)
        result[element.name] = values
    return result


def _element_error(exc, data: bytes, ply: plyfile.PlyData, path: Path, n_lines: int):
    """Build a ReadError naming the element, record, property and (ASCII) the line and value."""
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
    names = [e.name for e in ply.elements]
    lineno = n_lines + sum(e.count for e in ply.elements[: names.index(element.name)]) + row + 1
    lines = data.decode("ascii", errors="replace").splitlines()
    text = lines[lineno - 1].strip() if lineno <= len(lines) else ""
    scalars = [p.name for p in element.properties if not _is_list(p)]
    if exc.message == "malformed input" and prop is not None and scalars == [
        p.name for p in element.properties
    ]:
        tokens = text.split()
        column = scalars.index(prop.name)
        if column < len(tokens):
            return ReadError(f"{path}: line {lineno}: {where}: {tokens[column]!r} is not a number")
    return ReadError(f"{path}: line {lineno}: {where}: {exc.message}: {text!r}")


def _load(path: Path, need_faces: bool):
    data = read_bytes(path)
    ply, offset, n_lines = _parse_header(data, path)
    names = [e.name for e in ply.elements]
    if "vertex" not in names:
        raise ReadError(
            f"{path}: PLY file has no 'vertex' element (elements: {', '.join(names) or 'none'})"
        )
    vi = names.index("vertex")
    vertex = ply.elements[vi]
    for axis in "xyz":
        prop = next((p for p in vertex.properties if p.name == axis), None)
        if prop is None:
            raise ReadError(
                f"{path}: PLY element 'vertex' has no property {axis!r} "
                f"(properties: {', '.join(p.name for p in vertex.properties)})"
            )
        if _is_list(prop):
            raise ReadError(f"{path}: PLY vertex property {axis!r} is a list, expected a scalar")
    if vertex.count == 0:
        raise ReadError(f"{path}: PLY element 'vertex' has 0 records, no points")
    _check_sizes(ply, len(data) - offset, path)
    wanted = [vi] + [names.index(n) for n in ("face", "edge") if need_faces and n in names]
    fast = _ascii_fast if ply.text else _binary_fast
    args = (data, ply, offset, max(wanted)) if ply.text else (data, ply, offset, path, max(wanted))
    elements = fast(*args)
    if elements is None:
        elements = _plyfile_read(data, ply, path, n_lines)
    values = elements["vertex"]
    points = np.column_stack([np.asarray(values[a], dtype=np.float64) for a in "xyz"])
    if ply.text:
        first = n_lines + 1 + sum(e.count for e in ply.elements[:vi])
        check_finite(points, path, lambda row: f"vertex {row} (line {first + row})")
    else:
        check_finite(points, path, lambda row: f"vertex {row}")
    fmt = "ascii" if ply.text else "binary"
    return fmt, elements, np.ascontiguousarray(points), "face" in names and need_faces


def read_ply_points(path: Path) -> PointCloud:
    """Read the x, y, z of the ``vertex`` element of a PLY file, and its other properties.

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    PointCloud
        ``point_data`` holds the other vertex properties (``"color"`` (N, 3 or 4) uint8,
        ``"normal"`` (N, 3), scalars such as ``"intensity"`` (N,)).
    """
    fmt, elements, points, _ = _load(path, need_faces=False)
    logger.debug("%s: %s PLY, %d vertices", path, fmt, len(points))
    return PointCloud(points, source=str(path), format="ply", n_rows=len(points),
                      point_data=_group_vertex_data(elements["vertex"]))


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
    fmt, elements, points, has_faces = _load(path, need_faces=True)
    vertex_data = _group_vertex_data(elements["vertex"])
    face_data: dict[str, np.ndarray] = {}
    faces = np.zeros((0, 3), dtype=np.int64)
    if has_faces:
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
        per_triangle = lst.counts - 2  # face data repeats over the triangles of a polygon
        for n, v in face_values.items():
            if isinstance(v, np.ndarray):
                face_data[n] = np.repeat(v, per_triangle)
    edges = _edges(elements.get("edge"), len(points), path)
    logger.debug("%s: %s PLY, %d vertices, %d faces, %d edges", path, fmt, len(points),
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


def write_ply_points(
    fh: BinaryIO, points: np.ndarray, *, binary: bool = True, point_data: dict | None = None
) -> None:
    """Write points as a PLY ``vertex`` element of double x y z and their attributes.

    Parameters
    ----------
    fh : BinaryIO
        Open output.
    points : (N, 3) ndarray of float64
        Coordinates.
    binary : bool
        Binary little-endian if True, else ASCII.
    point_data : dict of str to (N,) or (N, k) ndarray, optional
        Extra vertex properties, as for a mesh's ``vertex_data``.
    """
    _write(fh, points, None, point_data or {}, {}, binary)


register_reader(".ply", name="ply", points=read_ply_points, mesh=read_ply_mesh)
register_writer(".ply", name="ply", points=write_ply_points, mesh=write_ply_mesh,
                point_data=True)
