"""Helpers shared by the format modules: reading, number parsing, error messages, polygons."""

from __future__ import annotations

import io
import logging
import math
import re
import warnings
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np

from ..errors import ReadError

logger = logging.getLogger(__name__)

_BOM = b"\xef\xbb\xbf"


def read_bytes(path: Path) -> bytes:
    """Return the content of `path`; a missing file raises FileNotFoundError naming it."""
    try:
        with open(path, "rb") as fh:
            return fh.read()
    except FileNotFoundError as exc:
        raise FileNotFoundError(exc.errno, f"no such file: {path}", str(path)) from None
    except IsADirectoryError as exc:
        raise ReadError(f"{path}: is a directory, not a file") from exc
    except OSError as exc:
        raise ReadError(f"{path}: cannot read: {exc}") from exc


def strip_bom(data: bytes) -> bytes:
    """Drop a UTF-8 byte-order mark (spreadsheet exports start with one)."""
    return data[len(_BOM) :] if data.startswith(_BOM) else data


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
) -> np.ndarray | None:
    """Vectorised parse with `numpy.loadtxt`; return None instead of raising on any problem.

    The caller then re-parses line by line to find and report the offending line: loadtxt's own
    messages do not follow our format and count rows differently. `max_rows` is clamped to the
    lines `data` holds, since loadtxt allocates it up front (a lying header count would); a
    table still too large for memory also returns None.
    """
    if max_rows is not None and max_rows > len(data) // 2 + 1:  # more rows than lines can be
        max_rows = data.count(b"\n") + 1
    try:
        with warnings.catch_warnings():
            # "input contained no data": the caller reports an empty result in its own words.
            warnings.filterwarnings("ignore", message="loadtxt: input contained no data")
            arr = np.loadtxt(
                io.BytesIO(data),
                dtype=dtype,
                comments=comments,
                delimiter=delimiter,
                skiprows=skiprows,
                usecols=None if usecols is None else tuple(usecols),
                max_rows=max_rows,
                ndmin=2,
                encoding="utf-8",
            )
    except (ValueError, TypeError, IndexError, OverflowError, UnicodeDecodeError,
            MemoryError) as exc:
        logger.debug("fast parse failed (%s); locating the error line by line", exc)
        return None
    return arr


def parse_number(token: str, path: Path, where: str) -> float:
    """Parse one coordinate; raise ReadError naming `where` and the token if it is not finite."""
    try:
        value = float(token)
    except ValueError:
        raise ReadError(f"{path}: {where}: {token!r} is not a number") from None
    if not math.isfinite(value):
        raise ReadError(
            f"{path}: {where}: non-finite value {token!r}; NaN and infinite coordinates are "
            "rejected (remove those rows)"
        )
    return value


def parse_xyz_fields(fields: list[str], path: Path, lineno: int, line: str) -> list[float]:
    """Parse the first three fields of a data line as coordinates, with line-numbered errors."""
    if len(fields) < 3:
        raise ReadError(
            f"{path}: line {lineno}: expected at least 3 numbers (x y z), found "
            f"{len(fields)} field(s): {line.strip()!r}"
        )
    return [parse_number(fields[c], path, f"line {lineno}, column {c + 1}") for c in range(3)]


def parse_index(token: str, path: Path, where: str) -> int:
    """Parse one integer index with an error naming `where` and the token."""
    try:
        return int(token)
    except ValueError:
        pass
    try:
        value = float(token)
    except ValueError:
        raise ReadError(f"{path}: {where}: {token!r} is not an integer index") from None
    if not value.is_integer():
        raise ReadError(f"{path}: {where}: {token!r} is not an integer index")
    return int(value)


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
    """Split polygons into triangle fans.

    Parameters
    ----------
    counts : (F,) ndarray of int
        Number of corners of each polygon, each >= 3.
    flat : (sum(counts),) ndarray of int
        The corners of all polygons, one polygon after the other.

    Returns
    -------
    (sum(counts) - 2 F, 3) ndarray of int64
        Triangles ``(c0, ck, ck+1)`` for ``k = 1 .. n-2`` of each polygon, in polygon order.
    """
    counts = np.asarray(counts, dtype=np.int64)
    flat = np.asarray(flat, dtype=np.int64)
    if counts.size == 0:
        return np.zeros((0, 3), dtype=np.int64)
    if (counts == 3).all():
        return flat.reshape(-1, 3).copy()
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int64)
    n_tri = counts - 2
    first = np.repeat(starts, n_tri)
    # k runs 1 .. n-2 within each polygon.
    tri_starts = np.concatenate([[0], np.cumsum(n_tri)[:-1]]).astype(np.int64)
    k = np.arange(int(n_tri.sum()), dtype=np.int64) - np.repeat(tri_starts, n_tri) + 1
    return np.column_stack([flat[first], flat[first + k], flat[first + k + 1]])


