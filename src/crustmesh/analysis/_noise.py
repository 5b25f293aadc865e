"""Noise of a point sample, from local quadric fits to each sample's nearest neighbours.

The fit's residual estimates the noise; moving the sample onto its fit removes it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_points
from ..errors import InputError

_CHUNK = 1 << 16  # samples per chunk: bounds the (chunk, k, 6) temporaries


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
    """

    sigma: np.ndarray
    spacing: np.ndarray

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
    sigma, _, spacing = _local_fits(pts, _check_k(k, len(pts)), rows)
    return NoiseEstimate(sigma=sigma, spacing=spacing)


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
        Projection steps, >= 0. Default: 1.
    k : int
        Neighbours per fit, including the sample itself; at least 10. Default: 16.

    Returns
    -------
    (N, 3) ndarray of float64
        The moved samples, row for row.
    """
    pts = as_points(points)
    if int(iterations) != iterations or iterations < 0:
        raise InputError(f"iterations must be an integer >= 0; got {iterations!r}")
    unique, inverse = np.unique(pts, axis=0, return_inverse=True)
    k = _check_k(k, len(unique))
    for _ in range(int(iterations)):
        _, offset, _ = _local_fits(unique, k)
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
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fit residual (M,), offset onto the fit (M, 3), nearest-neighbour distance (M,).

    One row per sample, or per one of `rows`.
    """
    from scipy.spatial import cKDTree

    tree = cKDTree(pts)
    queries = pts if rows is None else pts[rows]
    m = len(queries)
    sigma, offset, spacing = np.empty(m), np.empty((m, 3)), np.empty(m)
    for start in range(0, m, _CHUNK):
        stop = min(start + _CHUNK, m)
        dist, index = tree.query(queries[start:stop], k=k, workers=-1)
        sigma[start:stop], offset[start:stop] = _quadric_fits(pts, index, dist[:, -1])
        spacing[start:stop] = dist[:, 1]
    return sigma, offset, spacing


def _quadric_fits(
    pts: np.ndarray, index: np.ndarray, reach: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """RMS residual and the sample's offset onto its fit, for one chunk.

    `index` rows start with the sample itself; `reach` is each k-th neighbour distance.
    """
    k = index.shape[1]
    scale = np.where(reach > 0, reach, 1.0)
    local = (pts[index] - pts[index[:, :1]]) / scale[:, None, None]  # unit-sized neighbourhoods
    centred = local - local.mean(axis=1, keepdims=True)
    _, frame = np.linalg.eigh(np.matmul(centred.transpose(0, 2, 1), centred))
    uvw = np.matmul(local, frame)  # column 0: along the smallest axis
    h, x, y = uvw[..., 0], uvw[..., 1], uvw[..., 2]
    design = np.empty(x.shape + (6,))
    np.multiply(x, x, out=design[..., 0])
    np.multiply(x, y, out=design[..., 1])
    np.multiply(y, y, out=design[..., 2])
    design[..., 3], design[..., 4], design[..., 5] = x, y, 1.0
    design_t = design.transpose(0, 2, 1)
    normal = np.matmul(design_t, design) + 1e-9 * np.eye(6)
    coef = np.linalg.solve(normal, np.matmul(design_t, h[..., None]))
    residual = h - np.matmul(design, coef)[..., 0]
    rms = np.sqrt(np.einsum("nk,nk->n", residual, residual) / (k - 6))
    # The sample sits at the origin of its frame: the fit's height there is its constant term.
    offset = (coef[:, 5, 0] * scale)[:, None] * frame[:, :, 0]
    ok = reach > 0
    return np.where(ok, rms * scale, 0.0), np.where(ok[:, None], offset, 0.0)
