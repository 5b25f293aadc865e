"""Point Cloud Library ``.pcd`` (v0.5 - v0.7): DATA ascii, binary and binary_compressed.

The header names the fields (``FIELDS x y z rgba``) with their byte ``SIZE``, ``TYPE`` (F float,
I signed, U unsigned) and ``COUNT``. Fields may come in any order; x, y and z are required; other
fields of a type NumPy decodes become ``PointCloud.point_data`` (packed ``rgb``/``rgba`` as uint8
``"color"``, ``normal_x .. normal_z`` as ``"normal"``), the rest are skipped by size. Organised
clouds (``HEIGHT`` > 1) mark cells with no measurement by NaN: such points (and their other
fields) are dropped and counted in ``PointCloud.n_dropped``.

``binary`` data is an array of records. ``binary_compressed`` data starts with two little-endian
uint32 (compressed size, uncompressed size) followed by an LZF stream (decoded by the compiled
``python-lzf``) that decodes to the fields one after the other (all x, then all y, ...).
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..errors import ReadError
from ._common import data_lines, loadtxt_fast, parse_number, read_text
from ._pointcloud import PointCloud
from ._registry import register_reader

logger = logging.getLogger(__name__)

_TYPES = {(t, s): f"{t.lower()}{s}" for t in "FIU" for s in (1, 2, 4, 8) if t != "F" or s >= 4}
_LZF_MAX_RATIO = 88  # one LZF token of 3 bytes expands to at most 264 bytes


class _Field(NamedTuple):
    name: str
    size: int
    type: str
    count: int

    @property
    def dtype(self) -> np.dtype:
        """Little-endian dtype; opaque bytes for types NumPy does not decode."""
        code = _TYPES.get((self.type, self.size))
        base = np.dtype("<" + code) if code else np.dtype(f"V{self.size}")
        return np.dtype((base, (self.count,))) if self.count > 1 else base


def _header(raw: bytes, path: Path) -> tuple[list[_Field], int, str, int, int]:
    """Return the fields, the point count, the DATA kind, the body's offset and line."""
    entries: dict[str, tuple[int, list[str]]] = {}
    lineno = 0
    for lineno, _, words in data_lines(raw, stop=1000):
        entries[words[0].upper()] = (lineno, words[1:])
        if "DATA" in entries:
            break
    pos = 0
    for _ in range(lineno):  # the body starts after the DATA line's line break
        pos = raw.find(b"\n", pos) + 1
    if "DATA" not in entries or pos == 0:
        raise ReadError(f"{path}: PCD header has no DATA line (none in its first 1000 lines)")
    names = (entries.get("FIELDS") or entries.get("COLUMNS") or (0, []))[1]
    if not names:
        raise ReadError(f"{path}: PCD header has no FIELDS line")

    def column(key: str, default: str) -> list[str]:
        line, values = entries.get(key, (0, [default] * len(names)))
        if len(values) != len(names):
            raise ReadError(f"{path}: header line {line}: {key} lists {len(values)} values for "
                            f"{len(names)} FIELDS ({' '.join(names)})")
        return values

    fields = []
    for name, size, kind, count in zip(names, column("SIZE", "4"), column("TYPE", "F"),
                                       column("COUNT", "1"), strict=True):
        if not (size.isdigit() and count.isdigit() and int(size) >= 1 and int(count) >= 1):
            raise ReadError(f"{path}: PCD field {name!r}: SIZE {size!r} and COUNT {count!r} must "
                            "be >= 1 (integers)")
        field = _Field(name, int(size), kind.upper(), int(count))
        if field.size * field.count > len(raw):
            raise ReadError(f"{path}: PCD field {name!r}: SIZE {size} x COUNT {count} bytes per "
                            f"point is more than the whole file ({len(raw)} bytes)")
        # Fields other than x, y, z are skipped by their byte size, whatever their type.
        if name in ("x", "y", "z") and (field.type, field.size) not in _TYPES:
            raise ReadError(f"{path}: PCD field {name!r}: unsupported TYPE {kind!r} SIZE {size!r} "
                            "(TYPE is F, I or U; SIZE 1, 2, 4 or 8; F only 4 or 8)")
        fields.append(field)
    for axis in "xyz":
        match = [f for f in fields if f.name == axis]
        if not match:
            raise ReadError(f"{path}: PCD file has no {axis!r} field (FIELDS {' '.join(names)})")
        if match[0].count != 1:
            raise ReadError(f"{path}: PCD field {axis!r} has COUNT {match[0].count}, expected 1")
    try:
        n_points = int(entries["POINTS"][1][0]) if "POINTS" in entries else (
            int(entries["WIDTH"][1][0]) * int(entries.get("HEIGHT", (0, ["1"]))[1][0]))
    except (KeyError, IndexError, ValueError):
        raise ReadError(f"{path}: PCD header needs an integer POINTS (or WIDTH and "
                        "HEIGHT)") from None
    data = (entries["DATA"][1] or [""])[0].lower()
    if data not in ("ascii", "binary", "binary_compressed"):
        raise ReadError(f"{path}: header line {entries['DATA'][0]}: unsupported PCD DATA "
                        f"{data!r}; expected ascii, binary or binary_compressed")
    return fields, n_points, data, pos, lineno


def _binary(raw: bytes, fields: list[_Field], n: int, start: int, path: Path) -> dict:
    dtype = np.dtype([(f"f{i}", f.dtype) for i, f in enumerate(fields)])
    if len(raw) - start < n * dtype.itemsize:
        raise ReadError(f"{path}: truncated PCD: DATA binary declares {n} points of "
                        f"{dtype.itemsize} bytes ({n * dtype.itemsize} bytes) but only "
                        f"{len(raw) - start} bytes follow the header")
    records = np.frombuffer(raw, dtype, n, start)
    return {f.name: records[f"f{i}"] for i, f in enumerate(fields)}


