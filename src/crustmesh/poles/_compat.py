"""Pole counts under a noise threshold, including the counts the Power Crust program prints."""

from __future__ import annotations

import logging
from dataclasses import dataclass
from fractions import Fraction
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_points, check_choice
from ..delaunay import BACKENDS, delaunay_tetrahedra
from ..errors import DegenerateInputError
from ._bad_poles import (
    check_threshold,
    flag_from_incidences,
    lfs_lower_bound,
    pole_incidences,
)
from ._poles import compute_poles
from ._voronoi import circumcentres

logger = logging.getLogger(__name__)

#: The values of ``compat=``: count as the Power Crust program prints, or None (our poles).
COMPAT = ("powercrust", None)
Compat = Literal["powercrust"] | None

# The Power Crust program multiplies coordinates by this and rounds them to integers.
POWERCRUST_SCALE = 100000.0
# Half-width of its bounding cube, in multiples of the largest bounding-box extent.
POWERCRUST_BOX = 4.0


@dataclass(frozen=True)
class PoleCount:
    """How many poles a point set has under a noise threshold, and how many are bad.

    Attributes
    ----------
    threshold : float
        The noise threshold r.
    n_bad_poles : int
        Bad poles left out. With ``compat="powercrust"``: the program's "bad poles" (second
        poles dropped that no earlier sample had output). Without: the distinct finite poles
        that no sample keeps.
    n_poles : int
        Poles kept. With ``compat="powercrust"``: the program's "num_poles" (distinct Voronoi
        vertices output). Without: distinct finite poles kept.
    n_bad_samples : int
        Samples whose cell failed the test (their second pole is closer than the lfs bound).
    compat : str or None
        "powercrust" or None.
    backend : str
        Delaunay backend used ("cgal" or "scipy").
    n_points : int
        Input points (all rows).
    n_duplicates : int
        Rows that coincide with an earlier row (after the rounding in compat mode); they
        have no poles.
    """

    threshold: float
    n_bad_poles: int
    n_poles: int
    n_bad_samples: int
    compat: str | None
    backend: str
    n_points: int
    n_duplicates: int = 0


def count_poles(
    points: ArrayLike,
    threshold: float = 0.6,
    *,
    compat: Compat = None,
    backend: Literal["auto", "cgal", "scipy"] = "auto",
) -> PoleCount:
    """Count the poles and the bad poles of a point set under a noise threshold.

    Parameters
    ----------
    points : (N, 3) array_like of float
        Samples, N >= 4, every row used (exact duplicates are merged and get no poles).
    threshold : float
        Noise threshold r > 0; ``r >= 1`` turns the bad-pole test off. Default: 0.6.
    compat : {"powercrust"} or None
        "powercrust" reproduces exactly what the Power Crust program prints ("bad poles=",
        "num_poles=") for ``-R threshold``; see Notes. None counts the poles of
        `compute_poles` filtered by `flag_bad_poles` (policy "second"). Default: None.
    backend : {"auto", "cgal", "scipy"}
        Delaunay backend. CGAL is exact; Qhull may emit exactly flat tetrahedra, which have
        no Voronoi vertex (in compat mode this gives the same counts). Default: "auto".

    Returns
    -------
    PoleCount

    Raises
    ------
    ValueError
        If `threshold` is not a finite number > 0, or `compat` or `backend` is unknown.
    DegenerateInputError
        Without compat, if the points cannot be triangulated in 3D; with compat, if they all
        coincide (the bounding sites make anything else triangulable).

    See Also
    --------
    flag_bad_poles : the per-sample test.
    crustmesh.analysis.pole_sweep : these counts over many thresholds, with one triangulation.

    Notes
    -----
    The Power Crust compatible mode follows the program step by step:

    1. Coordinates are multiplied by 1e5 and rounded, ``floor(x * 1e5 + 0.5)``; the
       triangulation is of these integers (exact), the geometry of them divided by 1e5.
    2. Eight sites at the corners of a cube of half-width 4 x the largest bounding-box
       extent, centred at (max - min) / 2 (the program's choice, not the midpoint), bound
       every sample's cell. They get no poles.
    3. A tetrahedron of exactly zero orientation has no Voronoi vertex.
    4. First pole p1: the farthest Voronoi vertex of the cell. Second pole p2: the farthest
       with cos(s->v, s->p1) <= 0. The lfs bound: ``|sv| / r * (sqrt(1 - cos^2) - r)`` over
       the vertices with ``-cos 2r < cos < cos 2r``, only when r < 1.
    5. Samples are visited in input order; each Voronoi vertex is output at most once. A
       sample's p1 is output unless already output; then its p2, unless already output, is
       bad when ``|s p2| <`` the bound (counted, not output), else output.

    Step 5 is vectorised: a pole's fate depends only on the earliest event (sample index,
    first/second) that can output it, found with ``np.minimum.at``.

    References
    ----------
    N. Amenta, S. Choi, R. K. Kolluri, "The power crust", Proc. 6th ACM Symposium on Solid
    Modeling and Applications, 2001, pp. 249-266.

    Examples
    --------
    >>> from crustmesh import datasets
    >>> points = datasets.torus(2000, noise=0.002).points
    >>> count = count_poles(points, 0.6, compat="powercrust")
    >>> count.n_poles > 0, count_poles(points, 1.0, compat="powercrust").n_bad_poles
    (True, 0)
    """
    r = check_threshold(threshold)
    return pole_counter(points, compat=compat, backend=backend).count(r)


