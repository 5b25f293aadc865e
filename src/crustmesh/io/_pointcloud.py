"""The `PointCloud` result of `read_points`."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError

__all__ = ["PointCloud"]


@dataclass(frozen=True, eq=False, repr=False)
class PointCloud:
    """Points read from a file, with where they came from.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        C-contiguous coordinates, all finite.
    source : str
        The path the points were read from.
    format : str
        The format name, for example ``"ply"`` or ``"pcd"``.
    n_dropped : int
        Points skipped because a coordinate was NaN or infinite. Only the PCD reader drops
        points (organised PCD scans mark missing cells with NaN); every other reader rejects
        non-finite values with a `ReadError`.
    n_rows : int
        Points (rows, vertices, cells) the file declared or held, ``N + n_dropped``.
        Default (or any negative value): computed as ``N + n_dropped``.
    point_data : dict of str to (N, ...) ndarray
        Per-point attributes the file holds besides x, y, z, one row per kept point: colours
        as ``"color"`` (N, 3) or (N, 4) uint8 (red, green, blue[, alpha]), ``"normal"`` (N, 3),
        and scalar fields under their own names (``"intensity"``, ``"classification"``, ...).
        Read from PLY, PCD and LAS; empty for the other formats. Default: empty.

    Notes
    -----
    ``np.asarray(cloud)`` returns `points`, so a `PointCloud` can be passed wherever an
    ``(N, 3)`` array is accepted.
    """

    points: np.ndarray
    source: str
    format: str
    n_dropped: int = 0
    n_rows: int = -1
    point_data: dict[str, np.ndarray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.n_rows < 0:
            object.__setattr__(self, "n_rows", len(self.points) + self.n_dropped)
        for name, values in self.point_data.items():
            if len(values) != len(self.points):
                raise InputError(
                    f"point_data[{name!r}] must have {len(self.points)} rows; got {len(values)}"
                )

    @property
    def n_points(self) -> int:
        """Number of points kept, N."""
        return len(self.points)

    def __len__(self) -> int:
        return len(self.points)

    def __array__(self, dtype: np.dtype | None = None, copy: bool | None = None) -> np.ndarray:
        if copy:
            return np.array(self.points, dtype=dtype, copy=True)
        if dtype is None or np.dtype(dtype) == self.points.dtype:
            return self.points
        if copy is False:
            raise ValueError(f"cannot convert the float64 points to {dtype} without a copy")
        return self.points.astype(dtype)

    def __repr__(self) -> str:
        return (
            f"PointCloud(n_points={self.n_points}, format={self.format!r}, "
            f"source={self.source!r}, n_dropped={self.n_dropped}, n_rows={self.n_rows}"
            + (f", point_data={sorted(self.point_data)}" if self.point_data else "")
            + ")"
        )