def _compressed(raw: bytes, fields: list[_Field], n: int, start: int, path: Path) -> dict:
    if len(raw) - start < 8:
        raise ReadError(f"{path}: truncated PCD: DATA binary_compressed needs an 8-byte size "
                        f"header, {len(raw) - start} bytes follow the header")
    compressed, size = (int(v) for v in np.frombuffer(raw, "<u4", 2, start))
    if len(raw) - start - 8 < compressed:
        raise ReadError(f"{path}: truncated PCD: DATA binary_compressed declares {compressed} "
                        f"compressed bytes but only {len(raw) - start - 8} bytes follow")
    itemsize = sum(f.dtype.itemsize for f in fields)
    if size != n * itemsize:
        raise ReadError(f"{path}: PCD binary_compressed block decodes to {size} bytes but "
                        f"{n} points of {itemsize} bytes need {n * itemsize}")
    import lzf  # python-lzf, compiled; only binary_compressed needs it

    plain = None
    if size <= _LZF_MAX_RATIO * compressed:  # else the size is a lie: allocate nothing
        try:
            plain = lzf.decompress(raw[start + 8 : start + 8 + compressed], size)
        except ValueError:
            pass
    if plain is None or len(plain) != size:
        raise ReadError(f"{path}: corrupt PCD binary_compressed data: {compressed} LZF bytes do "
                        f"not decode to the {size} bytes declared")
    offsets = np.cumsum([0] + [f.dtype.itemsize * n for f in fields])
    return {f.name: np.frombuffer(plain, f.dtype, n, int(offsets[i]))  # all x, then all y ...
            for i, f in enumerate(fields)}


def _ascii(raw: bytes, fields: list[_Field], n: int, first_line: int, path: Path) -> dict:
    names = [f.name for f in fields for _ in range(f.count)]
    table = loadtxt_fast(raw, usecols=None, skiprows=first_line, max_rows=n)
    if table is None or (len(table) and table.shape[1] != len(names)):
        rows = []
        for lineno, line, words in data_lines(raw, first_line):
            if len(rows) == n:
                break
            if len(words) != len(names):
                raise ReadError(f"{path}: line {lineno}: expected {len(names)} fields "
                                f"({' '.join(names)}), found {len(words)}: {line.strip()!r}")
            rows.append([parse_number(token, path, f"line {lineno}, field {name!r}", finite=False)
                         for name, token in zip(names, words, strict=True)])
        table = np.array(rows, dtype=np.float64).reshape(-1, len(names))
    if len(table) < n:
        raise ReadError(f"{path}: truncated PCD: DATA ascii declares {n} points but only "
                        f"{len(table)} rows follow the header")
    columns, col = {}, 0
    for field in fields:
        values = table[:, col] if field.count == 1 else table[:, col : col + field.count]
        code = _TYPES.get((field.type, field.size))
        if code and code[0] != "f" and np.isfinite(values).all():
            values = values.astype(code)
        columns[field.name], col = values, col + field.count
    return columns


def _point_data(columns: dict[str, np.ndarray], fields: list[_Field]) -> dict[str, np.ndarray]:
    """Every decodable field but x, y, z; packed ``rgb``/``rgba`` as uint8 ``"color"``."""
    data: dict[str, np.ndarray] = {}
    for field in fields:
        values = columns[field.name]
        if field.name in ("x", "y", "z", "_") or values.dtype.kind == "V":
            continue
        if field.name in ("rgb", "rgba") and field.size == 4 and field.count == 1:
            if values.dtype == np.float64:  # ASCII: the float32 written as text
                values = values.astype(np.float32)
            packed = np.ascontiguousarray(values).view(np.uint32)
            shifts = [16, 8, 0, 24][: 3 if field.name == "rgb" else 4]
            data["color"] = np.stack([packed >> s & 0xFF for s in shifts], axis=1).astype(np.uint8)
        else:
            data[field.name] = values
    normal = [f"normal_{a}" for a in "xyz"]
    if all(n in data for n in normal):
        data["normal"] = np.column_stack([data.pop(n) for n in normal])
    return data


def read_pcd(path: Path) -> PointCloud:
    """Read a PCD file, dropping points with a NaN or infinite coordinate.

    ``n_rows`` is the declared number of points and ``n_dropped`` the non-finite ones.

    Raises
    ------
    ReadError
        Malformed header, missing x/y/z, unsupported field types, truncated data, corrupt LZF
        stream, non-numeric ASCII values, or no finite point at all.
    """
    raw = read_text(path)
    fields, n, data, start, n_lines = _header(raw, path)
    if data == "ascii":
        columns = _ascii(raw, fields, n, n_lines, path)
    else:
        columns = (_binary if data == "binary" else _compressed)(raw, fields, n, start, path)
    table = np.column_stack([np.asarray(columns[a], dtype=np.float64) for a in "xyz"])
    finite = np.isfinite(table).all(axis=1)
    n_dropped = int(len(table) - finite.sum())
    if n_dropped == len(table):
        raise ReadError(f"{path}: no finite points ({n} declared, {n_dropped} NaN/inf dropped)")
    if n_dropped:
        logger.info("%s: dropped %d of %d points with NaN/inf coordinates", path, n_dropped, n)
    point_data = {k: np.ascontiguousarray(v[finite]) for k, v in _point_data(columns,
                                                                            fields).items()}
    return PointCloud(np.ascontiguousarray(table[finite]), source=str(path), format="pcd",
                      n_dropped=n_dropped, n_rows=len(table), point_data=point_data)


register_reader(".pcd", name="pcd", points=read_pcd)
