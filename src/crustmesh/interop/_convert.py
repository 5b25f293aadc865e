"""Recognise a point container from another library and take its coordinates and attributes."""

from __future__ import annotations

import importlib
from types import ModuleType
from typing import Any

import numpy as np

from ..errors import BackendUnavailableError, InputError, InputTypeError

__all__ = ["coordinates", "group_fields", "is_foreign", "point_cloud", "point_data", "require",
           "type_name"]

#: Top-level package of an object's type -> the adapter module converting it.
_ADAPTERS = {
    "open3d": "_open3d",
    "trimesh": "_trimesh",
    "pyvista": "_pyvista",
    "pandas": "_pandas",
    "laspy": "_laspy",
    "crustmesh": "_crustmesh",
}
INSTALL_HINT = "pip install 'crustmesh[interop]'"


def _library(obj: Any) -> str | None:
    """Return the supported library whose class `obj` is (or derives from), else None."""
    for cls in type(obj).__mro__:
        root = (getattr(cls, "__module__", None) or "").partition(".")[0]
        if root in _ADAPTERS:
            return root
    return None


def _adapter(obj: Any) -> ModuleType | None:
    library = _library(obj)
    if library is None:
        return None
    return importlib.import_module(f"{__package__}.{_ADAPTERS[library]}")


def type_name(obj: Any) -> str:
    """``"open3d PointCloud"``: the library and the class name of `obj`, for messages."""
    library = _library(obj) or type(obj).__module__.partition(".")[0]
    return f"{library} {type(obj).__name__}"


def is_foreign(obj: Any) -> bool:
    """Whether `obj` is a point container of a supported library (not a plain array).

    Parameters
    ----------
    obj : object
        Anything.

    Returns
    -------
    bool
        True for the objects listed in `crustmesh.interop`; False for NumPy arrays, lists and
        anything else, which `numpy.asarray` handles or rejects.
    """
    return not isinstance(obj, np.ndarray) and _library(obj) is not None


def coordinates(obj: Any, name: str = "points") -> np.ndarray:
    """Return the (N, 3) coordinates of a point container from a supported library.

    Parameters
    ----------
    obj : object
        See `crustmesh.interop` for the supported types.
    name : str
        Parameter name used in error messages.

    Returns
    -------
    (N, 3) ndarray
        The coordinates as the object holds them (float32 or float64; not yet validated).

    Raises
    ------
    InputTypeError
        If `obj` is not of a supported type.
    InputError
        If `obj` lacks what its coordinates need (the message names the type and what is
        missing, for example "pandas DataFrame has no column 'z'").
    """
    adapter = _adapter(obj)
    if adapter is None:
        raise InputTypeError(
            f"{name} must be an (N, 3) array or a point cloud of a supported library; got "
            f"{type(obj).__name__}"
        )
    return adapter.coordinates(obj, name)


def point_data(obj: Any) -> dict[str, np.ndarray]:
    """Return the per-point attributes `obj` holds besides its coordinates.

    Parameters
    ----------
    obj : object
        A point container (see `crustmesh.interop`); anything else has none.

    Returns
    -------
    dict of str to (N, ...) ndarray
        ``"color"`` (N, 3) or (N, 4) uint8, ``"normal"`` (N, 3) float64 and the other fields
        under their own names; empty for plain arrays.
    """
    adapter = _adapter(obj)
    if adapter is None:
        return {}
    data = adapter.point_data(obj)
    n = len(adapter.coordinates(obj, "points"))
    for key, values in data.items():
        if len(values) != n:
            raise InputError(
                f"{type_name(obj)}: its {key!r} data has {len(values)} rows for {n} points"
            )
    return data


