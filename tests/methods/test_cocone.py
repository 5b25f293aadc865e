"""method="cocone": one Delaunay triangulation, the cocone's candidates, the umbrella filter."""

from __future__ import annotations

import numpy as np
import pytest
from filtering._checks import assert_output_rules, hausdorff_to_mesh, signed_volume

import crustmesh
from crustmesh import datasets
from crustmesh.delaunay import delaunay_tetrahedra
from crustmesh.methods._cocone import cocone_triangles
from crustmesh.poles import circumcentres, compute_poles
from crustmesh.quality import point_mesh_distance, sample_surface

SHAPES = {"sphere": (datasets.sphere, 0), "torus": (datasets.torus, 1), "knot": (datasets.knot, 1)}


@pytest.fixture(scope="module", params=sorted(SHAPES))
def shape_mesh(request, native):
    make, genus = SHAPES[request.param]
    sample = make(20000, rng=7)
    return request.param, genus, sample, crustmesh.reconstruct(sample.points, "cocone")


def test_shapes_watertight_true_genus_outward(shape_mesh):
    name, genus, sample, mesh = shape_mesh
    topo = assert_output_rules(mesh.vertices, mesh.faces)
    d = mesh.diagnostics
    assert d.method == "cocone" and d.is_watertight and topo.is_watertight, name
    assert topo.genus == genus and topo.n_components == 1
    assert topo.n_vertices_used == len(sample.points)  # every sample is a vertex
    assert signed_volume(mesh.vertices, mesh.faces) > 0
    # One triangulation: no poles are inserted anywhere, so no pole counts are reported.
    assert d.n_poles is None and d.n_bad_poles is None
    # A closed surface of genus g on V vertices has 2V + 4g - 4 faces; the cocone adds few more.
    assert 2 * len(sample.points) + 4 * genus - 4 <= d.n_candidates < 2.2 * len(sample.points)


def test_shapes_within_one_percent(shape_mesh):
    name, _, sample, mesh = shape_mesh
    diag = sample.shape.bbox_diagonal()
    ours, _ = sample_surface(mesh.vertices, mesh.faces, 20000, rng=1)
    dense = sample.shape.sample(20000, rng=11).points
    assert sample.shape.distance(ours).max() <= 0.01 * diag, name
    assert point_mesh_distance(dense, mesh.vertices, mesh.faces)[0].max() <= 0.01 * diag, name


def test_native_candidates_match_the_numpy_oracle(native):
    # Noisy samples are in general position: CGAL and Qhull triangulate them alike, and the
    # native facet pass must pick exactly the triangles the vectorised NumPy test picks.
    points = datasets.knot(5000, noise=0.001, rng=3).points
    fast_tri = delaunay_tetrahedra(points, backend="cgal")
    slow_tri = delaunay_tetrahedra(points, backend="scipy")
    fast = cocone_triangles(fast_tri, compute_poles(fast_tri))
    slow = cocone_triangles(slow_tri, compute_poles(slow_tri))
    assert len(fast) > 2 * len(points)
    np.testing.assert_array_equal(fast, slow)


def _segment_meets_cocone(start, end, sample, vector, sin_theta):
    """Whether some x on [start, end] has |cos(x - sample, vector)| <= sin_theta: the minimum
    over t in [0, 1] of the quadratic f(t) = ((o + t d).v)^2 - sin^2 |o + t d|^2 is <= 0."""
    o, d = start - sample, end - start
    a = (d @ vector) ** 2 - sin_theta**2 * (d @ d)
    b = 2 * ((o @ vector) * (d @ vector) - sin_theta**2 * (o @ d))
    c = (o @ vector) ** 2 - sin_theta**2 * (o @ o)
    values = [c, a + b + c]
    if a > 0 and 0 < -b / (2 * a) < 1:
        values.append(c - b * b / (4 * a))
    return min(values) <= 0


def test_candidates_meet_the_three_cocones():
    # Independent check of the cone-side rule: the exact minimum of a quadratic along each
    # inner facet's dual Voronoi edge decides whether it meets a vertex's cocone.
    points = datasets.torus(800, rng=4).points
    tri = delaunay_tetrahedra(points, backend="scipy")
    poles = compute_poles(tri)
    chosen = set(map(tuple, cocone_triangles(tri, poles)))
    centres = circumcentres(points, tri.tetrahedra)
    sin_theta = np.sin(np.radians(22.5))
    checked = {True: 0, False: 0}
    for t in range(len(tri.tetrahedra)):
        for k in range(4):
            u = tri.neighbours[t, k]
            if u < t:  # each inner facet once; hull facets (u = -1) are rays, tested elsewhere
                continue
            face = tuple(int(v) for v in sorted(np.delete(tri.tetrahedra[t], k)))
            meets = all(
                _segment_meets_cocone(centres[t], centres[u], points[s], poles.vectors[s],
                                      sin_theta)
                for s in face
            )
            assert meets == (face in chosen), face
            checked[meets] += 1
    assert checked[True] > 1000 and checked[False] > 1000


@pytest.mark.parametrize(("name", "genus"), [("spot.obj", 0), ("fertility.off", 4),
                                             pytest.param("armadillo.obj", 0,
                                                          marks=pytest.mark.slow)])
def test_real_meshes_watertight_and_close(shared_file, native, name, genus):
    truth = crustmesh.read_mesh(shared_file(name))
    mesh = crustmesh.reconstruct(truth.vertices, "cocone")
    topo = assert_output_rules(mesh.vertices, mesh.faces)
    assert topo.is_watertight and topo.genus == genus and topo.n_components == 1
    assert signed_volume(mesh.vertices, mesh.faces) > 0
    diag = float(np.linalg.norm(np.ptp(truth.vertices, axis=0)))
    forward, backward = hausdorff_to_mesh(mesh.vertices, mesh.faces, truth.vertices, truth.faces)
    # Measured (spot, fertility, armadillo): 0.12-0.39% of the diagonal, like the crust.
    assert forward <= 0.005 * diag and backward <= 0.005 * diag, (forward / diag, backward / diag)


@pytest.mark.parametrize(("name", "genus"), [
    ("knot.mat", 1),
    pytest.param("knot.pts", 1, marks=pytest.mark.xfail(strict=True, raises=AssertionError,
        reason="measured: one 19-edge hole left open on this sparse sample (1,281 points), "
        "genus 0: the cocone's mesh cuts the tube, the minimum-area patch would cross the "
        "mesh, so it is refused, and no Delaunay patch passes its checks; the crust closes it")),
])
def test_point_sets_watertight(shared_file, native, name, genus):
    points = crustmesh.read_points(shared_file(name)).points
    mesh = crustmesh.reconstruct(points, "cocone")
    topo = assert_output_rules(mesh.vertices, mesh.faces)
    assert topo.is_watertight and topo.genus == genus and topo.n_components == 1


@pytest.mark.parametrize("make", [datasets.sphere, datasets.torus, datasets.knot])
def test_output_rules_on_noisy_samples(native, make):
    points = make(5000, noise=0.005, rng=5).points
    mesh = crustmesh.reconstruct(points, "cocone")
    assert_output_rules(mesh.vertices, mesh.faces)
    assert len(mesh.faces) > len(points)


def test_the_native_cocone_refuses_a_released_triangulation(native):
    """After `release()` the Voronoi vertices are gone: a clear error, not a read of freed
    memory."""
    tri = delaunay_tetrahedra(datasets.sphere(500, rng=0).points, backend="cgal")
    poles = compute_poles(tri, second=False)
    tri.release()
    with pytest.raises(RuntimeError, match="before release"):
        cocone_triangles(tri, poles)
