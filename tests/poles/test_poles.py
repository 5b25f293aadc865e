import numpy as np

from crustmesh import datasets
from crustmesh.delaunay import delaunay_tetrahedra
from crustmesh.poles import circumcentres, compute_poles


def angle_deg(u, v):
    cos = (
        np.abs(np.einsum("ij,ij->i", u, v)) / np.linalg.norm(u, axis=1) / np.linalg.norm(v, axis=1)
    )
    return np.degrees(np.arccos(np.clip(cos, 0, 1)))


def test_sphere_pole_vectors_follow_the_hull_rule():
    sample = datasets.sphere(20000, rng=1)
    poles = compute_poles(delaunay_tetrahedra(sample.points))
    assert poles.on_hull.all()  # every sample is on the hull: the hull rule decides n+
    assert (poles.positive_index == -1).all() and np.isinf(poles.radii[:, 0]).all()
    assert angle_deg(poles.vectors, sample.normals).max() < 5.0
    # n+ points outward (hull normals); p- lies inside, near the centre for a sphere.
    assert (np.einsum("ij,ij->i", poles.vectors, sample.normals) > 0).all()
    assert np.median(np.linalg.norm(poles.negative, axis=1)) < 0.1


def test_torus_pole_vectors_within_ten_degrees():
    sample = datasets.torus(20000, rng=2)
    poles = compute_poles(delaunay_tetrahedra(sample.points))
    assert 0 < poles.on_hull.sum() < len(sample.points)  # hull and interior samples alike
    ang = angle_deg(poles.vectors, sample.normals)
    assert ang.max() < 10.0
    inner = ~poles.on_hull
    # Interior samples' poles: both finite, on opposite sides, both radii at most the lfs-scale.
    assert (poles.positive_index[inner] >= 0).all() and (poles.negative_index[inner] >= 0).all()
    side = np.einsum("ij,ij->i", poles.negative[inner] - sample.points[inner], poles.vectors[inner])
    assert (side < 0).all()
    assert (poles.radii[inner, 0] >= poles.radii[inner, 1]).all()


def test_poles_are_voronoi_vertices_of_their_cell():
    pts = np.random.default_rng(4).normal(size=(400, 3))
    pts /= np.linalg.norm(pts, axis=1, keepdims=True)
    pts *= 1 + 0.01 * np.random.default_rng(5).random((400, 1))
    tri = delaunay_tetrahedra(pts)
    poles = compute_poles(tri)
    # Brute force: p+ is the farthest circumcentre among the sample's tetrahedra.
    centres = circumcentres(pts, tri.tetrahedra)
    for s in np.flatnonzero(~poles.on_hull)[:50]:
        tets = np.flatnonzero((tri.tetrahedra == s).any(axis=1))
        dist = np.linalg.norm(centres[tets] - pts[s], axis=1)
        assert np.isclose(dist.max(), poles.radii[s, 0])
        v = poles.vectors[s]
        below = np.einsum("ij,j->i", centres[tets] - pts[s], v) < 0
        assert np.isclose(dist[below].max(), poles.radii[s, 1])


def test_flat_tetrahedra_have_no_circumcentre():
    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 1.0]])
    centres = circumcentres(pts, np.array([[0, 1, 2, 3], [0, 1, 2, 4]]))
    assert np.isnan(centres[0]).all()
    assert np.allclose(centres[1], [0.5, 0.5, 0.5])


def test_duplicates_get_no_poles():
    pts = datasets.sphere(500, rng=0).points
    tri = delaunay_tetrahedra(np.concatenate([pts, pts[:3]]))
    poles = compute_poles(tri)
    assert np.isnan(poles.vectors[500:]).all()
    assert np.isfinite(poles.vectors[:500]).all()


def _by_row(poles, k):
    """(N, 4): pole position and polar radius of side k (0: p+, 1: p-) per sample."""
    position = poles.positive if k == 0 else poles.negative
    return np.column_stack([position, poles.radii[:, k]])


def test_native_poles_match_the_numpy_oracle(native):
    # Random samples of a noisy torus are in general position, so CGAL and Qhull give the same
    # triangulation; the native kernel and the NumPy one must then agree on every pole. 25,000
    # samples give about 160,000 cells: enough for the native passes to split them into lanes
    # when two or more cores are free.
    sample = datasets.torus(25000, noise=0.002, rng=8)
    native_tri = delaunay_tetrahedra(sample.points, backend="cgal")
    numpy_tri = delaunay_tetrahedra(sample.points, backend="scipy")
    fast, oracle = compute_poles(native_tri), compute_poles(numpy_tri)
    assert fast.voronoi_vertices is None and oracle.voronoi_vertices is not None
    np.testing.assert_array_equal(fast.on_hull, oracle.on_hull)
    for k in (0, 1):
        np.testing.assert_allclose(_by_row(fast, k), _by_row(oracle, k), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(fast.vectors, oracle.vectors, rtol=1e-9, atol=1e-12)
    # The ids name the same tetrahedra (each backend in its own numbering).
    assert (fast.negative_index >= 0).sum() > 20000
    fast_rows = np.sort(native_tri.tetrahedra[fast.negative_index], axis=1)
    oracle_rows = np.sort(numpy_tri.tetrahedra[oracle.negative_index], axis=1)
    assert (fast_rows == oracle_rows).all()


def test_native_lfs_bounds_match_the_numpy_oracle(native):
    from crustmesh.poles import flag_bad_poles

    sample = datasets.torus(25000, noise=0.004, rng=11)  # in lanes, as above
    native_tri = delaunay_tetrahedra(sample.points, backend="cgal")
    numpy_tri = delaunay_tetrahedra(sample.points, backend="scipy")
    for r in (0.5, 0.6, 0.7):
        fast = flag_bad_poles(native_tri, compute_poles(native_tri), r)
        oracle = flag_bad_poles(numpy_tri, compute_poles(numpy_tri), r)
        np.testing.assert_allclose(fast.lfs_bound, oracle.lfs_bound, rtol=1e-9, atol=1e-12)
        np.testing.assert_array_equal(fast.bad, oracle.bad)
        assert 0 < fast.n_bad < len(sample.points)


def test_native_triangulation_is_released_after_use(native):
    tri = delaunay_tetrahedra(datasets.sphere(500, rng=1).points)
    n = tri.n_tetrahedra
    tets = tri.tetrahedra  # made while the native triangulation lives, kept afterwards
    tri.release()
    assert tri.native.released and len(tets) == n == tri.n_tetrahedra
