"""Samples that nearly coincide, found and merged into the first of their cluster.

Two samples a tiny fraction of the spacing apart (a scan pass repeated, coordinates rounded
differently on the way) make a Delaunay edge with no direction the surface gives: the
triangles on it stand across the surface, and the umbrella filter tears there. On 3,000
samples of a sphere with half of them repeated 1e-14 to 1e-6 of the diameter away, `auto`
returned 1,000-1,300 boundary edges before this merge, and none after. Exact copies are merged
by the Delaunay step already; this merges the near ones, for `method="auto"`.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

__all__ = ["NEAR_DUPLICATE_RATIO", "NearDuplicates", "near_copies", "near_duplicates",
           "near_tolerance"]

#: Samples closer than this times the median distance to the 16th neighbour are merged. Of
#: uniform random samples of a surface about 1 in 10^7 has a neighbour that close.
NEAR_DUPLICATE_RATIO = 1e-4


def near_tolerance(reach: np.ndarray) -> float:
    """Return the merge distance, `NEAR_DUPLICATE_RATIO` x the median of `reach`.

    `reach` (M,) holds the samples' distances to their 16th neighbour (`NoiseEstimate.reach`).
    """
    return NEAR_DUPLICATE_RATIO * float(np.median(reach))


def near_copies(spacing: np.ndarray, reach: np.ndarray) -> np.ndarray:
    """(M,) bool: which samples have another sample within `near_tolerance`, not an exact copy.

    `spacing` (M,) and `reach` (M,) are a `NoiseEstimate`'s nearest and 16th neighbour
    distances.
    """
    return (spacing > 0) & (spacing <= near_tolerance(reach))


class NearDuplicates:
    """Which input rows a reconstruction keeps, each other row merged into its cluster's first.

    Parameters
    ----------
    representative : (N,) ndarray of int64
        Per input row, the first row of its cluster (itself when kept).
    n_exact : int
        Merged rows that are exact copies of their representative.
    tolerance : float
        The merge distance, in the points' units.
    """

    def __init__(self, representative: np.ndarray, n_exact: int, tolerance: float) -> None:
        self.representative = representative
        self.kept = np.flatnonzero(representative == np.arange(len(representative)))
        self.n_exact = n_exact
        self.tolerance = tolerance

    @property
    def n_merged(self) -> int:
        """Rows merged into another, exact copies included."""
        return len(self.representative) - len(self.kept)

    @property
    def slot(self) -> np.ndarray:
        """(N,) int64: per input row, its representative's row among the kept ones."""
        return np.searchsorted(self.kept, self.representative)


def near_duplicates(points: np.ndarray, tolerance: float) -> NearDuplicates:
    """Cluster the samples within `tolerance` of one another (transitively).

    Parameters
    ----------
    points : (N, 3) ndarray of float64
        The samples.
    tolerance : float
        The merge distance, in the points' units, > 0.

    Returns
    -------
    NearDuplicates
    """
    n = len(points)
    pairs = cKDTree(points).query_pairs(tolerance, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs), dtype=np.int8), (pairs[:, 0], pairs[:, 1])),
                       shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    first = np.full(labels.max() + 1, n, dtype=np.int64)
    np.minimum.at(first, labels, np.arange(n))
    representative = first[labels]
    merged = np.flatnonzero(representative != np.arange(n))
    n_exact = int(np.all(points[merged] == points[representative[merged]], axis=1).sum())
    return NearDuplicates(representative, n_exact, float(tolerance))
