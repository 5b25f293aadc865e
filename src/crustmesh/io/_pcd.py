"""Point Cloud Library ``.pcd`` (v0.5 - v0.7): DATA ascii, binary and binary_compressed.

The header names the fields (``FIELDS x y z rgba``) with their byte ``SIZE``, ``TYPE`` (F float,
I signed, U unsigned) and ``COUNT``. Fields may come in any order; x, y and z are required; other
fields of a type NumPy decodes become ``PointCloud.point_data``, the rest are skipped by size.
Organised clouds (``HEIGHT`` > 1) mark cells with no measurement by NaN: such points (and their
other fields) are dropped and counted in ``PointCloud.n_dropped``.

``binary`` data is an array of records. ``binary_compressed`` data starts with two little-endian
uint32 (compressed size, uncompressed size) followed by an LZF stream (decoded by the compiled
``python-lzf``) that decodes to the fields one after the other (structure of arrays: all x, then
all y, ...). Fields besides x, y, z become ``PointCloud.point_data``.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ReadError
from ._common import loadtxt_fast, read_bytes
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


def _field_dtype(field: _Field) -> np.dtype:
    """Return the field's little-endian dtype; opaque bytes for types we do not decode."""
    code = _TYPES.get((field.type, field.size))
    base = np.dtype("<" + code) if code else np.dtype(f"V{field.size}")
    return np.dtype((base, (field.count,))) if field.count > 1 else base


def _read_binary(raw: bytes, header: _Header, path: Path) -> dict[str, np.ndarray]:
    itemsize = sum(f.nbytes for f in header.fields)
    need = header.n_points * itemsize
    have = len(raw) - header.data_offset
    if have < need:
        raise ReadError(
            f"{path}: truncated PCD: DATA binary declares {header.n_points} points of "
            f"{itemsize} bytes ({need} bytes) but only {have} bytes follow the header"
        )
    names = [f"f{i}" for i in range(len(header.fields))]
    dtype = np.dtype(list(zip(names, [_field_dtype(f) for f in header.fields], strict=True)))
    records = np.frombuffer(raw, dtype, header.n_points, header.data_offset)
    return {f.name: records[n] for f, n in zip(header.fields, names, strict=True)}


# One LZF token of 3 bytes expands to at most 264 bytes; a literal never expands.
_LZF_MAX_RATIO = 88


def _read_compressed(raw: bytes, header: _Header, path: Path) -> dict[str, np.ndarray]:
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
    import lzf  # python-lzf, compiled; only binary_compressed needs it

    plain = None
    if uncompressed <= _LZF_MAX_RATIO * compressed:  # else the size is a lie: allocate nothing
        try:
            plain = lzf.decompress(raw[start + 8 : start + 8 + compressed], uncompressed)
        except ValueError:
            plain = None
    if plain is None or len(plain) != uncompressed:
        raise ReadError(
            f"{path}: corrupt PCD binary_compressed data: {compressed} LZF bytes do not decode "
            f"to the {uncompressed} bytes declared"
        )
    columns, offset = {}, 0
    for field in header.fields:  # structure of arrays: every x, then every y, ...
        columns[field.name] = np.frombuffer(plain, _field_dtype(field), header.n_points, offset)
        offset += field.nbytes * header.n_points
    return columns


def _ascii_columns(header: _Header) -> list[tuple[str, int, int]]:
    """(field name, first column, count) of each field of an ASCII line."""
    starts = np.cumsum([0] + [f.count for f in header.fields])
    return [(f.name, int(s), f.count) for f, s in zip(header.fields, starts, strict=False)]


