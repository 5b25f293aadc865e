"""Point Cloud Library ``.pcd`` (v0.5 - v0.7): DATA ascii, binary and binary_compressed.

The header names the fields (``FIELDS x y z rgba``) with their byte ``SIZE``, ``TYPE`` (F float,
I signed, U unsigned) and ``COUNT``. Fields may come in any order; x, y and z are required, every
other field is skipped whatever its size, type or count. Organised clouds (``HEIGHT`` > 1) mark
cells with no measurement by NaN: such points are dropped and counted in
``PointCloud.n_dropped``.

``binary`` data is an array of records. ``binary_compressed`` data starts with two little-endian
uint32 (compressed size, uncompressed size) followed by an LZF stream that decodes to the fields
one after the other (structure of arrays: all x, then all y, ...).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ReadError
from ._common import loadtxt_fast, parse_number, read_bytes
from ._lzf import LZFError, lzf_decompress
from ._pointcloud import PointCloud
from ._registry import register_reader

logger = logging.getLogger(__name__)

_TYPES = {
    ("F", 4): "f4",
    ("F", 8): "f8",
    ("I", 1): "i1",
    ("I", 2): "i2",
    ("I", 4): "i4",
    ("I", 8): "i8",
    ("U", 1): "u1",
    ("U", 2): "u2",
    ("U", 4): "u4",
    ("U", 8): "u8",
}


@dataclass
class _Field:
    name: str
    size: int
    type: str
    count: int

    @property
    def nbytes(self) -> int:
        return self.size * self.count


@dataclass
class _Header:
    fields: list[_Field]
    n_points: int
    data: str
    data_offset: int
    n_lines: int


def _parse_header(raw: bytes, path: Path) -> _Header:
    if not raw.strip():
        raise ReadError(f"{path}: empty file, no points")
    entries: dict[str, list[str]] = {}
    lines: dict[str, int] = {}
    pos = 0
    lineno = 0
    while True:
        end = raw.find(b"\n", pos)
        if end < 0:
            raise ReadError(f"{path}: PCD header has no DATA line")
        lineno += 1
        line = raw[pos:end].decode("ascii", errors="replace").strip()
        pos = end + 1
        if not line or line.startswith("#"):
            continue
        words = line.split()
        key = words[0].upper()
        entries[key] = words[1:]
        lines[key] = lineno
        if key == "DATA":
            break
        if lineno > 1000:
            raise ReadError(f"{path}: not a PCD file: no DATA line in the first 1000 lines")
    names = entries.get("FIELDS") or entries.get("COLUMNS")
    if not names:
        raise ReadError(f"{path}: PCD header has no FIELDS line")
    n = len(names)

    def column(key: str, default: str | None) -> list[str]:
        values = entries.get(key)
        if values is None:
            if default is None:
                raise ReadError(f"{path}: PCD header has no {key} line")
            return [default] * n
        if len(values) != n:
            raise ReadError(
                f"{path}: header line {lines[key]}: {key} lists {len(values)} values for "
                f"{n} FIELDS ({' '.join(names)})"
            )
        return values

    sizes, types, counts = column("SIZE", "4"), column("TYPE", "F"), column("COUNT", "1")
    fields = []
    for name, size, kind, count in zip(names, sizes, types, counts, strict=True):
        try:
            field = _Field(name, int(size), kind.upper(), int(count))
        except ValueError:
            raise ReadError(
                f"{path}: PCD field {name!r}: SIZE {size!r} and COUNT {count!r} must be integers"
            ) from None
        if field.size < 1 or field.count < 1:
            raise ReadError(
                f"{path}: PCD field {name!r}: SIZE {size!r} and COUNT {count!r} must be >= 1"
            )
        # Fields other than x, y, z are skipped by their byte size, whatever their type.
        if name in ("x", "y", "z") and (field.type, field.size) not in _TYPES:
            raise ReadError(
                f"{path}: PCD field {name!r}: unsupported TYPE {kind!r} SIZE {size!r} (TYPE is "
                "F, I or U; SIZE 1, 2, 4 or 8; F only 4 or 8)"
            )
        fields.append(field)
    for axis in "xyz":
        match = [f for f in fields if f.name == axis]
        if not match:
            raise ReadError(f"{path}: PCD file has no {axis!r} field (FIELDS {' '.join(names)})")
        if match[0].count != 1:
            raise ReadError(f"{path}: PCD field {axis!r} has COUNT {match[0].count}, expected 1")
    try:
        if "POINTS" in entries:
            n_points = int(entries["POINTS"][0])
        else:
            n_points = int(entries["WIDTH"][0]) * int(entries.get("HEIGHT", ["1"])[0])
    except (KeyError, IndexError, ValueError):
        raise ReadError(
            f"{path}: PCD header needs an integer POINTS (or WIDTH and HEIGHT)"
        ) from None
    data = (entries["DATA"] or [""])[0].lower()
    if data not in ("ascii", "binary", "binary_compressed"):
        raise ReadError(
            f"{path}: header line {lines['DATA']}: unsupported PCD DATA {data!r}; expected "
            "ascii, binary or binary_compressed"
        )
    return _Header(fields, n_points, data, pos, lineno)


def _xyz_dtype(fields: list[_Field], itemsize: int) -> np.dtype:
    offsets = np.cumsum([0] + [f.nbytes for f in fields])[:-1]
    chosen = {
        f.name: (f, int(o))
        for f, o in zip(fields, offsets, strict=True)
        if f.name in ("x", "y", "z")
    }
    return np.dtype(
        {
            "names": list("xyz"),
            "formats": ["<" + _TYPES[(chosen[a][0].type, chosen[a][0].size)] for a in "xyz"],
            "offsets": [chosen[a][1] for a in "xyz"],
            "itemsize": itemsize,
        }
    )


def _read_binary(raw: bytes, header: _Header, path: Path) -> np.ndarray:
    itemsize = sum(f.nbytes for f in header.fields)
    need = header.n_points * itemsize
    have = len(raw) - header.data_offset
    if have < need:
        raise ReadError(
            f"{path}: truncated PCD: DATA binary declares {header.n_points} points of "
            f"{itemsize} bytes ({need} bytes) but only {have} bytes follow the header"
        )
    records = np.frombuffer(
        raw, _xyz_dtype(header.fields, itemsize), header.n_points, header.data_offset
    )
    return np.column_stack([records[a].astype(np.float64) for a in "xyz"])


def _read_compressed(raw: bytes, header: _Header, path: Path) -> np.ndarray:
    start = header.data_offset
    if len(raw) - start < 8:
        raise ReadError(
            f"{path}: truncated PCD: DATA binary_compressed needs an 8-byte size header, "
            f"{len(raw) - start} bytes follow the header"
        )
    compressed, uncompressed = (int(v) for v in np.frombuffer(raw, "<u4", 2, start))
    have = len(raw) - start - 8
    if have < compressed:
        raise ReadError(
            f"{path}: truncated PCD: DATA binary_compressed declares {compressed} compressed "
            f"bytes but only {have} bytes follow"
        )
    itemsize = sum(f.nbytes for f in header.fields)
    if uncompressed != header.n_points * itemsize:
        raise ReadError(
            f"{path}: PCD binary_compressed block decodes to {uncompressed} bytes but "
            f"{header.n_points} points of {itemsize} bytes need {header.n_points * itemsize}"
        )
    try:
        plain = lzf_decompress(memoryview(raw)[start + 8 : start + 8 + compressed], uncompressed)
    except LZFError as exc:
        raise ReadError(f"{path}: corrupt PCD binary_compressed data: {exc}") from exc
    columns = {}
    offset = 0
    for field in header.fields:
        if field.name in ("x", "y", "z"):
            dtype = "<" + _TYPES[(field.type, field.size)]
            columns[field.name] = np.frombuffer(plain, dtype, header.n_points, offset)
        offset += field.nbytes * header.n_points
    return np.column_stack([columns[a].astype(np.float64) for a in "xyz"])


def _read_ascii(raw: bytes, header: _Header, path: Path) -> np.ndarray:
    starts = np.cumsum([0] + [f.count for f in header.fields])[:-1]
    cols = [int(s) for f, s in zip(header.fields, starts, strict=True) if f.name in ("x", "y", "z")]
    order = [f.name for f in header.fields if f.name in ("x", "y", "z")]
    usecols = [cols[order.index(a)] for a in "xyz"]
    table = loadtxt_fast(
        raw, usecols=usecols, comments="#", skiprows=header.n_lines, max_rows=header.n_points
    )
    if table is None:
        table = _ascii_slow(raw, header, path, usecols)
    if len(table) < header.n_points:
        raise ReadError(
            f"{path}: truncated PCD: DATA ascii declares {header.n_points} points but only "
            f"{len(table)} rows follow the header"
        )
    return table


def _ascii_slow(raw: bytes, header: _Header, path: Path, usecols: list[int]) -> np.ndarray:
    rows = []
    text = raw.decode("utf-8", errors="replace").splitlines()
    for lineno, line in enumerate(text[header.n_lines :], start=header.n_lines + 1):
        words = line.split("#", 1)[0].split()
        if not words:
            continue
        if len(rows) == header.n_points:
            break
        if len(words) <= max(usecols):
            raise ReadError(
                f"{path}: line {lineno}: expected {max(usecols) + 1} or more fields, found "
                f"{len(words)}: {line.strip()!r}"
            )
        row = []
        for axis, c in zip("xyz", usecols, strict=True):
            token = words[c]
            try:
                row.append(float(token))
            except ValueError:
                parse_number(token, path, f"line {lineno}, field {axis!r}")
        rows.append(row)
    return np.array(rows, dtype=np.float64).reshape(-1, 3)


def read_pcd(path: Path) -> PointCloud:
    """Read the x, y, z of a PCD file, dropping points with a NaN or infinite coordinate.

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    PointCloud
        ``n_rows`` is the declared number of points and ``n_dropped`` the non-finite ones.

    Raises
    ------
    ReadError
        Malformed header, missing x/y/z, unsupported field types, truncated data, corrupt LZF
        stream, non-numeric ASCII values, or no finite point at all.
    """
    raw = read_bytes(path)
    header = _parse_header(raw, path)
    if header.data == "ascii":
        table = _read_ascii(raw, header, path)
    elif header.data == "binary":
        table = _read_binary(raw, header, path)
    else:
        table = _read_compressed(raw, header, path)
    finite = np.isfinite(table).all(axis=1)
    points = np.ascontiguousarray(table[finite], dtype=np.float64)
    n_dropped = int(len(table) - len(points))
    if len(points) == 0:
        raise ReadError(
            f"{path}: no finite points ({header.n_points} declared, {n_dropped} NaN/inf dropped)"
        )
    if n_dropped:
        logger.info(
            "%s: dropped %d of %d points with NaN/inf coordinates", path, n_dropped, len(table)
        )
    return PointCloud(
        points, source=str(path), format="pcd", n_dropped=n_dropped, n_rows=len(table)
    )


register_reader(".pcd", name="pcd", points=read_pcd)