def point_cloud(obj: Any):
    """Return `obj` as a crustmesh `PointCloud`: validated coordinates and ``point_data``.

    Parameters
    ----------
    obj : object
        A point container (see `crustmesh.interop`) or an (N, 3) array_like.

    Returns
    -------
    PointCloud
        ``points`` (N, 3) float64; ``format`` the library's name (``"numpy"`` for arrays) and
        ``source`` the type, for example ``"open3d PointCloud"``.

    Raises
    ------
    InputError
        As `coordinates`, or if a coordinate is not finite.

    Examples
    --------
    >>> import numpy as np
    >>> point_cloud(np.eye(3)).points.shape
    (3, 3)
    """
    from .._validation import as_points
    from ..io import PointCloud

    if isinstance(obj, PointCloud):
        return obj
    points = as_points(obj, min_rows=0)
    foreign = is_foreign(obj)
    return PointCloud(
        points,
        source=type_name(obj) if foreign else type(obj).__name__,
        format=_library(obj) if foreign else "numpy",
        point_data=point_data(obj),
    )


def require(module: str, feature: str) -> ModuleType:
    """Import the optional `module` for `feature`, or say how to install it.

    Raises
    ------
    BackendUnavailableError
        If `module` cannot be imported; the message names `feature` and the pip extra.
    """
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise BackendUnavailableError(
            f"{feature} needs the optional package {module}: {INSTALL_HINT} (or pip install "
            f"{module}); importing it failed: {exc}"
        ) from exc


def vertex_field(mesh: Any, key: str, widths: tuple[int, ...]) -> np.ndarray | None:
    """``mesh.vertex_data[key]`` if present, checked to be (N, w) numbers with w in `widths`.

    Raises
    ------
    InputError
        If the entry has another shape or holds no numbers; the message names the key.
    """
    values = mesh.vertex_data.get(key)
    if values is None:
        return None
    values = np.asarray(values)
    if values.ndim != 2 or values.shape[1] not in widths or values.dtype.kind not in "biuf":
        shapes = " or ".join(f"(N, {w})" for w in widths)
        raise InputError(
            f"vertex_data[{key!r}] must be a {shapes} array of numbers; got shape "
            f"{values.shape} dtype {values.dtype}"
        )
    return values


def color_to_uint8(values: np.ndarray) -> np.ndarray:
    """Colours (N, 3 or 4) as uint8.

    Floats of at most 1 are fractions (Open3D) and are scaled by 255; larger floats and
    integers up to 255 are taken as they are; integers above 255 are 16-bit (LAS) and shifted.
    """
    values = np.asarray(values)
    top = values.max(initial=0)
    if values.dtype.kind == "f":
        scaled = values * 255 if top <= 1 else values
        return np.rint(np.clip(scaled, 0, 255)).astype(np.uint8)
    if top > 255:
        return (values.astype(np.int64) >> 8).clip(0, 255).astype(np.uint8)
    return values.clip(0, 255).astype(np.uint8)


def color_to_float(values: np.ndarray) -> np.ndarray:
    """Colours (N, 3 or 4) as float64 in [0, 1] (uint8 divided by 255; floats kept)."""
    values = np.asarray(values)
    if values.dtype.kind == "f":
        return values.astype(np.float64)
    return color_to_uint8(values) / 255.0


def group_fields(fields: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Join named per-point columns into crustmesh's ``point_data`` layout.

    ``nx ny nz`` become ``"normal"`` (N, 3) float64, ``red green blue [alpha]`` become
    ``"color"`` (N, 3 or 4) uint8 (names in any case); every other field keeps its name.

    Parameters
    ----------
    fields : dict of str to (N, ...) ndarray
        Columns without the coordinates.

    Returns
    -------
    dict of str to (N, ...) ndarray, C-contiguous
    """
    lower = {key.lower(): key for key in fields}
    out: dict[str, np.ndarray] = {}
    used: set[str] = set()
    if {"nx", "ny", "nz"} <= lower.keys():
        keys = [lower[c] for c in ("nx", "ny", "nz")]
        out["normal"] = np.column_stack([fields[k] for k in keys]).astype(np.float64)
        used.update(keys)
    if {"red", "green", "blue"} <= lower.keys():
        keys = [lower[c] for c in ("red", "green", "blue", "alpha") if c in lower]
        out["color"] = color_to_uint8(np.column_stack([fields[k] for k in keys]))
        used.update(keys)
    for key, values in fields.items():
        if key not in used:
            out[key] = np.asarray(values)
    return {key: np.ascontiguousarray(values) for key, values in out.items()}
