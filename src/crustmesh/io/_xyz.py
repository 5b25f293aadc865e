"""Delimited text points: ``.xyz``, ``.txt``, ``.csv`` and Power Crust's ``.pts``.

One point per line; fields separated by whitespace or by commas (sniffed from the first data
line); the first three fields are x, y, z and further fields (normals, colours, intensity) are
ignored. Blank lines and comments (from ``#``, or ``%``, to the end of the line) are skipped. A
first line whose fields are all non-numbers (``x,y,z``) is a header and is skipped, except in
``.pts``, whose first line may instead hold the number of points (Leica), which is checked.

Parsing is one vectorised `numpy.loadtxt` pass; only when that fails is the file parsed again in
blocks of lines, and a failing block line by line, to report the first offending line.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import BinaryIO

import numpy as np

from ..errors import ReadError
from ._common import data_lines, loadtxt_fast, parse_xyz_fields, read_text, write_rows
from ._pointcloud import PointCloud
from ._registry import register_reader, register_writer

logger = logging.getLogger(__name__)

_BLOCK = 20_000  # lines per loadtxt call when locating an error


def _is_number(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def read_delimited(path: Path, *, pts: bool = False) -> PointCloud:
    """Read delimited x y z text; `pts`: a count line instead of a header may come first.

    Raises
    ------
    ReadError
        Empty file or no points; a line with fewer than 3 fields; a field that is not a number;
        a NaN or infinite coordinate; a point count line that disagrees with the rows.
    """
    text = read_text(path)
    data = text.replace(b"%", b"#")  # one comment character, same line breaks
    delimiter, skip, declared = None, 0, None
    for number, line, words in data_lines(data):
        delimiter = "," if "," in line.split("#", 1)[0] else None
        fields = words if delimiter is None else [f.strip() for f in " ".join(words).split(",")]
        if not skip and not pts and not any(_is_number(f) for f in fields):
            skip = number  # a header line
        elif not skip and pts and len(fields) == 1 and fields[0].isdigit():
            skip, declared = number, int(fields[0])
        else:
            break
    table = loadtxt_fast(data, delimiter=delimiter, skiprows=skip, finite=True)
    if table is None:
        lines, blocks = data.split(b"\n"), []
        for start in range(skip, len(lines), _BLOCK):
            rows = loadtxt_fast(b"\n".join(lines[start : start + _BLOCK]), delimiter=delimiter,
                                finite=True)
            if rows is None:
                rows = np.array([parse_xyz_fields(fields, path, number, raw) for number, raw, fields
                                 in data_lines(text, start, start + _BLOCK, "#%", delimiter)])
            blocks.append(rows.reshape(-1, 3))
        table = np.concatenate(blocks) if blocks else np.zeros((0, 3))
    if len(table) == 0:
        raise ReadError(f"{path}: no points (only a header, blank lines and comments)")
    if declared is not None and declared != len(table):
        raise ReadError(f"{path}: line {skip} declares {declared} points but the file holds "
                        f"{len(table)} rows")
    fmt = "pts" if pts else path.suffix.lower().lstrip(".")
    return PointCloud(np.ascontiguousarray(table[:, :3], dtype=np.float64), source=str(path),
                      format=fmt)


def write_xyz(fh: BinaryIO, points: np.ndarray, *, binary: bool = False) -> None:
    """Write one ``x y z`` line per (N, 3) point, with 17 significant digits (exact)."""
    write_rows(fh, points, "%.17g %.17g %.17g")


register_reader((".xyz", ".txt", ".csv"), points=read_delimited)
register_reader(".pts", name="pts", points=lambda path: read_delimited(path, pts=True))
register_writer((".xyz", ".pts"), points=write_xyz)
