"""Helpers shared by the format modules: reading, number parsing, error messages, polygons."""

from __future__ import annotations

import io
import logging
import math
import re
import warnings
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

import numpy as np

from ..errors import ReadError

logger = logging.getLogger(__name__)


def read_bytes(path: Path) -> bytes:
    """Return the content of `path` (which exists); a folder or an OSError is a ReadError."""
    try:
        return path.read_bytes()
    except IsADirectoryError as exc:
        raise ReadError(f"{path}: is a directory, not a file") from exc
    except OSError as exc:
        raise ReadError(f"{path}: cannot read: {exc}") from exc


def read_text(path: Path) -> bytes:
    """`read_bytes` without a UTF-8 byte-order mark; a blank file is a ReadError."""
    data = read_bytes(path).removeprefix(b"\xef\xbb\xbf")  # spreadsheet exports start with it
    if not data.strip():
        raise ReadError(f"{path}: empty file, no points")
    return data


_BLANK_FIRST = re.compile(rb"[ \t\r]*\n")
_BLANK_LATER = re.compile(rb"\n[ \t\r]*\n")  # a literal first character: a fast scan


def has_blank_line(text: bytes) -> bool:
    """Whether `text` has an empty or whitespace-only line (before its last line break)."""
    return _BLANK_FIRST.match(text) is not None or _BLANK_LATER.search(text) is not None


def loadtxt_fast(
    data: bytes,
    *,
    usecols: Iterable[int] | None = (0, 1, 2),
    delimiter: str | None = None,
    comments: str | None = "#",
    skiprows: int = 0,
    max_rows: int | None = None,
    dtype: type = np.float64,
    finite: bool = False,
) -> np.ndarray | None:
    """Vectorised parse with `numpy.loadtxt`; return None instead of raising on any problem.

    The caller then re-parses line by line to find and report the offending line: loadtxt's own
    messages do not follow our format and count rows differently. Fewer rows than `max_rows`
    are a problem too (so are NaN or infinite values if `finite`). `max_rows` is clamped to the
    lines `data` holds, since loadtxt allocates it up front (a lying header count would); a
    table still too large for memory also returns None.
    """
    rows = max_rows
    if rows is not None and rows > len(data) // 2 + 1:  # more rows than lines can be
        rows = data.count(b"\n") + 1
    try:
        with warnings.catch_warnings():
            # "input contained no data": the caller reports an empty result in its own words.
            warnings.filterwarnings("ignore", message="loadtxt: input contained no data")
            table = np.loadtxt(io.BytesIO(data), dtype=dtype, comments=comments,
                               delimiter=delimiter, skiprows=skiprows, max_rows=rows,
                               usecols=None if usecols is None else tuple(usecols), ndmin=2,
                               encoding="utf-8")
    except (ValueError, TypeError, IndexError, OverflowError, UnicodeDecodeError,
            MemoryError) as exc:
        logger.debug("fast parse failed (%s); locating the error line by line", exc)
        return None
    if (max_rows is not None and len(table) != max_rows) or (finite and
                                                             not np.isfinite(table).all()):
        return None
    return table


def data_lines(data: bytes, start: int = 0, stop: int | None = None, comments: str = "#",
               delimiter: str | None = None) -> Iterator[tuple[int, str, list[str]]]:
    """Yield (line number, line, fields) for the lines ``start + 1 .. stop`` that hold data.

    Lines are numbered from 1 and read lazily. A line's fields are the words before any of the
    `comments` characters, or with a `delimiter` its stripped pieces; empty lines are skipped.
    """
    pos, lineno = 0, 0
    while pos < len(data) and (stop is None or lineno < stop):
        end = data.find(b"\n", pos)
        end = len(data) if end < 0 else end
        raw, pos, lineno = data[pos:end], end + 1, lineno + 1
        if lineno <= start:
            continue
        line = text = raw.decode("utf-8", errors="replace")
        for char in comments:
            text = text.split(char, 1)[0]
        if text.strip():
            yield lineno, line, text.split() if delimiter is None else [
                field.strip() for field in text.split(delimiter)]


