"""ASPRS LAS / LAZ lidar point clouds through the optional `laspy` package.

`laspy` is imported on first use. Without it a `LasBackendError` (both a ReadError and a
BackendUnavailableError) says how to install it; ``.laz`` additionally needs a LAZ backend
(``lazrs`` or ``laszip``). Coordinates are the scaled and offset x, y, z; the other dimensions
(intensity, classification, GPS time, ...) become ``PointCloud.point_data``.
"""

from __future__ import annotations

import importlib
import logging
from pathlib import Path

import numpy as np

from .. import interop
from ..errors import BackendUnavailableError, ReadError
from ._common import check_finite
from ._pointcloud import PointCloud
from ._registry import register_reader

logger = logging.getLogger(__name__)


class LasBackendError(ReadError, BackendUnavailableError):
    """Reading LAS/LAZ needs an optional package that is not installed."""


def _laspy():
    try:
        return importlib.import_module("laspy")
    except ImportError as exc:
        raise LasBackendError(
            "reading .las/.laz files needs the optional package laspy: pip install crustmesh[las]"
        ) from exc


def read_las(path: Path) -> PointCloud:
    """Read the x, y, z and other dimensions of a LAS or LAZ file.

    Raises a `LasBackendError` if laspy (or, for ``.laz``, a LAZ backend) is not installed, a
    `ReadError` if the file is not a readable LAS/LAZ file or holds no points.
    """
    laspy = _laspy()
    try:
        las = laspy.read(str(path))
    except Exception as exc:  # laspy raises its own LaspyException and plain errors
        text = str(exc)
        if "LazBackend" in text or ("laz" in text.lower() and "backend" in text.lower()):
            raise LasBackendError(
                f"{path}: reading .laz needs a LAZ backend: pip install 'laspy[lazrs]' ({text})"
            ) from exc
        raise ReadError(f"{path}: not a readable LAS/LAZ file: {text}") from exc
    points = np.ascontiguousarray(interop.coordinates(las), dtype=np.float64)  # scaled x, y, z
    if len(points) == 0:
        raise ReadError(f"{path}: LAS file holds 0 points")
    check_finite(points, path, lambda row: f"point {row}")
    logger.debug("%s: %d LAS points", path, len(points))
    # Every dimension but X, Y, Z; red, green, blue as one uint8 (N, 3) "color".
    return PointCloud(points, source=str(path), format=path.suffix.lower().lstrip("."),
                      n_rows=len(points), point_data=interop.point_data(las))


register_reader((".las", ".laz"), name="las", points=read_las)
