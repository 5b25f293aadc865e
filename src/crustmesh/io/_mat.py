"""MATLAB ``.mat`` (v4 to v7, read by `scipy.io.loadmat`) and NumPy ``.npz`` archives.

The points are an N x 3 numeric variable: the one named by ``variable=``; else ``p`` (the name
Giaccari's MyCrust samples use); else the only N x 3 numeric variable in the file. MATLAB v7.3
files are HDF5 containers that SciPy cannot read; they get a ReadError saying how to convert them.
"""

from __future__ import annotations

import logging
import zipfile
from pathlib import Path

import numpy as np

from ..errors import ReadError
from ._common import check_finite, read_bytes
from ._npy import load_npy
from ._pointcloud import PointCloud
from ._registry import register_reader

logger = logging.getLogger(__name__)

_DEFAULT = "p"
_V73_HINT = (
    "MATLAB v7.3 files are HDF5, which scipy.io.loadmat cannot read: re-save it in MATLAB with "
    "save(filename, 'p', '-v7'), or read it with h5py"
)


def _describe(value: object) -> str:
    if isinstance(value, np.ndarray):
        return f"{value.shape} {value.dtype}"
    return type(value).__name__


def _is_points(value: object) -> bool:
    return (
        isinstance(value, np.ndarray)
        and value.ndim == 2
        and value.shape[1] == 3
        and value.shape[0] >= 1
        and value.dtype.kind in "biuf"
    )


def select_points(
    variables: dict[str, object], path: Path, variable: str | None
) -> tuple[str, np.ndarray]:
    """Choose the N x 3 variable (by name, ``p``, or the only candidate) and validate it."""
    listing = ", ".join(f"{k} {_describe(v)}" for k, v in variables.items()) or "none"
    if variable is not None:
        if variable not in variables:
            raise ReadError(f"{path}: no variable {variable!r}; variables: {listing}")
        name = variable
    elif _DEFAULT in variables:
        name = _DEFAULT
    else:
        candidates = [k for k, v in variables.items() if _is_points(v)]
        if len(candidates) != 1:
            reason = "no" if not candidates else f"{len(candidates)} ({', '.join(candidates)})"
            raise ReadError(
                f"{path}: no variable {_DEFAULT!r} and {reason} N x 3 numeric variables; pass "
                f"variable=<name>; variables: {listing}"
            )
        name = candidates[0]
    value = variables[name]
    if not _is_points(value):
        hint = ""
        if isinstance(value, np.ndarray) and value.ndim == 2 and value.shape[0] == 3:
            hint = " (it looks transposed: store it as N x 3, e.g. p = p.')"
        raise ReadError(
            f"{path}: variable {name!r} must be an N x 3 numeric array; got {_describe(value)}"
            f"{hint}"
        )
    points = np.ascontiguousarray(value, dtype=np.float64)
    check_finite(points, path, lambda row: f"variable {name!r} row {row}")
    return name, points


def read_mat(path: Path, variable: str | None = None) -> PointCloud:
    """Read points from a MATLAB ``.mat`` file.

    Parameters
    ----------
    path : Path
        The file.
    variable : str, optional
        The variable holding the N x 3 points. Default: ``p``, else the only N x 3 numeric
        variable.

    Returns
    -------
    PointCloud
    """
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
            f"{path}: not a readable MATLAB file: {type(exc).__name__}: {exc}"
        ) from exc
    variables = {k: v for k, v in contents.items() if not k.startswith("__")}
    name, points = select_points(variables, path, variable)
    logger.debug("%s: variable %r, %d points", path, name, len(points))
    return PointCloud(points, source=str(path), format="mat", n_rows=len(points))


def read_npz(path: Path, variable: str | None = None) -> PointCloud:
    """Read points from a NumPy ``.npz`` archive (same variable rules as ``.mat``).

    Parameters
    ----------
    path : Path
        The file.
    variable : str, optional
        The array holding the points. Default: ``p``, else the only N x 3 numeric array.

    Returns
    -------
    PointCloud
    """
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
    _, points = select_points(variables, path, variable)
    return PointCloud(points, source=str(path), format="npz", n_rows=len(points))


register_reader(".mat", name="mat", points=read_mat, options=("variable",))
register_reader(".npz", name="npz", points=read_npz, options=("variable",))
