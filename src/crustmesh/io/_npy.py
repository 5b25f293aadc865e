"""NumPy ``.npy``: one (N, 3) numeric array."""

from __future__ import annotations

from pathlib import Path
from typing import BinaryIO

import numpy as np

from ..errors import ReadError
from ._common import check_finite
from ._pointcloud import PointCloud
from ._registry import register_reader, register_writer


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
        value = np.load(path, allow_pickle=False)
    except FileNotFoundError:
        raise FileNotFoundError(2, f"no such file: {path}", str(path)) from None
    except (ValueError, OSError, EOFError) as exc:
        raise ReadError(f"{path}: not a readable .npy file: {exc}") from exc
    if not isinstance(value, np.ndarray) or value.ndim != 2 or value.shape[1] != 3:
        shape = getattr(value, "shape", type(value).__name__)
        raise ReadError(f"{path}: expected an (N, 3) array, got shape {shape}")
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
