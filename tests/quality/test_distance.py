import numpy as np
import pytest
from scipy.spatial import cKDTree

from crustmesh import Mesh
from crustmesh.quality import mesh_distance, point_mesh_distance, sample_surface
from crustmesh.quality._distance import closest_point_on_triangles

from ._meshes import cube, icosphere, torus


class ExactSphere:
    """Exact unsigned distance to a sphere, with a sampler and a signed distance."""

    def __init__(self, radius=1.0):
        self.radius = radius

    def distance(self, points):
        return np.abs(self.signed_distance(points))

    def signed_distance(self, points):
        return np.linalg.norm(points, axis=1) - self.radius

    def bbox_diagonal(self):
        return 2 * np.sqrt(3) * self.radius

    def sample(self, n, rng=None):
        g = np.random.default_rng(rng)
        p = g.normal(size=(n, 3))
        return self.radius * p / np.linalg.norm(p, axis=1, keepdims=True)


class DistanceOnly:
    """A reference with only a distance method (no sampler, no bounds)."""

    def distance(self, points):
        return np.abs(np.linalg.norm(points, axis=1) - 1.0)


def cube_surface_distance(p):
    """Exact distance from points to the surface of the unit cube [0, 1]^3."""
    q = np.abs(p - 0.5) - 0.5
    outside = np.linalg.norm(np.maximum(q, 0), axis=1)
    inside = -np.max(q, axis=1)
    return np.where(np.all(q <= 0, axis=1), inside, outside)


def test_closest_point_against_dense_grid():
    rng = np.random.default_rng(0)
    n = 150
    u, w = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    keep = u + w <= 1
    u, w = u[keep], w[keep]
    for trial in range(40):
        a, b, c = rng.normal(size=(3, 3))
        if trial % 10 == 0:  # collinear and point-like triangles too
            c = a + 0.3 * (b - a)
        if trial % 10 == 1:
            b = c = a
        grid = a + u[:, None] * (b - a) + w[:, None] * (c - a)
        q = rng.normal(size=(20, 3)) * 1.5
        cp = closest_point_on_triangles(q, *(np.repeat(x[None], 20, 0) for x in (a, b, c)))
        d = np.linalg.norm(cp - q, axis=1)
        d_grid = cKDTree(grid).query(q)[0]
        spacing = 2 * max(np.linalg.norm(b - a), np.linalg.norm(c - a), np.linalg.norm(c - b)) / n
        assert np.all(d <= d_grid + 1e-12)
        assert np.all(d_grid - d <= spacing)
        # The answer lies on the triangle.
        assert np.all(cKDTree(grid).query(cp)[0] <= spacing)


def test_point_mesh_distance_cube_analytic():
    v, f = cube()
    rng = np.random.default_rng(1)
    p = np.concatenate([rng.uniform(-1, 2, size=(3000, 3)), rng.uniform(0, 1, size=(1000, 3))])
    d, face, closest = point_mesh_distance(p, v, f)
    np.testing.assert_allclose(d, cube_surface_distance(p), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(closest - p, axis=1), d, atol=1e-12)
    # The closest point lies on the reported face.
    tri = v[f[face]]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    assert np.all(np.abs(np.einsum("ij,ij->i", closest - tri[:, 0], n)) < 1e-12)


def test_point_mesh_distance_matches_brute_force_on_mixed_sizes():
    # One huge triangle among small ones: the size classes must not miss it.
    v, f = torus(20, 8)
    big = np.array([[-5, -5, 2.0], [5, -5, 2.0], [0, 6, 2.5]])
    v = np.concatenate([v, big])
    f = np.concatenate([f, [[len(v) - 3, len(v) - 2, len(v) - 1]]])
    rng = np.random.default_rng(2)
    p = rng.normal(size=(800, 3)) * 2
    d, _, _ = point_mesh_distance(p, v, f)
    corners = v[f]
    pp = np.repeat(p, len(f), 0)
    tiled = [np.tile(corners[:, i], (len(p), 1)) for i in range(3)]
    brute = np.linalg.norm(closest_point_on_triangles(pp, *tiled) - pp, axis=1).reshape(len(p), -1)
    np.testing.assert_allclose(d, brute.min(1), atol=1e-13)


