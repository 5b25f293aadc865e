"""Bad poles: samples whose Voronoi cell is not "long and skinny" under a noise threshold."""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Literal

import numpy as np

from .._validation import check_choice, check_range
from ..delaunay import Triangulation
from ._poles import Poles
from ._voronoi import circumcentres, voronoi_incidences

logger = logging.getLogger(__name__)

#: The values of ``bad_pole_policy=``: the poles left out at a bad sample.
POLICIES = ("second", "both")
Policy = Literal["second", "both"]


@dataclass(frozen=True, eq=False)
class BadPoles:
    """Result of the bad-pole test: per-sample flags and the poles kept.

    Attributes
    ----------
    lfs_bound : (N,) ndarray of float64
        Largest lower bound on the local feature size found at each sample, in the units of
        the points; 0 where no Voronoi vertex of the cell gives a positive bound (and
        everywhere when the test is off, ``threshold >= 1``).
    bad : (N,) ndarray of bool
        Samples whose second pole is closer than `lfs_bound`: their cell is not long and
        skinny, so their poles are unreliable.
    threshold : float
        The noise threshold r (an estimate of the sampling constant).
    policy : {"second", "both"}
        Which poles of a bad sample are dropped.
    kept_pole_indices : (P,) ndarray of int64
        Sorted distinct tetrahedra whose circumcentres are finite poles still kept: a pole
        stays when at least one sample keeps it.
    dropped_pole_indices : (D,) ndarray of int64
        Sorted distinct tetrahedra that were finite poles of some sample and are kept by none.
    """

    lfs_bound: np.ndarray
    bad: np.ndarray
    threshold: float
    policy: str
    kept_pole_indices: np.ndarray
    dropped_pole_indices: np.ndarray

    @property
    def n_bad(self) -> int:
        """Number of bad samples."""
        return int(np.count_nonzero(self.bad))

    @property
    def n_poles(self) -> int:
        """Number of distinct finite poles kept."""
        return len(self.kept_pole_indices)

    @property
    def n_dropped(self) -> int:
        """Number of distinct finite poles left out (the bad poles)."""
        return len(self.dropped_pole_indices)

    def __repr__(self) -> str:
        return (
            f"BadPoles(threshold={self.threshold:g}, policy={self.policy!r}, "
            f"n_samples={len(self.bad)}, n_bad={self.n_bad}, n_poles={self.n_poles}, "
            f"n_dropped={self.n_dropped})"
        )


def flag_bad_poles(
    triangulation: Triangulation,
    poles: Poles,
    threshold: float = 0.6,
    *,
    policy: Policy = "second",
) -> BadPoles:
    """Flag the samples whose poles are bad under a noise threshold.

    For every Voronoi vertex v of the cell of a sample s lying near the tangent plane, that
    is with the angle phi between s->v and the pole vector satisfying
    ``|cos phi| < cos(2 r)``, the value ``|sv| (sin phi - r) / r`` is a lower bound on the
    local feature size at s when the sample is an r-sample. If the second pole p- is closer
    to s than the largest such bound, the cell is not long and skinny and the sample is
    *bad*: its second pole (``policy="second"``) or both poles (``policy="both"``) are left
    out of the second triangulation of the crust and the power crust.

    Parameters
    ----------
    triangulation : Triangulation
        Delaunay triangulation of the samples.
    poles : Poles
        Its poles, from `compute_poles`.
    threshold : float
        Noise threshold r > 0, in radians as well as a ratio (it plays both parts in the
        test). Larger values flag fewer samples; ``threshold >= 1`` turns the test off.
        Default: 0.6 (Power Crust's ``-R`` default).
    policy : {"second", "both"}
        Poles dropped at a bad sample. Default: "second".

    Returns
    -------
    BadPoles

    Raises
    ------
    ValueError
        If `threshold` is not a finite number > 0, or `policy` is unknown.

    See Also
    --------
    kept_pole_indices : the kept poles for given flags.
    crustmesh.poles.count_poles : the counts the Power Crust program prints.

    Notes
    -----
    Native (one pass over the cells) for poles from the CGAL backend, else vectorised over the
    4M (sample, tetrahedron) incidences in chunks, like `compute_poles`: O(M) time, O(N) memory
    beyond the triangulation. Samples on the convex hull use their
    pole vector (the average outer hull normal); their p+ at infinity is never a kept pole.
    The bound is non-increasing in r (the band of near-tangent vertices narrows and
    ``(sin phi - r) / r`` falls), so the number of bad samples never grows with the
    threshold. For r > pi/4 the band is empty and nothing is bad.

    References
    ----------
    N. Amenta, S. Choi, R. K. Kolluri, "The power crust", Proc. 6th ACM Symposium on Solid
    Modeling and Applications, 2001, pp. 249-266.

    Examples
    --------
    >>> from crustmesh import datasets
    >>> from crustmesh.delaunay import delaunay_tetrahedra
    >>> from crustmesh.poles import compute_poles
    >>> tri = delaunay_tetrahedra(datasets.torus(2000, noise=0.005).points)
    >>> poles = compute_poles(tri)
    >>> flags = flag_bad_poles(tri, poles, 0.6)
    >>> flags.bad.shape, bool(flags.n_bad > 0)  # noise makes some cells short and wide
    ((2000,), True)
    >>> flag_bad_poles(tri, poles, 1.0).n_bad  # r >= 1 turns the test off
    0
    """
    r = check_threshold(threshold)
    check_choice(policy, "policy", POLICIES)
    if triangulation.native is not None and poles.voronoi_vertices is None:
        _check_sizes(triangulation, poles, triangulation.n_tetrahedra)
        lfs = np.asarray(triangulation.native.lfs_bounds(r)) if r < 1.0 else \
            np.zeros(len(poles.vectors))
        return _flags_from_bound(lfs, poles, r, policy)
    centres = _matching_centres(triangulation, poles)
    pts, n = triangulation.points, len(poles.vectors)
    lfs = np.zeros(n)
    if r < 1.0:
        for sample, _, offset, dist2 in voronoi_incidences(pts, triangulation.tetrahedra, centres):
            chunk = _sample_dist_cos(sample, offset, dist2, poles.vectors)
            np.maximum(lfs, lfs_lower_bound(*chunk, n, r), out=lfs)
    return _flags_from_bound(lfs, poles, r, policy)


