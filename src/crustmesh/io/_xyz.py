"""Delimited text points: ``.xyz``, ``.txt``, ``.csv`` (and the engine behind ``.pts``).

One point per line; fields separated by whitespace or by commas (sniffed from the first data
line); the first three fields are x, y, z and further fields (normals, colours, intensity) are
ignored. Blank lines and comments (from ``#``, or ``%``, to the end of the line) are skipped. A
first line whose fields are all non-numbers (``x,y,z``) is a header and is skipped.

Parsing is done by `numpy.loadtxt` in one vectorised pass; only when that fails is the file
re-read line by line, to report the first offending line.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import BinaryIO

import numpy as np

from ..errors import ReadError
from ._common import (
    check_finite,
    loadtxt_fast,
    parse_xyz_fields,
    read_bytes,
    strip_bom,
    write_rows,
)
from ._pointcloud import PointCloud
from ._registry import register_reader, register_writer

logger = logging.getLogger(__name__)

_COMMENTS = ("#", "%")


def _is_number(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def _split(line: str, delimiter: str | None) -> list[str]:
    if delimiter is None:
        return line.split()
    return [field.strip() for field in line.split(delimiter)]


def _strip_comment(line: str, comments: tuple[str, ...]) -> str:
    for char in comments:
        cut = line.find(char)
        if cut >= 0:
            line = line[:cut]
    return line


def _lines(data: bytes, first_lineno: int = 1):
    """Yield (1-based line number, text) without splitting the whole file up front."""
    pos = 0
    lineno = first_lineno - 1
    size = len(data)
    while pos < size:
        end = data.find(b"\n", pos)
        if end < 0:
            end = size
        lineno += 1
        yield lineno, data[pos:end].decode("utf-8", errors="replace")
        pos = end + 1


def read_delimited(
    path: Path,
    *,
    format_name: str,
    header: bool = True,
    count_line: bool = False,
) -> PointCloud:
    """Read delimited x y z text.

    Parameters
    ----------
    path : Path
        The file.
    format_name : str
        Reported as ``PointCloud.format``.
    header : bool
        Skip a first data line whose fields are all non-numbers.
    count_line : bool
        Accept a first data line holding one integer, the number of points (Leica ``.pts``);
        the rows must then number exactly that.

    Returns
    -------
    PointCloud

    Raises
    ------
    ReadError
        Empty file or no points; a line with fewer than 3 fields; a field that is not a number;
        a NaN or infinite coordinate; a point count line that disagrees with the rows.
    """
    data = strip_bom(read_bytes(path))
    if not data.strip():
        raise ReadError(f"{path}: empty file, no points")

    # Sniff the first data lines: a header, a count line, then the delimiter.
    delimiter: str | None = None
    skip_lines: set[int] = set()
    skiprows = 0
    declared: int | None = None
    declared_line = 0
    first_seen = False
    for lineno, raw in _lines(data):
        line = _strip_comment(raw, _COMMENTS).strip()
        if not line:
            continue
        fields = _split(line, "," if "," in line else None)
        if not first_seen:
            first_seen = True
            if header and not any(_is_number(f) for f in fields):
                logger.debug("%s: line %d is a header: %r", path, lineno, line)
                skip_lines.add(lineno)
                skiprows = lineno
                continue
            if count_line and len(fields) == 1 and fields[0].isdigit():
                declared = int(fields[0])
                declared_line = lineno
                skip_lines.add(lineno)
                skiprows = lineno
                continue
        delimiter = "," if "," in line else None
        break
    if not first_seen:
        raise ReadError(f"{path}: no points (only blank lines and comments)")

    has_pct = b"%" in data
    comments = "#"
    buffer = data
    if has_pct:
        if b"#" in data:
            buffer = data.replace(b"%", b"#")
        else:
            comments = "%"
    arr = loadtxt_fast(buffer, delimiter=delimiter, comments=comments, skiprows=skiprows)
    if arr is None or not np.isfinite(arr).all():
        arr = _parse_chunked(data, buffer, path, delimiter, comments, skiprows, skip_lines)
    arr = arr.reshape(-1, 3) if arr.size == 0 else arr
    if len(arr) == 0:
        raise ReadError(f"{path}: no points (only a header, blank lines and comments)")
    if declared is not None and declared != len(arr):
        raise ReadError(
            f"{path}: line {declared_line} declares {declared} points but the file holds "
            f"{len(arr)} rows"
        )
    points = np.ascontiguousarray(arr[:, :3], dtype=np.float64)
    logger.debug("%s: read %d points", path, len(points))
    return PointCloud(points, source=str(path), format=format_name, n_rows=len(points))


_CHUNK_LINES = 20_000


def _parse_chunked(
    data: bytes,
    buffer: bytes,
    path: Path,
    delimiter: str | None,
    comments: str,
    skiprows: int,
    skip: set[int],
) -> np.ndarray:
    """Parse in blocks of lines with loadtxt; re-read only a failing block line by line.

    `buffer` is `data` with its comment characters unified (same length, same line breaks).
    The line-by-line pass either raises a ReadError naming the line or, where loadtxt was only
    stricter than Python's float(), returns the block's rows.
    """
    breaks = np.flatnonzero(np.frombuffer(data, dtype=np.uint8) == ord("\n"))
    starts = np.concatenate([[0], breaks + 1])
    if starts[-1] >= len(data):
        starts = starts[:-1]
    bounds = np.append(starts, len(data))
    parts = []
    for first in range(0, len(starts), _CHUNK_LINES):
        last = min(first + _CHUNK_LINES, len(starts))
        begin, end = int(bounds[first]), int(bounds[last])
        block = loadtxt_fast(
            buffer[begin:end],
            delimiter=delimiter,
            comments=comments,
            skiprows=skiprows if first == 0 else 0,
        )
        if block is None or not np.isfinite(block).all():
            block = _parse_slow(data[begin:end], path, delimiter, skip, first + 1)
        parts.append(block.reshape(-1, 3) if block.size == 0 else block[:, :3])
    return np.concatenate(parts) if parts else np.zeros((0, 3))


def _parse_slow(
    data: bytes, path: Path, delimiter: str | None, skip: set[int], first_lineno: int = 1
) -> np.ndarray:
    rows: list[list[float]] = []
    for lineno, raw in _lines(data, first_lineno):
        if lineno in skip:
            continue
        line = _strip_comment(raw, _COMMENTS)
        if not line.strip():
            continue
        rows.append(parse_xyz_fields(_split(line, delimiter), path, lineno, raw))
    arr = np.array(rows, dtype=np.float64).reshape(-1, 3)
    check_finite(arr, path)  # parse_number already rejects non-finite; kept as a guard
    return arr


def write_xyz(fh: BinaryIO, points: np.ndarray, *, binary: bool = False) -> None:
    """Write one ``x y z`` line per point, with 17 significant digits (exact for float64).

    Parameters
    ----------
    fh : BinaryIO
        Open output.
    points : (N, 3) ndarray of float64
        Coordinates.
    binary : bool
        Ignored: the format is text.
    """
    write_rows(fh, points, "%.17g %.17g %.17g")


def _read_xyz(path: Path) -> PointCloud:
    return read_delimited(path, format_name=path.suffix.lower().lstrip("."))


register_reader((".xyz", ".txt", ".csv"), points=_read_xyz)
register_writer(".xyz", name="xyz", points=write_xyz)
