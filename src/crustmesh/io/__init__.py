"""Reading and writing point clouds and meshes.

One registry maps file extensions to reader and writer functions (one module per format).

- `read_points` -> `PointCloud`: ``.pts`` ``.xyz`` ``.txt`` ``.csv`` ``.ply`` ``.off`` ``.obj``
  ``.stl`` ``.pcd`` ``.mat`` ``.npy`` ``.npz`` ``.las`` ``.laz``
- `read_mesh` -> `Mesh`: ``.ply`` ``.obj`` ``.off`` ``.stl``
- `write_mesh`: ``.ply`` ``.obj`` ``.off`` ``.stl``
- `write_points`: ``.ply`` ``.xyz`` ``.pts`` ``.npy``

Writes are atomic: a temporary file in the destination folder is renamed into place when
complete. `check_writable` refuses an output path before any work is done for it. New formats
can be added with `register_reader` / `register_writer`.
"""

from __future__ import annotations

# Each format module registers itself on import.
from . import _arrays, _las, _obj, _off, _pcd, _ply, _stl, _xyz  # noqa: F401
from ._atomic import atomic_output, write_text_atomic
from ._las import LasBackendError
from ._pointcloud import PointCloud
from ._registry import (
    check_writable,
    read_mesh,
    read_points,
    register_reader,
    register_writer,
    supported_extensions,
    write_mesh,
    write_points,
)

__all__ = [
    "LasBackendError",
    "PointCloud",
    "atomic_output",
    "check_writable",
    "read_mesh",
    "read_points",
    "register_reader",
    "register_writer",
    "supported_extensions",
    "write_mesh",
    "write_points",
    "write_text_atomic",
]