def pole_incidences(
    triangulation: Triangulation, poles: Poles
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return the (sample, Voronoi vertex) incidences the bad-pole test reads.

    Returns
    -------
    sample : (K,) ndarray of int64
        Sample of each incidence with a finite Voronoi vertex and pole vector.
    dist : (K,) ndarray of float64
        |sv|.
    cos : (K,) ndarray of float64
        Cosine of the angle between s->v and the pole vector of s.
    """
    centres = _matching_centres(triangulation, poles)
    pts, tets = triangulation.points, triangulation.tetrahedra
    parts = [
        _sample_dist_cos(sample, offset, dist2, poles.vectors)
        for sample, _, offset, dist2 in voronoi_incidences(pts, tets, centres)
    ]
    return tuple(np.concatenate(column) for column in zip(*parts, strict=True))


def _check_sizes(triangulation: Triangulation, poles: Poles, n_tetrahedra: int) -> None:
    highest = max(int(poles.positive_index.max(initial=-1)),
                  int(poles.negative_index.max(initial=-1)))
    if len(poles.vectors) != len(triangulation.points) or highest >= n_tetrahedra:
        raise ValueError(
            f"poles must come from this triangulation ({len(triangulation.points)} points, "
            f"{n_tetrahedra} tetrahedra); got poles for {len(poles.vectors)} points and "
            f"tetrahedron ids up to {highest}"
        )


def _matching_centres(triangulation: Triangulation, poles: Poles) -> np.ndarray:
    """Return the (M, 3) Voronoi vertices of `triangulation`, checked against `poles`."""
    centres = poles.voronoi_vertices
    if centres is None:
        centres = circumcentres(triangulation.points, triangulation.tetrahedra)
    _check_sizes(triangulation, poles, len(centres))
    if len(centres) != triangulation.n_tetrahedra:
        raise ValueError(
            f"poles must come from this triangulation ({triangulation.n_tetrahedra} "
            f"tetrahedra); got poles with {len(centres)} Voronoi vertices"
        )
    return centres


def _sample_dist_cos(sample, offset, dist2, vectors):
    """(sample, |sv|, cos(s->v, pole vector)) of the incidences with a finite cosine."""
    dist = np.sqrt(dist2)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos = np.einsum("ij,ij->i", offset, vectors[sample]) / dist
    ok = np.isfinite(cos)
    return sample[ok], dist[ok], cos[ok]


def flag_from_incidences(
    incidences: tuple[np.ndarray, np.ndarray, np.ndarray], poles: Poles, threshold: float,
    policy: str,
) -> BadPoles:
    """`flag_bad_poles` on incidences from `pole_incidences` (validated arguments)."""
    lfs = lfs_lower_bound(*incidences, len(poles.vectors), threshold)
    return _flags_from_bound(lfs, poles, threshold, policy)


def _flags_from_bound(lfs: np.ndarray, poles: Poles, threshold: float, policy: str) -> BadPoles:
    """BadPoles from the per-sample lfs bound: p- closer than the bound is bad."""
    n = len(poles.vectors)
    with np.errstate(invalid="ignore"):
        bad = (poles.negative_index >= 0) & (poles.radii[:, 1] < lfs)
    kept, dropped = _kept_and_dropped(poles.positive_index, poles.negative_index, bad, policy)
    logger.debug(
        "bad poles at r=%g (%s): %d bad samples of %d, %d poles kept, %d dropped",
        threshold, policy, int(bad.sum()), n, len(kept), len(dropped),
    )
    return BadPoles(lfs, bad, threshold, policy, kept, dropped)


def kept_pole_indices(poles: Poles, bad: np.ndarray, policy: Policy = "second") -> np.ndarray:
    """Distinct tetrahedra whose circumcentres are the finite poles kept under `policy`.

    Parameters
    ----------
    poles : Poles
        The poles, from `compute_poles`.
    bad : (N,) array_like of bool
        Bad samples, from `flag_bad_poles` (``BadPoles.bad``).
    policy : {"second", "both"}
        "second" leaves out p- of each bad sample, "both" leaves out p+ and p-.
        Default: "second".

    Returns
    -------
    (P,) ndarray of int64
        Sorted tetrahedron ids. A pole that one sample drops but another keeps is kept, as in
        the Power Crust program (a Voronoi vertex is output once).

    Raises
    ------
    ValueError
        If `bad` does not have one flag per sample, or `policy` is unknown.
    """
    check_choice(policy, "policy", POLICIES)
    flags = np.asarray(bad, dtype=bool)
    if flags.shape != poles.positive_index.shape:
        raise ValueError(
            f"bad must have shape {poles.positive_index.shape} (one flag per sample); "
            f"got {flags.shape}"
        )
    return _kept_and_dropped(poles.positive_index, poles.negative_index, flags, policy)[0]


def check_threshold(threshold: float, name: str = "threshold") -> float:
    """Return `threshold` as a float if it lies in (0, inf), else raise a ValueError."""
    return check_range(threshold, name, 0.0, None, low_open=True)


def lfs_lower_bound(
    sample: np.ndarray, dist: np.ndarray, cos: np.ndarray, n: int, threshold: float
) -> np.ndarray:
    """Largest local-feature-size lower bound per sample over its Voronoi-vertex incidences.

    Parameters
    ----------
    sample : (K,) ndarray of int64
        Sample of each (sample, Voronoi vertex) incidence.
    dist : (K,) ndarray of float64
        Distance |sv| from the sample to the Voronoi vertex.
    cos : (K,) ndarray of float64
        Cosine of the angle between s->v and the sample's pole vector.
    n : int
        Number of samples.
    threshold : float
        Noise threshold r > 0.

    Returns
    -------
    (N,) ndarray of float64
        ``max(|sv| / r * (sqrt(1 - cos^2) - r))`` over the incidences with
        ``-cos(2r) < cos < cos(2r)`` (strict), floored at 0; all zeros when r >= 1.
    """
    out = np.zeros(n)
    if threshold >= 1.0:
        return out
    limit = np.cos(2.0 * threshold)
    band = (cos > -limit) & (cos < limit)
    c = cos[band]
    bound = dist[band] / threshold * (np.sqrt(1.0 - c * c) - threshold)
    np.maximum.at(out, sample[band], bound)
    return out


def _kept_and_dropped(
    positive: np.ndarray, negative: np.ndarray, bad: np.ndarray, policy: str
) -> tuple[np.ndarray, np.ndarray]:
    keep_negative = ~bad
    keep_positive = ~bad if policy == "both" else np.ones_like(bad)
    # Marks over the tetrahedron ids: sorted and distinct without sorting 2N ids.
    size = int(max(positive.max(initial=-1), negative.max(initial=-1))) + 1
    in_kept, in_any = np.zeros(size, bool), np.zeros(size, bool)
    in_kept[positive[keep_positive & (positive >= 0)]] = True
    in_kept[negative[keep_negative & (negative >= 0)]] = True
    in_any[positive[positive >= 0]] = True
    in_any[negative[negative >= 0]] = True
    kept, dropped = np.flatnonzero(in_kept), np.flatnonzero(in_any & ~in_kept)
    return kept.astype(np.int64), dropped.astype(np.int64)
