"""Voronoi vertices: the circumcentres of Delaunay tetrahedra."""

from __future__ import annotations

import numpy as np

_CHUNK = 1 << 20  # tetrahedra per chunk: bounds the temporaries


def circumcentres(points: np.ndarray, tetrahedra: np.ndarray) -> np.ndarray:
    """Circumcentres of tetrahedra, the Voronoi vertices dual to them.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
    tetrahedra : (M, 4) ndarray of int64

    Returns
    -------
    (M, 3) ndarray of float64
        NaN rows for tetrahedra of exactly zero volume, which have no circumcentre.

    Notes
    -----
    Computed relative to the first vertex, which keeps the cancellation error of nearly flat
    (sliver) tetrahedra proportional to their size rather than to the coordinates' magnitude.
    Works through chunks of about a million tetrahedra to bound the temporaries.
    """
    centres = np.empty((len(tetrahedra), 3))
    for start in range(0, len(tetrahedra), _CHUNK):
        chunk = tetrahedra[start : start + _CHUNK]
        centres[start : start + len(chunk)] = _circumcentres(points, chunk)
    return centres


def _circumcentres(points: np.ndarray, tetrahedra: np.ndarray) -> np.ndarray:
    a = points[tetrahedra[:, 0]]
    u = points[tetrahedra[:, 1]] - a
    v = points[tetrahedra[:, 2]] - a
    w = points[tetrahedra[:, 3]] - a
    vw, wu, uv = _cross(v, w), _cross(w, u), _cross(u, v)
    det = np.einsum("ij,ij->i", u, vw)
    numerator = (
        np.einsum("ij,ij->i", u, u)[:, None] * vw
        + np.einsum("ij,ij->i", v, v)[:, None] * wu
        + np.einsum("ij,ij->i", w, w)[:, None] * uv
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        centres = a + numerator / (2.0 * det[:, None])
    centres[det == 0] = np.nan
    return centres


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(K, 3) row-wise cross products of (K, 3) arrays, as `np.cross` computes them.

    The same operations in the same order (the same bits), without its axis handling, which
    costs as much as the products on arrays of this shape.
    """
    out = np.empty_like(a)
    np.subtract(a[:, 1] * b[:, 2], a[:, 2] * b[:, 1], out=out[:, 0])
    np.subtract(a[:, 2] * b[:, 0], a[:, 0] * b[:, 2], out=out[:, 1])
    np.subtract(a[:, 0] * b[:, 1], a[:, 1] * b[:, 0], out=out[:, 2])
    return out


def voronoi_incidences(points: np.ndarray, tetrahedra: np.ndarray, centres: np.ndarray):
    """Yield the (sample, Voronoi vertex) incidences chunk by chunk.

    Parameters
    ----------
    points : (N, 3) ndarray of float64
    tetrahedra : (M, 4) ndarray of int64
    centres : (M, 3) ndarray of float64
        Their circumcentres (NaN rows are skipped).

    Yields
    ------
    sample, tet : (K,) ndarray of int64
        The sample and the tetrahedron (Voronoi vertex) of each incidence.
    offset : (K, 3) ndarray of float64
        Voronoi vertex minus sample.
    dist2 : (K,) ndarray of float64
        Squared length of `offset`.

    Notes
    -----
    Chunks of about a million tetrahedra bound the temporaries whatever M is.
    """
    for start in range(0, len(tetrahedra), _CHUNK):
        stop = min(start + _CHUNK, len(tetrahedra))
        sample = tetrahedra[start:stop].ravel()
        tet = np.repeat(np.arange(start, stop, dtype=np.int64), 4)
        offset = np.repeat(centres[start:stop], 4, axis=0)
        offset -= points[sample]
        dist2 = np.einsum("ij,ij->i", offset, offset)
        ok = np.isfinite(dist2)
        if ok.all():
            yield sample, tet, offset, dist2
        else:
            yield sample[ok], tet[ok], offset[ok], dist2[ok]