def _read_ascii(raw: bytes, header: _Header, path: Path) -> dict[str, np.ndarray]:
    table = loadtxt_fast(
        raw, usecols=None, comments="#", skiprows=header.n_lines, max_rows=header.n_points
    )
    width = sum(f.count for f in header.fields)
    if table is None or (len(table) and table.shape[1] != width):
        table = _ascii_slow(raw, header, path, width)
    if len(table) < header.n_points:
        raise ReadError(
            f"{path}: truncated PCD: DATA ascii declares {header.n_points} points but only "
            f"{len(table)} rows follow the header"
        )
    columns = {}
    for (name, first, count), field in zip(_ascii_columns(header), header.fields, strict=True):
        values = table[:, first] if count == 1 else table[:, first : first + count]
        code = _TYPES.get((field.type, field.size))
        if code is not None and code[0] != "f" and np.isfinite(values).all():
            values = values.astype(code)
        columns[name] = values
    return columns


def _ascii_slow(raw: bytes, header: _Header, path: Path, width: int) -> np.ndarray:
    rows = []
    names = [name for name, _, count in _ascii_columns(header) for _ in range(count)]
    text = raw.decode("utf-8", errors="replace").splitlines()
    for lineno, line in enumerate(text[header.n_lines :], start=header.n_lines + 1):
        words = line.split("#", 1)[0].split()
        if not words:
            continue
        if len(rows) == header.n_points:
            break
        if len(words) != width:
            raise ReadError(
                f"{path}: line {lineno}: expected {width} fields ({' '.join(names)}), found "
                f"{len(words)}: {line.strip()!r}"
            )
        row = []
        for name, token in zip(names, words, strict=True):
            try:
                row.append(float(token))
            except ValueError:
                raise ReadError(
                    f"{path}: line {lineno}, field {name!r}: {token!r} is not a number"
                ) from None
        rows.append(row)
    return np.array(rows, dtype=np.float64).reshape(-1, width)


def _point_data(columns: dict[str, np.ndarray], header: _Header) -> dict[str, np.ndarray]:
    """Every decodable field but x, y, z; packed ``rgb``/``rgba`` as uint8 ``"color"``."""
    data: dict[str, np.ndarray] = {}
    for field in header.fields:
        name, values = field.name, columns[field.name]
        if name in ("x", "y", "z", "_") or values.dtype.kind == "V":
            continue
        if name in ("rgb", "rgba") and field.size == 4 and field.count == 1:
            if values.dtype.kind == "f" and values.dtype.itemsize == 8:  # ASCII: float32 text
                values = values.astype(np.float32)
            packed = np.ascontiguousarray(values).view(np.uint32)
            shifts = [16, 8, 0, 24][: 3 if name == "rgb" else 4]
            data["color"] = np.stack([(packed >> s) & 0xFF for s in shifts], axis=1).astype(
                np.uint8)
        else:
            data[name] = values
    normal = [f"normal_{a}" for a in "xyz"]
    if all(n in data for n in normal):
        data["normal"] = np.column_stack([data.pop(n) for n in normal])
    return data


def read_pcd(path: Path) -> PointCloud:
    """Read a PCD file, dropping points with a NaN or infinite coordinate.

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    PointCloud
        ``n_rows`` is the declared number of points and ``n_dropped`` the non-finite ones;
        ``point_data`` holds the other fields (``rgb``/``rgba`` as ``"color"`` (N, 3 or 4)
        uint8, ``normal_x .. normal_z`` as ``"normal"``, the rest under their names).

    Raises
    ------
    ReadError
        Malformed header, missing x/y/z, unsupported field types, truncated data, corrupt LZF
        stream, non-numeric ASCII values, or no finite point at all.
    """
    raw = read_bytes(path)
    header = _parse_header(raw, path)
    read = {"ascii": _read_ascii, "binary": _read_binary}.get(header.data, _read_compressed)
    columns = read(raw, header, path)
    table = np.column_stack([np.asarray(columns[a], dtype=np.float64) for a in "xyz"])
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
    extra = _point_data(columns, header)
    point_data = {k: np.ascontiguousarray(v[finite]) for k, v in extra.items()}
    return PointCloud(points, source=str(path), format="pcd", n_dropped=n_dropped,
                      n_rows=len(table), point_data=point_data)


register_reader(".pcd", name="pcd", points=read_pcd)
