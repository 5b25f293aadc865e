"""`reconstruct`: points in, a mesh and its diagnostics out."""

from __future__ import annotations

import logging
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from .._diagnostics import Diagnostics
from .._mesh import Mesh
from .._stages import StageTimer
from .._validation import as_points, check_choice
from ..delaunay import delaunay_tetrahedra
from ..poles import compute_poles
from ._crust import crust_triangles

logger = logging.getLogger(__name__)

METHODS = ("crust",)
FILTERS = ("none",)


def reconstruct(
    points: ArrayLike,
    method: Literal["crust"] = "crust",
    *,
    filter: Literal["none"] | None = None,
    backend: Literal["auto", "cgal", "scipy"] = "auto",
) -> Mesh:
    """Reconstruct a triangle mesh whose vertices are the input points.

    Parameters
    ----------
    points : (N, 3) array_like of float
        Samples of a surface, in any units; exact duplicates are merged and counted.
    method : {"crust"}
        Reconstruction algorithm. Default: "crust".
    filter : {"none"} or None
        Post-filter of the candidate triangles; None or "none" returns the raw crust.
    backend : {"auto", "cgal", "scipy"}
        Delaunay backend. Default: "auto" (CGAL when built).

    Returns
    -------
    Mesh
        ``vertices`` are the input points (N, 3); ``faces`` (K, 3); ``vertex_data`` holds
        "pole_vector" (N, 3), "polar_radius" (N, 2), "pole_positive" and "pole_negative" (N, 3),
        "on_hull" (N,); ``diagnostics`` the counts and timings per stage.

    Raises
    ------
    DegenerateInputError
        Fewer than 4 distinct points, or all points coplanar or collinear.

    Examples
    --------
    >>> from crustmesh import datasets
    >>> mesh = reconstruct(datasets.sphere(2000).points)
    >>> mesh.n_vertices
    2000
    """
    pts = as_points(points)
    check_choice(method, "method", METHODS)
    check_choice("none" if filter is None else filter, "filter", FILTERS)
    timer = StageTimer()
    with timer.stage("delaunay"):
        tri = delaunay_tetrahedra(pts, backend=backend)
    with timer.stage("poles"):
        poles = compute_poles(tri)
        pole_ids = poles.finite_pole_indices()
    with timer.stage("crust"):
        faces = crust_triangles(tri, pole_ids, poles.voronoi_vertices)

    used = np.zeros(len(pts), dtype=bool)
    used[faces.ravel()] = True
    diagnostics = Diagnostics(
        method=method,
        backend=tri.backend,
        n_points=len(pts),
        n_duplicates=tri.n_duplicates,
        n_tetrahedra=len(tri.tetrahedra),
        n_poles=len(pole_ids),
        n_crust_triangles=len(faces),
        n_faces=len(faces),
        n_vertices_unused=int(len(pts) - tri.n_duplicates - used.sum()),
        timings=dict(timer.timings),
    )
    vertex_data = {
        "pole_vector": poles.vectors,
        "polar_radius": poles.radii,
        "pole_positive": poles.positive,
        "pole_negative": poles.negative,
        "on_hull": poles.on_hull,
    }
    return Mesh(pts, faces, vertex_data=vertex_data, diagnostics=diagnostics)
