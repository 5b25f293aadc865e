"""Argument checks shared by the public functions: one place for every message."""

from __future__ import annotations

import os
from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike

from .errors import InputError, InputTypeError


def as_points(points: ArrayLike, name: str = "points", min_rows: int = 1) -> np.ndarray:
    """Return `points` as a C-contiguous float64 array of shape (N, 3), never a view to modify.

    Parameters
    ----------
    points : (N, 3) array_like of float, or a point cloud of a supported library
        Coordinates; Open3D, trimesh, PyVista, laspy and pandas objects give theirs
        (`crustmesh.interop`).
    name : str
        Parameter name used in error messages.
    min_rows : int
        Smallest accepted N.

    Returns
    -------
    (N, 3) ndarray of float64

    Raises
    ------
    TypeError
        If the values are not numbers.
    ValueError
        If the shape is wrong, a coordinate is NaN or infinite, or a point cloud object lacks
        its coordinates (the message names its type and what is missing).
    """
    if not isinstance(points, np.ndarray):
        from .interop import coordinates, is_foreign

        if is_foreign(points):
            points = coordinates(points, name)
    try:
        arr = np.asarray(points, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        hint = ("; to read a file, pass crustmesh.read_points(path)"
                if isinstance(points, (str, os.PathLike)) else "")
        raise InputTypeError(
            f"{name} must be an (N, 3) array of numbers; got {type(points).__name__}{hint}"
        ) from exc
    if arr.ndim != 2 or arr.shape[1] != 3 or arr.shape[0] < min_rows:
        raise InputError(f"{name} must have shape (N, 3) with N >= {min_rows}; got {arr.shape}")
    finite = np.isfinite(arr).all(axis=1)
    if not finite.all():
        row = int(np.flatnonzero(~finite)[0])
        raise InputError(
            f"{name} must be finite; row {row} is {arr[row].tolist()} "
            f"({int((~finite).sum())} non-finite rows in all)"
        )
    return np.array(arr, dtype=np.float64, order="C", copy=True)


def as_faces(
    faces: ArrayLike, n_vertices: int, name: str = "faces", corners: int = 3
) -> np.ndarray:
    """Return `faces` as a C-contiguous int64 (K, corners) array of indices below `n_vertices`.

    ``corners=2`` checks edges.

    Raises
    ------
    ValueError
        If the shape is wrong or an index is out of range.
    """
    arr = np.asarray(faces)
    if arr.size == 0:
        arr = arr.reshape(0, corners)
    if arr.ndim != 2 or arr.shape[1] != corners:
        raise InputError(f"{name} must have shape (K, {corners}); got {arr.shape}")
    if not np.issubdtype(arr.dtype, np.integer):
        raise InputTypeError(f"{name} must hold integer vertex indices; got dtype {arr.dtype}")
    arr = np.ascontiguousarray(arr, dtype=np.int64)
    if arr.size and (arr.min() < 0 or arr.max() >= n_vertices):
        bad = int(arr.min()) if arr.min() < 0 else int(arr.max())
        raise InputError(f"{name} index {bad} is out of range for {n_vertices} vertices")
    return arr


def check_choice(value: str, name: str, choices: Iterable[str]) -> str:
    """Return `value` if it is one of `choices`, else raise a ValueError listing them."""
    options = tuple(choices)
    if value not in options:
        listed = ", ".join(repr(c) for c in options)
        raise InputError(f"{name} must be one of {listed}; got {value!r}")
    return value


def check_range(
    value: float,
    name: str,
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """Return `value` as a float if it lies in the given interval, else raise a ValueError."""
    try:
        number = float(value)
    except (TypeError, ValueError) as exc:
        raise InputTypeError(f"{name} must be a number; got {value!r}") from exc
    if not np.isfinite(number):
        raise InputError(f"{name} must be finite; got {value!r}")
    too_low = low is not None and (number <= low if low_open else number < low)
    too_high = high is not None and (number >= high if high_open else number > high)
    if too_low or too_high:
        lo = "-inf" if low is None else f"{low:g}"
        hi = "inf" if high is None else f"{high:g}"
        opening = "(" if low_open or low is None else "["
        closing = ")" if high_open or high is None else "]"
        interval = f"{opening}{lo}, {hi}{closing}"
        raise InputError(f"{name} must lie in {interval}; got {value!r}")
    return number


def check_count(value: int, name: str, high: int) -> int:
    """Return `value` as an int if it is a whole number in [0, `high`], else raise a ValueError."""
    whole = isinstance(value, (int, np.integer)) and not isinstance(value, bool)
    if not whole or not 0 <= value <= high:
        raise InputError(f"{name} must be an integer from 0 to {high}; got {value!r}")
    return int(value)