def parse_number(token: str, path: Path, where: str, finite: bool = True) -> float:
    """Parse one number; raise ReadError naming `where` and the token if it is not one.

    NaN and infinity are errors too if `finite` (coordinates); PCD keeps them, to drop the row.
    """
    try:
        value = float(token)
    except ValueError:
        raise ReadError(f"{path}: {where}: {token!r} is not a number") from None
    if finite and not math.isfinite(value):
        raise ReadError(
            f"{path}: {where}: non-finite value {token!r}; NaN and infinite coordinates are "
            "rejected (remove those rows)"
        )
    return value


def parse_xyz_fields(fields: list[str], path: Path, lineno: int, line: str,
                     where: str = "") -> list[float]:
    """Parse the first three fields of a data line as coordinates, with line-numbered errors.

    `where` is added to the line number in the messages (``", facet 3"``).
    """
    if len(fields) < 3:
        raise ReadError(
            f"{path}: line {lineno}: expected at least 3 numbers (x y z), found "
            f"{len(fields)} field(s): {line.strip()!r}"
        )
    return [parse_number(fields[c], path, f"line {lineno}{where}, column {c + 1}")
            for c in range(3)]


def parse_index(token: str, path: Path, where: str) -> int:
    """Parse one integer index with an error naming `where` and the token."""
    try:
        value = float(token)
    except ValueError:
        value = math.nan
    if not value.is_integer():
        raise ReadError(f"{path}: {where}: {token!r} is not an integer index")
    return int(token) if token.lstrip("+-").isdigit() else int(value)


def check_finite(
    points: np.ndarray, path: Path, describe: Callable[[int], str] = lambda row: f"row {row}"
) -> None:
    """Raise ReadError naming the first row of `points` with a NaN or infinite coordinate.

    `describe` maps the 0-based row to where it is in the file, such as ``"line 12"``.
    """
    bad = ~np.isfinite(points).all(axis=1)
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise ReadError(
            f"{path}: {describe(row)}: non-finite coordinate "
            f"{points[row].tolist()}; NaN and infinite coordinates are rejected "
            f"({int(bad.sum())} such rows in all)"
        )


def fan_triangulate(counts: np.ndarray, flat: np.ndarray) -> np.ndarray:
    """Split polygons into triangle fans ``(c0, ck, ck+1)``, ``k = 1 .. n-2``, in polygon order.

    `counts` (F,) holds each polygon's number of corners (>= 3) and `flat` (sum(counts),) their
    corners, one polygon after the other; the result is (sum(counts) - 2 F, 3) int64.
    """
    counts = np.asarray(counts, dtype=np.int64)
    flat = np.asarray(flat, dtype=np.int64)
    if (counts == 3).all():
        return flat.reshape(-1, 3).copy()
    n_tri = counts - 2
    first = np.repeat(np.cumsum(counts) - counts, n_tri)
    # k runs 1 .. n-2 within each polygon.
    k = np.arange(int(n_tri.sum())) - np.repeat(np.cumsum(n_tri) - n_tri, n_tri) + 1
    return np.column_stack([flat[first], flat[first + k], flat[first + k + 1]])


def write_rows(fh, table: np.ndarray, fmt: str, chunk: int = 65536) -> None:
    """Write each row of a 2-D array as one line, ``fmt % tuple(row)``, in blocks.

    Formatting Python floats from ``tolist()`` is about twice as fast as `numpy.savetxt`, and
    ``%.17g`` keeps float64 exact. `fmt` has one conversion per column and no line break.
    """
    line = fmt + "\n"
    for start in range(0, len(table), chunk):
        rows = table[start:start + chunk].tolist()
        fh.write("".join([line % tuple(row) for row in rows]).encode("ascii"))
