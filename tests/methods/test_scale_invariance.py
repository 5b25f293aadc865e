"""`reconstruct` gives the same mesh, up to the similarity, at any scale and position."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets
from crustmesh.errors import CrustmeshError, DegenerateInputError
from crustmesh.quality import mesh_topology

N = 20000


@pytest.fixture(scope="module", params=["sphere", "torus"])
def unit(request, native):
    sample = getattr(datasets, request.param)(N, rng=7)
    return sample, crustmesh.reconstruct(sample.points, "crust")  # the crust's pole data too


def _face_set(faces):
    return {tuple(f) for f in np.sort(faces, axis=1).tolist()}


@pytest.mark.parametrize("exponent", [-400, 400])
def test_power_of_two_scaling_gives_the_same_faces_and_scaled_data(unit, exponent):
    sample, reference = unit
    scale = 2.0**exponent
    mesh = crustmesh.reconstruct(sample.points * scale, "crust")
    # Exact: the working coordinates are bit-identical, so is every decision.
    assert np.array_equal(mesh.faces, reference.faces)
    assert np.array_equal(mesh.vertices, sample.points * scale)
    for key in ("polar_radius", "lfs_bound", "pole_positive", "pole_negative"):
        assert np.array_equal(mesh.vertex_data[key], reference.vertex_data[key] * scale,
                              equal_nan=True), key
    for key in ("pole_vector", "bad_pole", "on_hull", "no_umbrella"):
        assert np.array_equal(mesh.vertex_data[key], reference.vertex_data[key],
                              equal_nan=True), key


@pytest.mark.parametrize("scale", [1e-150, 1e150])
def test_decimal_scaling_far_from_one_gives_the_same_mesh(unit, scale):
    sample, reference = unit
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow or underflow RuntimeWarning
        mesh = crustmesh.reconstruct(sample.points * scale, "crust")
    # Scaling by 1e±150 rounds every coordinate once (relative 1.1e-16); random samples are in
    # general position far above that, so no Delaunay decision changes.
    assert _face_set(mesh.faces) == _face_set(reference.faces)
    d, ref = mesh.diagnostics, reference.diagnostics
    assert (d.is_watertight, d.genus) == (ref.is_watertight, ref.genus)
    # The sphere's poles all lie near its centre, circumcentres of almost cospherical
    # tetrahedra: which of them coincide and which are bad moves with the rounding (measured
    # 19679 and 19601 against 19602 distinct poles; the faces do not move).
    assert d.n_poles == pytest.approx(ref.n_poles, rel=0.01)
    assert np.allclose(mesh.vertex_data["polar_radius"], reference.vertex_data["polar_radius"]
                       * scale, rtol=1e-9)


def test_georeferenced_torus_keeps_its_millimetre_detail(native):
    # A 1-unit torus (tube radius 0.35) at a 1e7 offset: float64 spacing at 1e7 is 2**-29 =
    # 1.9e-9, so the input rounds by that much; the sample spacing (about 0.01) is 5e6 x larger.
    sample = datasets.torus(N, rng=3)
    offset = np.array([1e7, -3e6, 2e5])
    shifted = sample.points + offset
    reference = crustmesh.reconstruct(sample.points)
    mesh = crustmesh.reconstruct(shifted)
    d = mesh.diagnostics
    assert d.is_watertight and d.is_manifold and d.genus == 1 and d.n_components == 1
    assert np.array_equal(mesh.vertices, shifted)
    same = _face_set(mesh.faces) & _face_set(reference.faces)
    assert len(same) >= 0.999 * len(reference.faces)
    # The vertices are input rows, so the distance to the true torus is that of the samples.
    local = mesh.vertices - offset
    assert np.abs(sample.shape.signed_distance(local)).max() < 1e-8
    poles = mesh.vertex_data["pole_positive"] - offset
    ref_poles = reference.vertex_data["pole_positive"]
    finite = np.isfinite(ref_poles).all(axis=1)
    # Poles are circumcentres of tetrahedra about 0.01 across: their conditioning turns the
    # 1.9e-9 input rounding into at most ~1e-5 here (measured 2e-7 median).
    assert np.median(np.linalg.norm(poles[finite] - ref_poles[finite], axis=1)) < 1e-5


@pytest.mark.parametrize("magnitude", [1e300, 1e-300])
def test_random_points_at_the_float_limits_give_a_clear_answer(native, magnitude):
    rng = np.random.default_rng(5)
    points = rng.random((2000, 3)) * magnitude
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            mesh = crustmesh.reconstruct(points)
        except CrustmeshError as exc:  # a clear, purposeful error is an acceptable answer
            assert str(exc)
            return
    topo = mesh_topology(mesh.faces, mesh.n_vertices)
    assert mesh.n_faces > 0 and topo.is_manifold
    unit = crustmesh.reconstruct(points / magnitude)
    assert mesh.diagnostics.n_faces == pytest.approx(unit.diagnostics.n_faces, rel=0.01)


def test_an_empty_result_is_an_error_not_a_silent_success(native):
    # Two parallel sheets 1e-3 apart enclose no volume the power crust resolves (as in
    # test_power_crust.py::test_an_empty_power_crust_says_why); the crust closes them as a slab.
    rng = np.random.default_rng(0)
    flat = np.r_[np.c_[rng.random((300, 2)), np.zeros(300)],
                 np.c_[rng.random((300, 2)), np.full(300, 1e-3)]]
    with pytest.raises(DegenerateInputError, match="powercrust produced no faces .*no pole was "
                                                   "labelled inner"):
        crustmesh.reconstruct(flat, "powercrust")


def _wedge_prism():
    """The closed prism over the right triangle with a 30 degree angle at the origin, height 1:
    (vertices (6, 3), outward faces (8, 3)); its sides x = 1, z = 0 and z = 1 are exact planes."""
    m, base = 3, np.array([(0.0, 0.0), (1.0, 0.0), (1.0, np.tan(np.radians(30.0)))])
    vertices = np.r_[np.c_[base, np.zeros(m)], np.c_[base, np.ones(m)]]
    faces = [(0, 2, 1), (3, 4, 5)]
    for a in range(m):
        b = (a + 1) % m
        faces += [(a, b, b + m), (a, b + m, a + m)]
    return vertices, np.array(faces)


def test_exactly_planar_sides_give_no_crossing_faces_in_input_coordinates(native):
    # Measured before the translation into working coordinates was made exact: 25 crossing face
    # pairs on these samples, none in working coordinates. Rounding x - 0.50001393 took the
    # samples on the side x = 1 off their plane, so faces that fold over each other there (a
    # dihedral angle of about 0) passed the exact crossing checks, and crossed once mapped back.
    from crustmesh.quality import sample_surface, self_intersections

    vertices, faces = _wedge_prism()
    points, _ = sample_surface(vertices, faces, 10000, rng=np.random.default_rng(2))
    mesh = crustmesh.reconstruct(points)
    assert mesh.diagnostics.n_faces > 0
    assert len(self_intersections(mesh.vertices, mesh.faces)) == 0

