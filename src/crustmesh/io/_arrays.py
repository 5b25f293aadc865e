"""Saved arrays: NumPy ``.npy`` and ``.npz``, MATLAB ``.mat`` (v4 to v7, by `scipy.io.loadmat`).

A ``.npy`` file is one (N, 3) numeric array. In ``.npz`` and ``.mat`` files the points are an
N x 3 numeric variable: the one named by ``variable=``; else ``p`` (the name Giaccari's MyCrust
samples use); else the only N x 3 numeric variable in the file. MATLAB v7.3 files are HDF5
containers that SciPy cannot read; they get a ReadError saying how to convert them.
"""

from __future__ import annotations

import math
import tokenize
import zipfile
from pathlib import Path
from typing import BinaryIO

import numpy as np

from ..errors import ReadError
from ._common import check_finite, read_bytes
from ._pointcloud import PointCloud
from ._registry import register_reader, register_writer

_V73_HINT = (
    "MATLAB v7.3 files are HDF5, which scipy.io.loadmat cannot read: re-save it in MATLAB with "
    "save(filename, 'p', '-v7'), or read it with h5py"
)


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
            raise ReadError(f"{where} the header claims shape {shape} of {dtype} ({need} bytes) "
                            f"but the file holds {size} bytes")
        fh.seek(0)  # files and zip members are seekable
        return fmt.read_array(fh, allow_pickle=False)
    except (ValueError, OSError, EOFError, SyntaxError, tokenize.TokenError) as exc:
        if isinstance(exc, ReadError):
            raise
        raise ReadError(f"{where} not a readable .npy file: {exc}") from None


def read_npy(path: Path) -> PointCloud:
    """Read an (N, 3) array saved by `numpy.save`."""
    with open(path, "rb") as fh:
        value = load_npy(fh, path.stat().st_size, path)
    if value.ndim != 2 or value.shape[1] != 3:
        raise ReadError(f"{path}: expected an (N, 3) array, got shape {value.shape}")
    if value.dtype.kind not in "biuf":
        raise ReadError(f"{path}: expected a numeric array, got dtype {value.dtype}")
    if len(value) == 0:
        raise ReadError(f"{path}: the array has 0 rows, no points")
    points = np.ascontiguousarray(value, dtype=np.float64)
    check_finite(points, path)
    return PointCloud(points, source=str(path), format="npy")


def write_npy(fh: BinaryIO, points: np.ndarray, *, binary: bool = True) -> None:
    """Write an (N, 3) float64 array with `numpy.save`; `binary` is ignored."""
    np.save(fh, points, allow_pickle=False)


def _describe(value: object) -> str:
    return f"{value.shape} {value.dtype}" if isinstance(value, np.ndarray) else type(
        value).__name__


def _is_points(value: object) -> bool:
    return (isinstance(value, np.ndarray) and value.ndim == 2 and value.shape[1] == 3
            and len(value) >= 1 and value.dtype.kind in "biuf")


def _select(variables: dict[str, object], path: Path, variable: str | None,
            fmt: str) -> PointCloud:
    """Return the N x 3 variable (by name, ``p``, or the only candidate) as a PointCloud."""
    listing = ", ".join(f"{k} {_describe(v)}" for k, v in variables.items()) or "none"
    candidates = [k for k, v in variables.items() if _is_points(v)]
    if variable is not None and variable not in variables:
        raise ReadError(f"{path}: no variable {variable!r}; variables: {listing}")
    name = variable or ("p" if "p" in variables else None)
    if name is None and len(candidates) != 1:
        reason = "no" if not candidates else f"{len(candidates)} ({', '.join(candidates)})"
        raise ReadError(f"{path}: no variable 'p' and {reason} N x 3 numeric variables; pass "
                        f"variable=<name>; variables: {listing}")
    name = name or candidates[0]
    value = variables[name]
    if not _is_points(value):
        transposed = isinstance(value, np.ndarray) and value.ndim == 2 and value.shape[0] == 3
        raise ReadError(f"{path}: variable {name!r} must be an N x 3 numeric array; got "
                        f"{_describe(value)}"
                        + (" (it looks transposed: store it as N x 3, e.g. p = p.')"
                           if transposed else ""))
    points = np.ascontiguousarray(value, dtype=np.float64)
    check_finite(points, path, lambda row: f"variable {name!r} row {row}")
    return PointCloud(points, source=str(path), format=fmt)


def read_mat(path: Path, variable: str | None = None) -> PointCloud:
    """Read points from a MATLAB ``.mat`` file."""
    import scipy.io

    head = read_bytes(path)[:128]
    if not head.strip(b"\x00 \t\r\n"):
        raise ReadError(f"{path}: empty file, no points")
    if head.startswith(b"MATLAB 7.3") or head.startswith(b"\x89HDF"):
        raise ReadError(f"{path}: {_V73_HINT}")
    try:
        contents = scipy.io.loadmat(str(path))
    except NotImplementedError as exc:  # scipy's message for v7.3
        raise ReadError(f"{path}: {_V73_HINT} ({exc})") from exc
    except MemoryError:
        raise
    except Exception as exc:  # scipy's MAT parsers raise IndexError, KeyError, ... on garbage
        raise ReadError(
            f"{path}: not a readable MATLAB file: {type(exc).__name__}: {exc}") from exc
    return _select({k: v for k, v in contents.items() if not k.startswith("__")}, path,
                   variable, "mat")


def read_npz(path: Path, variable: str | None = None) -> PointCloud:
    """Read points from a NumPy ``.npz`` archive (the same variable rules as ``.mat``)."""
    try:
        with zipfile.ZipFile(path) as archive:
            variables = {}
            for info in archive.infolist():
                with archive.open(info) as member:
                    name = info.filename.removesuffix(".npy")
                    variables[name] = load_npy(member, info.file_size, path, f"array {name!r}")
    except (zipfile.BadZipFile, OSError, EOFError, ValueError) as exc:
        if isinstance(exc, ReadError):
            raise
        raise ReadError(f"{path}: not a readable .npz archive: {exc}") from exc
    return _select(variables, path, variable, "npz")


register_reader(".npy", name="npy", points=read_npy)
register_writer(".npy", name="npy", points=write_npy)
register_reader(".mat", name="mat", points=read_mat, options=("variable",))
register_reader(".npz", name="npz", points=read_npz, options=("variable",))
