"""Voronoi vertices: the circumcentres of Delaunay tetrahedra."""

from __future__ import annotations

import numpy as np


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
    """
    a = points[tetrahedra[:, 0]]
    u = points[tetrahedra[:, 1]] - a
    v = points[tetrahedra[:, 2]] - a
    w = points[tetrahedra[:, 3]] - a
    vw, wu, uv = np.cross(v, w), np.cross(w, u), np.cross(u, v)
    det = np.einsum("ij,ij->i", u, vw)
    numerator = (
        np.einsum("ij,ij->i", u, u)[:, None] * vw
        + np.einsum("ij,ij->i", v, v)[:, None] * wu
        + np.einsum("ij,ij->i", w, w)[:, None] * uv
    )
    flat = det == 0
    with np.errstate(divide="ignore", invalid="ignore"):
        centres = a + numerator / (2.0 * det[:, None])
    centres[flat] = np.nan
    return centres
