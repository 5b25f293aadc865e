"""NumPy ``.npy``: one (N, 3) numeric array."""

from __future__ import annotations

import math
import tokenize
from pathlib import Path
from typing import BinaryIO

import numpy as np

from ..errors import ReadError
from ._common import check_finite
from ._pointcloud import PointCloud
from ._registry import register_reader, register_writer


def load_npy(fh: BinaryIO, size: int, path: Path, what: str = "") -> np.ndarray:
    """Read one ``.npy`` stream of `size` bytes, checking its header's shape against `size`.

    `numpy.load` allocates what the header claims before reading, so a lying shape such as
    (10**12, 3) would raise MemoryError; here it is a ReadError naming `path` and `what` (the
    array's name in an archive).
    """
    where = f"{path}: {what}:" if what else f"{path}:"
    fmt = np.lib.format
    try:
        version = fmt.read_magic(fh)
        read_header = {(1, 0): fmt.read_array_header_1_0, (2, 0): fmt.read_array_header_2_0}
        if version not in read_header:
            raise ValueError(f"unsupported .npy format version {version}")
        shape, _, dtype = read_header[version](fh)
        if dtype.hasobject:
            raise ValueError(f"dtype {dtype} holds Python objects")
        need = math.prod(shape) * dtype.itemsize
        if need > size:
            raise ReadError(
                f"{where} the header claims shape {shape} of {dtype} ({need} bytes) but "
                f"the file holds {size} bytes"
            )
        fh.seek(0)  # files and zip members are seekable
        return fmt.read_array(fh, allow_pickle=False)
    except (ValueError, OSError, EOFError, SyntaxError, tokenize.TokenError) as exc:
        if isinstance(exc, ReadError):
            raise
        raise ReadError(f"{where} not a readable .npy file: {exc}") from None


def read_npy(path: Path) -> PointCloud:
    """Read an (N, 3) array saved by `numpy.save`.

    Parameters
    ----------
    path : Path
        The file.

    Returns
    -------
    PointCloud
    """
    try:
        with open(path, "rb") as fh:
            value = load_npy(fh, path.stat().st_size, path)
    except FileNotFoundError:
        raise FileNotFoundError(2, f"no such file: {path}", str(path)) from None
    if value.ndim != 2 or value.shape[1] != 3:
        raise ReadError(f"{path}: expected an (N, 3) array, got shape {value.shape}")
    if value.dtype.kind not in "biuf":
        raise ReadError(f"{path}: expected a numeric array, got dtype {value.dtype}")
    if len(value) == 0:
        raise ReadError(f"{path}: the array has 0 rows, no points")
    points = np.ascontiguousarray(value, dtype=np.float64)
    check_finite(points, path)
    return PointCloud(points, source=str(path), format="npy", n_rows=len(points))


def write_npy(fh: BinaryIO, points: np.ndarray, *, binary: bool = True) -> None:
    """Write an (N, 3) float64 array with `numpy.save`.

    Parameters
    ----------
    fh : BinaryIO
        Open output.
    points : (N, 3) ndarray of float64
        Coordinates.
    binary : bool
        Ignored: ``.npy`` is binary.
    """
    np.save(fh, points, allow_pickle=False)


register_reader(".npy", name="npy", points=read_npy)
register_writer(".npy", name="npy", points=write_npy)
