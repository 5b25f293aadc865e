"""A certified star is the whole cloud's: checked against SciPy's Qhull on the whole cloud."""

import numpy as np
import pytest
from scipy.spatial import ConvexHull, Delaunay, cKDTree

from crustmesh import datasets
from crustmesh.delaunay import delaunay_tetrahedra
from crustmesh.poles import circumcentres
from crustmesh.tiles import certify_stars, split_points


def _stars(tets, rows):
    """{row: set of sorted row 4-tuples} for the tetrahedra (local indices mapped by rows)."""
    out: dict = {}
    for tet in np.sort(rows[tets], axis=1):
        key = tuple(tet.tolist())
        for v in key:
            out.setdefault(v, set()).add(key)
    return out


@pytest.mark.parametrize("cloud", ["cube", "torus"])
def test_certified_stars_match_the_whole_triangulation(cloud):
    rng = np.random.default_rng(7)
    if cloud == "cube":
        points = rng.random((4000, 3))
    else:
        points = datasets.torus(4000, rng=7).points
    whole = _stars(Delaunay(points).simplices, np.arange(len(points)))
    cloud_hull = np.sort(ConvexHull(points).simplices, axis=1)
    bounds = (points.min(axis=0), points.max(axis=0))
    layout = split_points(points, 8)
    checked = failed = 0
    for t in (0, 5):
        lo = layout.lower[t] - 0.08
        hi = layout.upper[t] + 0.08
        rows = np.flatnonzero(((points >= lo) & (points <= hi)).all(axis=1))
        local = np.ascontiguousarray(points[rows])
        tri = delaunay_tetrahedra(local, backend="cgal")
        tets = tri.tetrahedra
        required = np.ones(len(rows), dtype=bool)
        empty = None
        if cloud == "torus":
            # A closed surface's Voronoi cells reach across it: the box alone certifies nothing,
            # so the balls are checked against every point of the cloud, as the tiles do.
            centres = circumcentres(local, tets)
            radii = np.linalg.norm(centres - local[tets[:, 0]], axis=1)
            nearest, _ = cKDTree(points).query(centres)
            empty = nearest >= radii * (1 - 1e-9) - 1e-12
        cert = certify_stars(local, tets, tri.hull_facets, required, (lo, hi), bounds,
                             cloud_hull, rows, empty=empty)
        stars = _stars(tets, rows)
        for v in np.flatnonzero(~cert.failed):
            assert stars[rows[v]] == whole[rows[v]], f"certified star of row {rows[v]} differs"
            checked += 1
        differing = [v for v in np.flatnonzero(cert.failed) if stars[rows[v]] != whole[rows[v]]]
        failed += len(differing)
        # What fails has reasons: balls reaching out, or hull facets that are not the cloud's.
        assert len(cert.balls) or len(cert.facets) or not cert.failed.any()
    assert checked > 200  # the interiors of the cores certify
    assert failed > 0  # and the test sees stars that are really wrong near the region's faces
