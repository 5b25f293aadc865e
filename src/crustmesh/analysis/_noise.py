"""Noise of a point sample, from local quadric fits to each sample's nearest neighbours.

The fit's residual estimates the noise; moving the sample onto its fit removes it.
`estimate_noise` gives one residual per sample from a fixed neighbourhood (16 samples), which
reads low once the noise approaches the spacing: a ball of 16 noisy samples is then thinner
than the noise band, and the fit follows the noise. `measure_noise` gives one figure for the
whole sample that stays right there: it widens the neighbourhood until it is several noise
deviations across and fits only its central cylinder, whose height window holds the whole band.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .._spatial import spatial_order
from .._validation import as_points, check_count
from ..delaunay import require_native
from ..errors import InputError

#: The most projection steps `denoise_points` takes: two leave about s / 2.4 of noise s, and
#: more only round the shape further.
MAX_DENOISE_STEPS = 100
_CHUNK = 1 << 16  # samples per chunk: bounds the (chunk, k) neighbour queries


@dataclass(frozen=True, eq=False)
class NoiseEstimate:
    """Estimated noise of a point sample.

    Attributes
    ----------
    sigma : (N,) ndarray of float64
        Per sample, the RMS residual of a least-squares quadric height field z = q(x, y) fitted
        to its `k` nearest neighbours in their principal frame: the standard deviation of the
        noise normal to the surface, in the points' units. The quadric absorbs the curvature,
        so a smooth, well-sampled surface gives about 0.
    spacing : (N,) ndarray of float64
        Distance to the nearest other sample (0 for a duplicate).
    reach : (N,) ndarray of float64
        Distance to the farthest of the `k` neighbours fitted: the fit's radius.
    """

    sigma: np.ndarray
    spacing: np.ndarray
    reach: np.ndarray

    @property
    def relative(self) -> float:
        """Median noise over median spacing, a unitless noise level.

        Measured: 0.003-0.08 on the clean meshes and scans of the shared data (0.3 at the
        block's sharp edges, 0.65 on the sparse knot.pts, where the fit misses the surface),
        about 0.14, 0.28 and 0.55 with Gaussian noise of 0.05%, 0.1% and 0.25% of the diagonal
        on 20k samples of a sphere, torus or knot.
        """
        spacing = float(np.median(self.spacing))
        return float(np.median(self.sigma)) / spacing if spacing > 0 else 0.0


@dataclass(frozen=True)
class NoiseLevel:
    """One noise figure for a whole point sample (`measure_noise`).

    Attributes
    ----------
    sigma : float
        The standard deviation of the noise normal to the surface, in the points' units (for
        isotropic Gaussian noise, that of each coordinate). An upper bound where the surface
        has sharp edges or is sampled too sparsely for a quadric to follow it.
    spacing : float
        The median distance from a sample to its nearest neighbour that uniform random samples
        of the same density on the surface would have, in the points' units: sqrt(ln 2 / (pi
        density)), the density (samples per unit area) counted in the fitted cylinders. Unlike
        the measured nearest-neighbour distance it does not shrink when noise thickens the
        sample into a slab.
    neighbours : int
        Neighbours per fit at the chosen scale (the smallest with a reach of at least
        `REACH_PER_SIGMA` times sigma).
    """

    sigma: float
    spacing: float
    neighbours: int

    @property
    def relative(self) -> float:
        """The noise over the spacing, a unitless noise level (0 when the spacing is 0)."""
        return self.sigma / self.spacing if self.spacing > 0 else 0.0


#: The neighbourhood must reach this many sigmas: the fitted cylinder (half the reach across)
#: then has a height window of 0.87 x the reach, 3.5 sigma, and holds the whole noise band.
#: Measured on 10,000 samples of a sphere and an ellipsoid at noise of 5 x the spacing: reaches
#: of 2.2, 3 and 4 sigma read 0.82, 0.93 and 0.99-1.02 of the noise.
REACH_PER_SIGMA = 4.0
#: The fitted cylinder's radius over the neighbourhood's reach (a quarter of a flat ball's
#: samples: 16 of the first 64).
_CYLINDER = 0.5
_FIRST_SCALE = 64
_MAX_SCALE = 2048


def measure_noise(
    points: ArrayLike, *, queries: int = 4000, rng: int | np.random.Generator | None = 0
) -> NoiseLevel:
    """Measure the noise of a whole point sample, right also when it exceeds the spacing.

    At `queries` random samples, fit a quadric height field (z = q(x, y) in the principal frame
    of the k nearest neighbours) to the neighbours within half the k-th neighbour's distance
    of the sample laterally, for k = 64, 128, ... and take the first k whose neighbourhood
    reaches `REACH_PER_SIGMA` times the noise measured with it. The noise is the median
    over the queries of the residual variance over its degrees of freedom, divided by the median
    of a chi-square variable over its degrees of freedom (Wilson-Hilferty), so that Gaussian
    noise reads its own deviation.

    Parameters
    ----------
    points : (N, 3) array_like of float
        Surface samples, N > 64.
    queries : int
        Samples to fit at (all of them when N is smaller); their neighbours come from every
        sample. Default: 4000.
    rng : int, numpy.random.Generator or None
        Chooses the queries. Default: 0 (the same queries on every call).

    Returns
    -------
    NoiseLevel

    Raises
    ------
    BackendUnavailableError
        If the native module (which fits the quadrics) was not built.

    Notes
    -----
    Why it holds: the quadric absorbs the curvature (what it misses grows with the cube of the
    cylinder's radius, and the smallest admissible scale is taken); the cylinder's height
    window spans the noise band, so the fit sees the whole spread; at the first scale the
    cylinder holds about 16 samples, enough degrees of freedom to estimate a variance.
    Measured on 6,000-100,000 samples of a sphere, torus, knot, thin torus and ellipsoid with
    noise of 0.05 to 5 x the spacing (`benchmarks/bench_noise.py --estimate`): within 3% of the
    true deviation in 88 of 105 cases, within 20% in 99; the others (1.24-2.09 x) have noise
    above a fifth of the smallest radius of curvature, where the cylinder no longer fits one
    sheet of the surface. Exact duplicates count as samples. O(queries x k) time and memory
    beyond the k-d tree.
    """
    pts = as_points(points)
    if len(pts) <= _FIRST_SCALE:
        raise InputError(f"measuring noise needs more than {_FIRST_SCALE} points; got {len(pts)}")
    if int(queries) != queries or queries < 1:
        raise InputError(f"queries must be an integer >= 1; got {queries!r}")
    from scipy.spatial import cKDTree

    native = require_native("measure_noise")
    tree = cKDTree(pts)
    rows = np.arange(len(pts))
    if len(pts) > queries:
        rows = np.sort(np.random.default_rng(rng).choice(len(pts), int(queries), replace=False))
    best, best_ratio, k = None, -1.0, _FIRST_SCALE
    while True:
        k = min(k, len(pts))
        level, reach = _measure_at(native, tree, pts, rows, k)
        ratio = reach / level.sigma if level.sigma > 0 else np.inf
        if ratio <= best_ratio:  # the fit now misses the surface faster than it widens
            return best
        best, best_ratio = level, ratio
        if ratio >= REACH_PER_SIGMA or k >= min(_MAX_SCALE, len(pts)):
            return best
        k *= 2


def _measure_at(
    native, tree, pts: np.ndarray, rows: np.ndarray, k: int
) -> tuple[NoiseLevel, float]:
    """Measure the noise with `k` neighbours of each of `rows`; also the median k-th distance.

    Each query's fit is restricted to its neighbours within `_CYLINDER` x the k-th distance
    laterally (`crustmesh._native.cylinder_fits`): the residual variance over the median of its
    chi-square distribution (NaN with fewer than 4 degrees of freedom), and the samples per unit
    area of that disc.
    """
    variance, density, reach = [], [], []
    step = _CHUNK // k + 1
    for start in range(0, len(rows), step):
        dist, index = tree.query(pts[rows[start:start + step]], k=k, workers=-1)
        kth = np.ascontiguousarray(dist[:, -1])
        v, d = native.cylinder_fits(pts, index, kth, _CYLINDER)
        variance.append(v)
        density.append(d)
        reach.append(kth)
    v, d = np.concatenate(variance), np.concatenate(density)
    ok = np.isfinite(v)
    if not ok.any():
        return NoiseLevel(sigma=0.0, spacing=0.0, neighbours=k), 0.0
    sigma = float(np.sqrt(np.median(v[ok])))
    spacing = float(np.sqrt(np.log(2) / (np.pi * np.median(d[ok]))))
    return NoiseLevel(sigma=sigma, spacing=spacing, neighbours=k), float(
        np.median(np.concatenate(reach)))


def estimate_noise(points: ArrayLike, k: int = 16, *, at: ArrayLike | None = None) -> NoiseEstimate:
    """Estimate the noise normal to the surface at every sample.

    Parameters
    ----------
    points : (N, 3) array_like of float
        Surface samples, N > k.
    k : int
        Neighbours per fit, including the sample itself; at least 10 (the quadric has six
        coefficients). Default: 16.
    at : (M,) array_like of int, optional
        Rows of `points` to estimate at (their neighbours are still taken from all points), for
        a quick estimate on a subset. Default: every sample.

    Returns
    -------
    NoiseEstimate
        With one row per sample estimated at.

    Raises
    ------
    BackendUnavailableError
        If the native module (which fits the quadrics) was not built.

    Notes
    -----
    Where the neighbourhood is not a height field over its principal plane (samples so sparse
    that k neighbours wrap around a thin tube, or a sharp edge), the residual also measures
    that misfit: the estimate is an upper bound on the noise there. Vectorised in chunks of
    65,536 samples (neighbour queries included): O(N) memory beyond the k-d tree.
    """
    pts = as_points(points)
    if int(k) == k and k >= 10 and len(pts) <= k:
        raise InputError(f"estimating noise with k={int(k)} needs more than {int(k)} points; "
                         f"got {len(pts)}")
    rows = None
    if at is not None:
        rows = np.asarray(at)
        if rows.ndim != 1 or not np.issubdtype(rows.dtype, np.integer) or (
                len(rows) and (rows.min() < 0 or rows.max() >= len(pts))):
            raise InputError(f"at must be a 1-D array of row indices into the {len(pts)} points")
    sigma, _, spacing, reach = _local_fits(pts, _check_k(k, len(pts)), rows)
    return NoiseEstimate(sigma=sigma, spacing=spacing, reach=reach)


def denoise_points(points: ArrayLike, iterations: int = 1, k: int = 16) -> np.ndarray:
    """Move every sample onto the quadric fitted to its nearest neighbours, `iterations` times.

    One step is a moving-least-squares projection with a quadric: Gaussian noise of standard
    deviation s leaves about s / 2 after one step and s / 2.4 after two, measured on the
    built-in shapes. It also rounds what the quadric cannot follow: sharp edges, thin parts
    and surfaces sampled so sparsely that k neighbours wrap around them (measured on clean
    shared data: fertility's points moved up to 2.6% of the diagonal, knot.pts changed genus).
    Use it on noisy scans, not on clean or CAD samples.

    Parameters
    ----------
    points : (N, 3) array_like of float
        Surface samples, N > k. Exact duplicates stay duplicates.
    iterations : int
        Projection steps, 0 to `MAX_DENOISE_STEPS`. Default: 1.
    k : int
        Neighbours per fit, including the sample itself; at least 10. Default: 16.

    Returns
    -------
    (N, 3) ndarray of float64
        The moved samples, row for row.

    Raises
    ------
    BackendUnavailableError
        If the native module (which fits the quadrics) was not built.
    """
    pts = as_points(points)
    iterations = check_count(iterations, "iterations", MAX_DENOISE_STEPS)
    unique, inverse = np.unique(pts, axis=0, return_inverse=True)
    k = _check_k(k, len(unique))
    for _ in range(int(iterations)):
        _, offset, _, _ = _local_fits(unique, k)
        unique = unique + offset
    return np.ascontiguousarray(unique[inverse.reshape(-1)])


def _check_k(k: int, n: int) -> int:
    if int(k) != k or k < 10:
        raise InputError(f"k must be an integer >= 10; got {k!r}")
    if n <= k:
        raise InputError(f"fitting {int(k)} neighbours needs more than {int(k)} distinct points; "
                         f"got {n}")
    return int(k)


def _local_fits(
    pts: np.ndarray, k: int, rows: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Fit residual (M,), offset onto the fit (M, 3), nearest and k-th neighbour distance (M,).

    One row per sample, or per one of `rows`. The fit (`crustmesh._native.quadric_fits`) is a
    quadric height field over the principal plane of the k nearest neighbours, scaled to a unit
    reach; the residual is its RMS over k - 6 degrees of freedom, the offset the fit's height
    at the sample along the plane's normal (both 0 where the k-th distance is 0).
    """
    from scipy.spatial import cKDTree

    native = require_native("fitting quadrics to the nearest neighbours")
    tree = cKDTree(pts)
    queries = pts if rows is None else pts[rows]
    m = len(queries)
    # Queries close in space share the tree's nodes in cache: in Morton order the neighbour
    # queries of 1M sphere samples ran 2.5-3 x faster than in input order, with the same answers.
    order = spatial_order(queries)
    sigma, offset, spacing, reach = np.empty(m), np.empty((m, 3)), np.empty(m), np.empty(m)
    for start in range(0, m, _CHUNK):
        rows_here = order[start:start + _CHUNK]
        dist, index = tree.query(queries[rows_here], k=k, workers=-1)
        sigma[rows_here], offset[rows_here] = native.quadric_fits(
            pts, index, np.ascontiguousarray(dist[:, -1]))
        spacing[rows_here], reach[rows_here] = dist[:, 1], dist[:, -1]
    return sigma, offset, spacing, reach