def test_point_at_sphere_centre():
    v, f = icosphere(3)
    d, _, _ = point_mesh_distance(np.zeros((1, 3)), v, f)
    normals = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    h = np.abs(
        np.einsum("ij,ij->i", normals / np.linalg.norm(normals, axis=1, keepdims=True), v[f[:, 0]])
    )
    assert d[0] == pytest.approx(h.min(), abs=1e-12)


def test_sample_surface_area_weighted_and_repeatable():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [3, 0, 0], [3, 3, 0], [0, 3, 1]], float)
    f = np.array([[0, 1, 2], [3, 4, 5]])
    a1 = 0.5
    a2 = 0.5 * np.linalg.norm(np.cross(v[4] - v[3], v[5] - v[3]))
    p, face = sample_surface(v, f, 40000, rng=4)
    assert np.mean(face == 0) == pytest.approx(a1 / (a1 + a2), abs=0.01)
    d, _, _ = point_mesh_distance(p, v, f)
    assert d.max() < 1e-12
    p2, _ = sample_surface(v, f, 40000, rng=4)
    np.testing.assert_array_equal(p, p2)
    # Uniform within a triangle: the mean is the centroid.
    np.testing.assert_allclose(p[face == 0].mean(0), v[:3].mean(0), atol=0.01)
    with pytest.raises(ValueError, match="n must be"):
        sample_surface(v, f, -1)


def _sag(v, f):
    """Exact Hausdorff distance between an inscribed convex mesh and its sphere: R - min h_f."""
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    h = np.einsum("ij,ij->i", n, a)
    k = int(np.argmin(h))
    # The foot of the perpendicular from the centre lies inside that face, so R - h is attained.
    foot = h[k] * n[k]
    m = np.stack([b[k] - a[k], c[k] - a[k]], 1)
    bary = np.linalg.lstsq(m, foot - a[k], rcond=None)[0]
    assert bary.min() >= 0 and bary.sum() <= 1
    return 1.0 - h[k]


@pytest.mark.parametrize("level", [2, 3])
def test_icosphere_against_exact_sphere(level):
    v, f = icosphere(level)
    expected = _sag(v, f)
    r = mesh_distance(v, f, ExactSphere(), n_samples=200_000)
    assert r.reference_kind == "function"
    assert r.hausdorff <= expected + 1e-12
    assert r.hausdorff == pytest.approx(expected, rel=0.02)
    assert r.mesh_to_reference["max"] <= expected + 1e-12
    assert r.reference_to_mesh["max"] <= expected + 1e-12
    assert r.reference_to_mesh["max"] == pytest.approx(expected, rel=0.02)
    assert r.chamfer < expected
    assert r.bbox_diagonal == pytest.approx(2 * np.sqrt(3))
    assert r.hausdorff_rel == pytest.approx(r.hausdorff / (2 * np.sqrt(3)))
    assert r.normal_consistency > 0.99


def test_icosphere_against_datasets_sphere():
    from crustmesh import datasets

    v, f = icosphere(3)
    r = mesh_distance(v, f, datasets.Sphere(1.0), n_samples=100_000)
    assert r.hausdorff == pytest.approx(_sag(v, f), rel=0.03)


