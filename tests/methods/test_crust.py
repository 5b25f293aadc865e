import numpy as np
import pytest
from scipy.spatial import cKDTree

import crustmesh
from crustmesh import DegenerateInputError, datasets


def spacing(points):
    dist, _ = cKDTree(points).query(points, k=2)
    return float(np.median(dist[:, 1]))


def triangle_points(vertices, faces):
    """Centroids and edge midpoints: where a flat triangle strays farthest from a curved surface."""
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    return np.concatenate([(a + b + c) / 3, (a + b) / 2, (b + c) / 2, (c + a) / 2])


@pytest.mark.parametrize("merge_tolerance", [None, 0.0], ids=["merged poles", "every pole"])
@pytest.mark.parametrize("make", [datasets.sphere, datasets.torus, datasets.knot])
def test_raw_crust_uses_the_samples_and_hugs_the_surface(make, merge_tolerance):
    sample = make(20000, rng=11)
    mesh = crustmesh.reconstruct(sample.points, "crust", filter=None,
                                merge_tolerance=merge_tolerance)
    used = np.unique(mesh.faces)
    assert len(used) >= 0.99 * len(sample.points)
    far = sample.shape.distance(triangle_points(mesh.vertices, mesh.faces))
    assert far.max() <= 2 * spacing(sample.points)
    d = mesh.diagnostics
    assert d.n_points == 20000 and d.n_duplicates == 0
    assert d.n_candidates == len(mesh.faces) > 1.9 * 20000
    assert set(d.timings) >= {"delaunay", "poles", "crust"}


def test_backends_give_the_same_crust(native):
    sample = datasets.torus(3000, rng=3)
    a = crustmesh.reconstruct(sample.points, "crust", filter=None, backend="cgal")
    b = crustmesh.reconstruct(sample.points, "crust", filter=None, backend="scipy")
    assert a.diagnostics.backend == "cgal" and b.diagnostics.backend == "scipy"
    # Samples plus poles are far from general position (each pole is equidistant from four
    # samples); Qhull's inexact predicates may resolve a few near-cospherical sets differently.
    fa, fb = set(map(tuple, a.faces)), set(map(tuple, b.faces))
    assert len(fa ^ fb) <= 0.001 * len(fa)


@pytest.mark.parametrize("make", [datasets.torus, datasets.knot])
def test_merging_poles_only_adds_candidate_triangles(native, make):
    # Every empty ball of the full crust stays empty when poles are left out; on a tube the
    # merge leaves out most of the poles, which crowd along the medial curve.
    points = make(8000, rng=5).points
    exact = crustmesh.reconstruct(points, "crust", filter=None, merge_tolerance=0.0)
    merged = crustmesh.reconstruct(points, "crust", filter=None)
    assert exact.diagnostics.n_merged_poles == 0
    assert merged.diagnostics.n_merged_poles > 0.3 * merged.diagnostics.n_poles
    fe, fm = set(map(tuple, exact.faces)), set(map(tuple, merged.faces))
    assert fe <= fm
    assert len(fm - fe) <= 0.01 * len(fe)


def test_duplicates_are_reported_and_never_faces():
    pts = datasets.sphere(2000, rng=0).points
    mesh = crustmesh.reconstruct(np.concatenate([pts, pts[:10], pts[:10]]), "crust", filter=None)
    assert mesh.diagnostics.n_duplicates == 20
    assert mesh.faces.max() < 2000
    assert mesh.n_vertices == 2020


def test_mesh_carries_pole_data():
    sample = datasets.torus(2000, rng=0)
    mesh = crustmesh.reconstruct(sample.points, "crust", filter=None)
    data = mesh.vertex_data
    # Pole vectors are unit normal estimates: within 20 degrees of the torus's true normal at
    # every sample (measured: 99% within 7 degrees).
    cos = np.abs(np.einsum("ij,ij->i", data["pole_vector"], sample.normals))
    assert np.allclose(np.linalg.norm(data["pole_vector"], axis=1), 1.0)
    assert (cos > np.cos(np.radians(20))).all()
    # Polar radii are the distances to the poles; a hull sample's first pole is at infinity.
    assert np.array_equal(~np.isfinite(data["pole_positive"]).all(axis=1), data["on_hull"])
    assert np.array_equal(np.isinf(data["polar_radius"][:, 0]), data["on_hull"])
    for column, key in ((0, "pole_positive"), (1, "pole_negative")):
        finite = np.isfinite(data[key]).all(axis=1)
        assert finite.any()
        distance = np.linalg.norm(data[key][finite] - sample.points[finite], axis=1)
        np.testing.assert_allclose(distance, data["polar_radius"][finite, column], rtol=1e-12)
    text = repr(mesh.diagnostics)
    assert "n_candidates" in text and "timings" in text
    assert mesh.diagnostics.as_dict()["n_points"] == 2000


def test_invalid_input():
    with pytest.raises(ValueError, match="method must be one of"):
        crustmesh.reconstruct(np.eye(4, 3), "alpha")
    with pytest.raises(ValueError, match="merge_tolerance"):
        crustmesh.reconstruct(datasets.sphere(100, rng=0).points, merge_tolerance=1.5)
    with pytest.raises(DegenerateInputError, match="coplanar"):
        crustmesh.reconstruct(np.c_[np.random.default_rng(0).random((50, 2)), np.ones(50)])
    with pytest.raises(DegenerateInputError, match="at least 4 distinct points; got 3"):
        crustmesh.reconstruct(np.eye(3))
    with pytest.raises(ValueError, match=r"shape \(N, 3\).*got \(4,\)"):
        crustmesh.reconstruct(np.ones(4))


def test_the_same_input_gives_the_same_mesh_whatever_ran_before(native):
    # The second triangulation's facet order can change within one process; the crust's rows
    # are put in lexicographic order so that the filter (which breaks ties by position) sees one
    # input. Grid-like samples have many cospherical ties.
    grid = np.stack(np.meshgrid(*[np.linspace(0, 1, 9)] * 3), -1).reshape(-1, 3)
    shell = grid[(grid == 0).any(axis=1) | (grid == 1).any(axis=1)]
    first = crustmesh.reconstruct(shell)
    crustmesh.reconstruct(datasets.knot(3000, rng=1).points)
    again = crustmesh.reconstruct(shell)
    raw = crustmesh.reconstruct(shell, "crust", filter=None).faces
    assert np.array_equal(first.faces, again.faces)
    assert (np.diff(raw[:, 0]) >= 0).all()
