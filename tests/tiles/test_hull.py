"""The cloud's hull from its tiles' hulls, against Qhull on the whole cloud and the Delaunay."""

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from crustmesh import datasets
from crustmesh.delaunay import delaunay_tetrahedra
from crustmesh.errors import DegenerateInputError
from crustmesh.tiles import split_points
from crustmesh.tiles._hull import HULL_FILES, cloud_hull, core_hull_candidates, hull_pole_vectors


def _tiled_hull(points, n_tiles, folder):
    """The hull as the tiles compute it: (rows of its vertices, their vectors), rows ascending."""
    layout = split_points(points, n_tiles)
    path = folder / "points.npy"
    np.save(path, points[layout.order])
    cores = zip(layout.offsets[:-1].tolist(), layout.offsets[1:].tolist(), strict=True)
    count = cloud_hull(str(path), str(folder),
                       *(core_hull_candidates(str(path), a, b) for a, b in cores))
    positions, vectors = (np.load(folder / name) for name in HULL_FILES)
    assert len(positions) == count and (np.diff(positions) > 0).all()
    rows = layout.order[positions]
    order = np.argsort(rows)
    return rows[order], vectors[order]


def _whole_hull(points):
    """Qhull on the whole cloud, as the driver computed it before: rows and vectors."""
    hull = ConvexHull(points)
    rows = np.sort(hull.vertices)
    facets = np.sort(hull.simplices, axis=1)
    vectors = hull_pole_vectors(points[rows].mean(axis=0), rows, points[facets], facets)
    return rows, vectors


def _clouds():
    rng = np.random.default_rng(7)
    ball = rng.normal(size=(20_000, 3))
    ball /= np.linalg.norm(ball, axis=1, keepdims=True)
    ball *= rng.random((len(ball), 1)) ** (1 / 3)
    sphere = rng.normal(size=(5_000, 3))
    sphere /= np.linalg.norm(sphere, axis=1, keepdims=True)  # every point on the hull
    grid = np.stack(np.meshgrid(*[np.arange(8.0)] * 3, indexing="ij"), -1).reshape(-1, 3)
    slab = np.concatenate([  # flat cores: a plane of points, and a few points above one end
        np.stack(np.meshgrid(np.arange(40.0), np.arange(10.0), [0.0], indexing="ij"),
                 -1).reshape(-1, 3),
        [[0.5, 0.5, 1.0], [1.5, 2.5, 2.0], [2.5, 1.5, 0.5], [0.2, 8.0, 1.0]]])
    copies = ball[rng.choice(len(ball), 2_000)]
    dup = np.concatenate([ball, copies])[rng.permutation(len(ball) + len(copies))]
    return {
        "ball": (ball, True),
        "sphere": (sphere, True),
        "torus": (datasets.torus(30_000, rng=2).points, True),
        "knot": (datasets.knot(30_000, rng=2).points, True),
        "duplicates": (dup, True),
        "grid": (grid, False),  # coplanar and collinear points on every face
        "slab": (slab, False),
    }


@pytest.mark.parametrize("name", list(_clouds()))
@pytest.mark.parametrize("n_tiles", [1, 5, 16])
def test_tiles_give_the_whole_clouds_hull(name, n_tiles, tmp_path):
    points, generic = _clouds()[name]
    rows, vectors = _tiled_hull(points, n_tiles, tmp_path)
    expected_rows, expected_vectors = _whole_hull(points)
    # Of exact copies Qhull keeps one as the vertex, whichever it meets first: compare the
    # copies' first rows (as the Delaunay merges them).
    tri = delaunay_tetrahedra(points)
    first = tri.vertex_map
    assert np.array_equal(np.unique(first[rows]), np.unique(first[expected_rows]))
    assert np.allclose(np.linalg.norm(vectors, axis=1), 1.0)
    if generic:  # one triangulation of the hull: the same pole vectors
        mine, theirs = np.argsort(first[rows]), np.argsort(first[expected_rows])
        assert np.allclose(vectors[mine], expected_vectors[theirs], atol=1e-12)
        # And the hull samples of the Delaunay triangulation (the whole run).
        assert np.array_equal(np.unique(first[rows]), np.flatnonzero(tri.on_hull))
    else:  # flat hull faces: triangulated differently, still outward at every vertex
        outward = np.einsum("ij,ij->i", vectors, points[rows] - points.mean(axis=0))
        assert (outward > 0).all()


def test_a_flat_cloud_has_no_hull(tmp_path):
    plane = np.random.default_rng(0).random((500, 3)) * [1.0, 1.0, 0.0]
    with pytest.raises(DegenerateInputError, match="no 3D convex hull"):
        _tiled_hull(plane, 4, tmp_path)
