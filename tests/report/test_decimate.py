import numpy as np
from quality._meshes import icosphere, torus

from crustmesh.quality import mesh_distance
from crustmesh.report._decimate import cluster_vertices, subsample_points


def test_cluster_vertices_reduces_and_stays_close():
    v, f = torus(200, 80)
    cv, cf = cluster_vertices(v, f, 4000)
    assert 0.5 * 4000 < len(cf) <= 4000
    assert cf.max() < len(cv)
    # A display approximation: within a few cells of the original surface.
    r = mesh_distance(cv, cf, v, n_samples=5000)
    assert r.mesh_to_reference["max"] < 0.2


def test_cluster_vertices_keeps_small_meshes():
    v, f = icosphere(1)
    cv, cf = cluster_vertices(v, f, 1000)
    assert cv is v and cf is f


def test_subsample_points_fixed_seed():
    p = np.arange(3000.0).reshape(-1, 3)
    a, b = subsample_points(p, 100), subsample_points(p, 100)
    assert len(a) == 100 and np.array_equal(a, b)
    assert np.all(np.diff(a[:, 0]) > 0)  # order kept
    assert subsample_points(p, 5000) is p