def pole_counter(
    points: ArrayLike, *, compat: Compat = None, backend: str = "auto"
) -> PowerCrustCounter | DelaunayCounter:
    """Triangulate once and return an object whose ``count(threshold)`` gives a `PoleCount`.

    Used by `count_poles` and by sweeps over many thresholds.
    """
    check_choice(compat, "compat", COMPAT)
    check_choice(backend, "backend", BACKENDS)
    if compat == "powercrust":
        return PowerCrustCounter(points, backend=backend)
    return DelaunayCounter(points, backend=backend)


class DelaunayCounter:
    """Pole counts of `compute_poles` + `flag_bad_poles` (policy "second") for one point set."""

    compat = None

    def __init__(self, points: ArrayLike, *, backend: str = "auto") -> None:
        pts = as_points(points)
        self.n_points = len(pts)
        self.triangulation = delaunay_tetrahedra(pts, backend=backend)
        self.backend = self.triangulation.backend
        self.poles = compute_poles(self.triangulation)
        self._incidences = pole_incidences(self.triangulation, self.poles)

    def flags(self, threshold: float, policy: str = "second"):
        """`flag_bad_poles` at `threshold` (a `BadPoles`), reusing the triangulation."""
        return flag_from_incidences(self._incidences, self.poles, check_threshold(threshold),
                                    policy)

    def count(self, threshold: float) -> PoleCount:
        """Return the counts at `threshold`."""
        flags = self.flags(threshold)
        return PoleCount(flags.threshold, flags.n_dropped, flags.n_poles, flags.n_bad, None,
                         self.backend, self.n_points, self.triangulation.n_duplicates)


