"""The raw crust on the real point sets in ../shared/data: it runs and its counts make sense."""

import numpy as np
import pytest

import crustmesh
from crustmesh import read_mesh, read_points

CASES = [  # file, points, duplicates
    ("knot.mat", 10000, 0),
    ("hippo.mat", 23105, 0),
    ("knot.pts", 1281, 0),
    ("bunny.ply", 35947, 0),
]


@pytest.mark.parametrize(("name", "n_points", "n_duplicates"), CASES)
def test_crust_on_real_point_sets(shared_file, name, n_points, n_duplicates):
    points = read_points(shared_file(name)).points
    mesh = crustmesh.reconstruct(points, "crust", filter=None)
    d = mesh.diagnostics
    assert d.n_points == n_points and d.n_duplicates == n_duplicates
    # A closed surface triangulation has about 2 triangles per vertex; the raw crust keeps a
    # few more (it is not yet filtered), never far fewer.
    assert 1.8 * n_points <= d.n_candidates <= 4.0 * n_points
    used = np.unique(mesh.faces)
    assert len(used) >= 0.97 * n_points
    assert d.n_poles <= 2 * n_points


def test_crust_triangles_follow_the_bunny_surface(shared_file):
    from scipy.spatial import cKDTree

    truth = read_mesh(shared_file("bunny.ply"))
    mesh = crustmesh.reconstruct(truth.vertices, "crust", filter=None)
    # Most crust triangles are true triangles of the scanner's mesh (same vertices).
    true_faces = set(map(tuple, np.sort(truth.faces, axis=1)))
    shared = sum(tuple(f) in true_faces for f in mesh.faces)
    assert shared >= 0.75 * len(truth.faces)
    centroids = mesh.vertices[mesh.faces].mean(axis=1)
    dist, _ = cKDTree(truth.vertices).query(centroids)
    diagonal = np.linalg.norm(np.ptp(truth.vertices, axis=0))
    assert np.quantile(dist, 0.99) < 0.01 * diagonal