def test_point_reference_matches_ckdtree():
    v, f = icosphere(3)
    ref = ExactSphere().sample(50_000, rng=9)
    r = mesh_distance(v, f, ref, n_samples=30_000, rng=0)
    assert r.reference_kind == "points"
    mesh_pts = np.concatenate([v[np.unique(f)], sample_surface(v, f, 30_000, rng=0)[0]])
    d = cKDTree(ref).query(mesh_pts)[0]
    assert r.n_mesh_samples == len(mesh_pts)
    assert r.mesh_to_reference["max"] == pytest.approx(d.max(), rel=1e-12)
    assert r.mesh_to_reference["mean"] == pytest.approx(d.mean(), rel=1e-12)
    # Reverse direction is exact: never more than the distance to dense mesh samples.
    dense = sample_surface(v, f, 400_000, rng=1)[0]
    d_ref = cKDTree(dense).query(ref)[0]
    exact, _, _ = point_mesh_distance(ref, v, f)
    assert np.all(exact <= d_ref + 1e-12)
    assert r.reference_to_mesh["max"] == pytest.approx(exact.max())
    # And close to the exact-function answer (the points lie on the sphere).
    assert r.reference_to_mesh["max"] == pytest.approx(_sag(v, f), rel=0.05)
    assert r.normal_consistency is None


def test_point_cloud_with_normals():
    class Cloud:
        def __init__(self, points, normals):
            self.points, self.normals = points, normals

    v, f = icosphere(3)
    p = ExactSphere().sample(20_000, rng=3)
    r = mesh_distance(v, f, Cloud(p, -p), n_samples=20_000)
    assert r.normal_consistency > 0.99


def test_mesh_reference_against_function():
    v, f = icosphere(2)
    fine = Mesh(*icosphere(5))
    r_mesh = mesh_distance(v, f, fine, n_samples=50_000)
    r_fn = mesh_distance(v, f, ExactSphere(), n_samples=50_000)
    assert r_mesh.reference_kind == "mesh"
    # The fine mesh is within its own sag of the sphere.
    tol = _sag(*icosphere(5))
    assert abs(r_mesh.hausdorff - r_fn.hausdorff) <= tol + 1e-3 * r_fn.hausdorff
    assert r_mesh.normal_consistency > 0.99


def test_cube_against_itself_and_shifted():
    v, f = cube()
    same = mesh_distance(v, f, Mesh(v, f), n_samples=5000)
    assert same.hausdorff < 1e-12 and same.chamfer < 1e-12
    assert same.normal_consistency == pytest.approx(1.0)
    shifted = mesh_distance(v + [0.25, 0, 0], f, Mesh(v, f), n_samples=20000)

    class CubeDistance:
        def distance(self, p):
            return cube_surface_distance(p)

        def bounds(self):
            return np.zeros(3), np.ones(3)

    exact = mesh_distance(v + [0.25, 0, 0], f, CubeDistance(), n_samples=20000)
    # Both compute the exact distance at the same samples.
    assert shifted.mesh_to_reference == pytest.approx(exact.mesh_to_reference)
    assert shifted.mesh_to_reference["max"] == pytest.approx(0.25)
    assert exact.bbox_diagonal == pytest.approx(np.sqrt(3))
    assert exact.reference_to_mesh is None and exact.hausdorff is None


def test_distance_only_reference():
    v, f = icosphere(2)
    r = mesh_distance(v, f, DistanceOnly(), n_samples=1000)
    assert r.reference_to_mesh is None and r.hausdorff is None and r.chamfer is None
    assert r.mesh_to_reference["max"] > 0
    # No size of its own: the mesh's diagonal normalises.
    assert r.bbox_diagonal == pytest.approx(np.linalg.norm(np.ptp(v, axis=0)))
    assert "n/a" in repr(r)


def test_invalid_input():
    v, f = cube()
    with pytest.raises(TypeError, match="reference must be"):
        mesh_distance(v, f, object())
    with pytest.raises(ValueError, match="reference must have shape"):
        mesh_distance(v, f, np.zeros((4, 2)))
    with pytest.raises(ValueError, match="at least one triangle"):
        mesh_distance(v, np.empty((0, 3), int), np.zeros((4, 3)))
    with pytest.raises(ValueError, match="at least one triangle"):
        point_mesh_distance(np.zeros((1, 3)), v, np.empty((0, 3), int))
