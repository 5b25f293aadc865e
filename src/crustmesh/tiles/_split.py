"""Cut a point cloud into tiles of balanced point counts by k-d median splits."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._memory import FIXED_BYTES, SAFETY, estimate_peak
from ..errors import InputError

__all__ = ["TileLayout", "choose_tile_count", "split_points"]

#: Points a tile holds (core and halo) per point of its core, assumed when sizing tiles: the
#: halo and cubes of the built-in shapes' tiles measured 1.1-1.8 cores at 100k-200k points.
HALO_FACTOR = 2.0
#: Below this many points per tile, more tiles cost more (halo, start-up) than they save.
MIN_TILE_POINTS = 50_000


@dataclass(frozen=True)
class TileLayout:
    """Tiles of a point cloud: their cores as boxes and as ranges of a reordering of the points.

    Attributes
    ----------
    order : (N,) ndarray of int64
        Input rows in tile order: tile t's core is ``order[offsets[t]:offsets[t + 1]]``, rows
        ascending within a tile.
    offsets : (T + 1,) ndarray of int64
        Start of each tile's core in `order`, then N.
    lower, upper : (T, 3) ndarray of float64
        Each core's box: the cells of the k-d tree, which cover the points' bounding box; a
        point on a splitting plane lies in the closed boxes on both sides but in one core.
    """

    order: np.ndarray
    offsets: np.ndarray
    lower: np.ndarray
    upper: np.ndarray

    @property
    def n_tiles(self) -> int:
        """Number of tiles T."""
        return len(self.lower)


def split_points(points: np.ndarray, n_tiles: int) -> TileLayout:
    """Split `points` into `n_tiles` cores of nearly equal point counts.

    Each step cuts a cell holding k tiles' worth of points across its longest side, at the
    point-count quantile floor(k / 2) / k, so any tile count gives counts that differ by at
    most one point per level.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        The points, any units.
    n_tiles : int
        Number of tiles, 1 <= n_tiles <= N.

    Returns
    -------
    TileLayout

    Raises
    ------
    ValueError
        If `n_tiles` is not an integer in [1, N].

    Examples
    --------
    >>> import numpy as np
    >>> layout = split_points(np.random.default_rng(0).random((1000, 3)), 8)
    >>> np.diff(layout.offsets).tolist()
    [125, 125, 125, 125, 125, 125, 125, 125]
    """
    n = len(points)
    if isinstance(n_tiles, bool) or int(n_tiles) != n_tiles or not 1 <= n_tiles <= n:
        raise InputError(f"tiles must be an integer in [1, {n}] (the point count); "
                         f"got {n_tiles!r}")
    order, lower, upper = [], [], []
    stack = [(np.arange(n), points.min(axis=0), points.max(axis=0), int(n_tiles))]
    while stack:  # depth first, left before right: neighbouring tiles get neighbouring numbers
        rows, lo, hi, k = stack.pop()
        if k == 1:
            order.append(np.sort(rows))
            lower.append(lo)
            upper.append(hi)
            continue
        axis = int(np.argmax(hi - lo))
        m = len(rows) * (k // 2) // k
        values = points[rows, axis]
        part = np.argpartition(values, m)
        plane = values[part[m]]
        left_hi, right_lo = hi.copy(), lo.copy()
        left_hi[axis] = right_lo[axis] = plane
        stack.append((rows[part[m:]], right_lo, hi, k - k // 2))
        stack.append((rows[part[:m]], lo, left_hi, k // 2))
    offsets = np.zeros(len(order) + 1, dtype=np.int64)
    offsets[1:] = np.cumsum([len(o) for o in order])
    return TileLayout(np.concatenate(order).astype(np.int64), offsets,
                      np.array(lower), np.array(upper))


def choose_tile_count(n_points: int, method: str, worker_memory: int | None,
                      n_workers: int) -> int:
    """Return the tile count for `n_points` so that one tile fits one worker's memory.

    Parameters
    ----------
    n_points : int
        Points of the whole cloud.
    method : str
        The method (its per-point memory model is `crustmesh._memory.estimate_peak`).
    worker_memory : int or None
        Bytes one worker may use; None when unknown (then only the worker count counts).
    n_workers : int
        Workers available: every worker gets a tile when there are enough points.

    Returns
    -------
    int
        At least 1, at least `n_workers` unless the tiles would hold fewer than
        `MIN_TILE_POINTS` points, and enough that a core with its halo (`HALO_FACTOR`) fits.
    """
    count = max(1, min(n_workers, n_points // MIN_TILE_POINTS))
    if worker_memory is not None:
        per_point = estimate_peak(1_000_000, method) - estimate_peak(0, method)
        room = worker_memory - SAFETY * FIXED_BYTES[method]
        capacity = max(1.0, room / (per_point / 1_000_000) / HALO_FACTOR)
        count = max(count, math.ceil(n_points / capacity))
    return int(min(count, n_points))