def fan_uniform(corners: np.ndarray) -> np.ndarray:
    """Fan-triangulate a (F, n) array of polygons that all have n >= 3 corners."""
    corners = np.asarray(corners, dtype=np.int64)
    n = corners.shape[1]
    if n == 3:
        return np.ascontiguousarray(corners)
    k = np.arange(1, n - 1)
    tris = np.stack(
        [np.repeat(corners[:, :1], n - 2, axis=1), corners[:, k], corners[:, k + 1]], axis=2
    )
    return tris.reshape(-1, 3)


def write_rows(fh, table: np.ndarray, fmt: str, chunk: int = 65536) -> None:
    """Write each row of a 2-D array as one line, ``fmt % tuple(row)``, in blocks.

    Formatting Python floats from ``tolist()`` is about twice as fast as `numpy.savetxt`, and
    ``%.17g`` keeps float64 exact.

    Parameters
    ----------
    fh : BinaryIO
        Open output.
    table : (R, C) ndarray
        The rows.
    fmt : str
        A format with C conversions and no line break (one is appended).
    """
    line = fmt + "\n"
    for start in range(0, len(table), chunk):
        rows = table[start:start + chunk].tolist()
        fh.write("".join([line % tuple(row) for row in rows]).encode("ascii"))


def merge_duplicate_vertices(coords: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Index a triangle soup by merging identical coordinates, in order of first appearance.

    Parameters
    ----------
    coords : (3 K, 3) ndarray of float
        The corners of K triangles, three rows per triangle.

    Returns
    -------
    vertices : (N, 3) ndarray of float64
        Distinct coordinates, in the order they first appear (``-0.0`` counts as ``0.0``).
    faces : (K, 3) ndarray of int64
    """
    coords = np.asarray(coords, dtype=np.float64).reshape(-1, 3) + 0.0  # folds -0.0 into 0.0
    n = len(coords)
    if n == 0:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
    # lexsort is stable, so the first row of each run of equal rows is its first appearance.
    order = np.lexsort((coords[:, 2], coords[:, 1], coords[:, 0]))
    ordered = coords[order]
    starts = np.ones(n, dtype=bool)
    starts[1:] = (ordered[1:] != ordered[:-1]).any(axis=1)
    group = np.cumsum(starts) - 1
    first = order[starts]
    by_appearance = np.argsort(first, kind="stable")
    rank = np.empty(len(first), dtype=np.int64)
    rank[by_appearance] = np.arange(len(first))
    inverse = np.empty(n, dtype=np.int64)
    inverse[order] = rank[group]
    vertices = np.ascontiguousarray(ordered[starts][by_appearance])
    return vertices, inverse.reshape(-1, 3)


def check_face_indices(faces: np.ndarray, n_vertices: int, path: Path, what: str = "face") -> None:
    """Raise ReadError naming the first face with an index outside ``[0, n_vertices)``."""
    if faces.size == 0:
        return
    bad = ((faces < 0) | (faces >= n_vertices)).any(axis=1)
    if bad.any():
        row = int(np.flatnonzero(bad)[0])
        raise ReadError(
            f"{path}: {what} {row} has vertex indices {faces[row].tolist()}, out of range for "
            f"{n_vertices} vertices"
        )