class PowerCrustCounter:
    """The Power Crust program's pole bookkeeping for one point set (see `count_poles`).

    Attributes
    ----------
    sites : (N + 8, 3) ndarray of float64
        The rounded samples then the eight corner sites, divided back by 1e5.
    first, second : (N,) ndarray of int64
        Tetrahedron of each sample's first / second pole, -1 when absent.
    voronoi_vertices : (M, 3) ndarray of float64
        Circumcentres (NaN for the exactly flat tetrahedra).
    """

    compat = "powercrust"

    def __init__(self, points: ArrayLike, *, backend: str = "auto", rounding: bool = True) -> None:
        raw = as_points(points, min_rows=4)
        n = len(raw)
        self.n_points = n
        scaled = raw * POWERCRUST_SCALE
        if rounding:  # False only to show what the rounding changes
            scaled = np.floor(scaled + 0.5)
        if not np.ptp(scaled, axis=0).any():
            raise DegenerateInputError(
                f"points must not all coincide (after rounding to 1e-5); got {n} copies of "
                f"{raw[0].tolist()}"
            )
        corners = powercrust_corners(scaled)
        # Delaunay is scale-invariant, so triangulating the integers gives the program's
        # (exact, integer) triangulation; the geometry uses the values divided back.
        tri = delaunay_tetrahedra(np.vstack([scaled, corners]), backend=backend)
        self.backend = tri.backend
        self.n_duplicates = tri.n_duplicates
        sites = np.vstack([scaled, corners]) / POWERCRUST_SCALE if rounding else \
            np.vstack([raw, corners / POWERCRUST_SCALE])
        self.sites = sites
        tets = tri.tetrahedra
        centres = circumcentres(sites, tets)
        flat = exactly_flat(sites, tets)
        centres[flat] = np.nan
        self.voronoi_vertices = centres
        self.n_tetrahedra = len(tets)
        if flat.any():
            logger.debug("%d exactly flat tetrahedra have no Voronoi vertex", int(flat.sum()))

        sample = tets.ravel()
        tet = np.repeat(np.arange(len(tets), dtype=np.int64), 4)
        keep = (sample < n) & ~flat[tet]
        sample, tet = sample[keep], tet[keep]
        offset = centres[tet] - sites[sample]
        dist2 = np.einsum("ij,ij->i", offset, offset)
        first = _farthest(sample, tet, dist2, np.ones(len(sample), dtype=bool), n)
        has_first = first >= 0
        direction = np.full((n, 3), np.nan)
        direction[has_first] = centres[first[has_first]] - sites[:n][has_first]
        dot = np.einsum("ij,ij->i", offset, direction[sample])
        second = _farthest(sample, tet, dist2, dot <= 0, n)
        dist = np.sqrt(dist2)
        norm = np.linalg.norm(direction, axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            cos = dot / (dist * norm[sample])
        ok = np.isfinite(cos)
        self._incidences = (sample[ok], dist[ok], cos[ok])
        self.first = first
        self.second = second
        self._second_radius = np.full(n, np.nan)
        has_second = second >= 0
        self._second_radius[has_second] = np.linalg.norm(
            centres[second[has_second]] - sites[:n][has_second], axis=1
        )

    def count(self, threshold: float) -> PoleCount:
        """Return the program's "bad poles" and "num_poles" for ``-R threshold``."""
        r = check_threshold(threshold)
        bad = self.bad_samples(r)
        output, counted_bad = self._output(bad)
        return PoleCount(r, int(np.count_nonzero(counted_bad)), int(np.count_nonzero(output)),
                         int(np.count_nonzero(bad)), "powercrust", self.backend, self.n_points,
                         self.n_duplicates)

    def output_pole_indices(self, threshold: float) -> np.ndarray:
        """Return the tetrahedra whose Voronoi vertices the program outputs, in its order.

        Returns
        -------
        (P,) ndarray of int64
            ``P == count(threshold).n_poles``; positions are ``voronoi_vertices[result]``.
        """
        bad = self.bad_samples(threshold)
        earliest = self._earliest(bad)
        output = np.flatnonzero(earliest != np.iinfo(np.int64).max)
        return output[np.argsort(earliest[output], kind="stable")]

    def lfs_bound(self, threshold: float) -> np.ndarray:
        """Return the (N,) lfs lower bound at each sample for ``-R threshold`` (0 if none)."""
        return lfs_lower_bound(*self._incidences, self.n_points, check_threshold(threshold))

    def bad_samples(self, threshold: float) -> np.ndarray:
        """Return (N,) bool: samples whose second pole is closer than the lfs bound."""
        lfs = self.lfs_bound(threshold)
        with np.errstate(invalid="ignore"):
            return (self.second >= 0) & (self._second_radius < lfs)

    def _earliest(self, bad: np.ndarray) -> np.ndarray:
        """(M,) int64: time of the first event that outputs each vertex (int64 max: never).

        Sample i's first-pole event happens at time 2i, its second-pole event at 2i + 1. Any
        first pole and any good second pole output their vertex unless it is already output.
        """
        earliest = np.full(self.n_tetrahedra, np.iinfo(np.int64).max, dtype=np.int64)
        time = 2 * np.arange(self.n_points, dtype=np.int64)
        has_first = self.first >= 0
        np.minimum.at(earliest, self.first[has_first], time[has_first])
        good = (self.second >= 0) & ~bad
        np.minimum.at(earliest, self.second[good], time[good] + 1)
        return earliest

    def _output(self, bad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(M,) bool Voronoi vertices output and (N,) bool second poles counted as bad.

        A bad second pole is counted only if no output event on its vertex came earlier.
        """
        earliest = self._earliest(bad)
        time = 2 * np.arange(self.n_points, dtype=np.int64)
        counted = bad.copy()
        counted[bad] = time[bad] + 1 < earliest[self.second[bad]]
        return earliest != np.iinfo(np.int64).max, counted


def powercrust_corners(scaled: np.ndarray) -> np.ndarray:
    """Return the Power Crust program's eight bounding sites, in the scaled units.

    Parameters
    ----------
    scaled : (N, 3) ndarray of float64
        Rounded, scaled sample coordinates.

    Returns
    -------
    (8, 3) ndarray of float64
        Corners of the cube of half-width 4 x the largest bounding-box extent centred at
        (max - min) / 2 (sic: the program's centre, not the midpoint).
    """
    lo, hi = scaled.min(axis=0), scaled.max(axis=0)
    centre = (hi - lo) / 2.0
    half = POWERCRUST_BOX * float((hi - lo).max())
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    corners = centre + half * signs
    if np.any(corners.min(axis=0) > lo) or np.any(corners.max(axis=0) < hi):
        logger.warning(
            "the Power Crust bounding cube (centred at (max - min) / 2) does not contain the "
            "points' bounding box; some cells stay unbounded, as in the program"
        )
    return corners


def exactly_flat(points: np.ndarray, tetrahedra: np.ndarray) -> np.ndarray:
    """(M,) bool: tetrahedra whose orientation determinant is exactly zero.

    A floating-point determinant with a generous error bound settles almost every
    tetrahedron; the few it cannot are decided in exact rational arithmetic.
    """
    corner = points[tetrahedra]  # (M, 4, 3)
    a = corner[:, 0]
    u, v, w = corner[:, 1] - a, corner[:, 2] - a, corner[:, 3] - a
    det = np.einsum("ij,ij->i", u, np.cross(v, w))
    au, av, aw = np.abs(u), np.abs(v), np.abs(w)
    permanent = np.einsum("ij,ij->i", au, _abs_cross(av, aw))
    unsure = np.abs(det) <= 1e-12 * permanent
    flat = np.zeros(len(tetrahedra), dtype=bool)
    for k in np.flatnonzero(unsure):  # rare: nearly or exactly flat tetrahedra only
        flat[k] = _exact_orientation(corner[k]) == 0
    return flat


def _abs_cross(av: np.ndarray, aw: np.ndarray) -> np.ndarray:
    """|v| x |w| with every product added: the cross product's magnitude bound."""
    return np.stack([av[:, 1] * aw[:, 2] + av[:, 2] * aw[:, 1],
                     av[:, 2] * aw[:, 0] + av[:, 0] * aw[:, 2],
                     av[:, 0] * aw[:, 1] + av[:, 1] * aw[:, 0]], axis=1)


def _exact_orientation(corners: np.ndarray) -> Fraction:
    (a, b, c, d) = [[Fraction(float(x)) for x in row] for row in corners]
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    w = [d[i] - a[i] for i in range(3)]
    return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
            + u[2] * (v[0] * w[1] - v[1] * w[0]))


def _farthest(
    sample: np.ndarray, tet: np.ndarray, dist2: np.ndarray, mask: np.ndarray, n: int
) -> np.ndarray:
    """For each of n samples, the tetrahedron of largest dist2 among the masked incidences."""
    best = np.full(n, -np.inf)
    s, t, d = sample[mask], tet[mask], dist2[mask]
    np.maximum.at(best, s, d)
    winner = d == best[s]
    out = np.full(n, -1, dtype=np.int64)
    out[s[winner]] = t[winner]
    return out
