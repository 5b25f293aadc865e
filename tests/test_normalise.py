"""The working frame: centring and power-of-two scaling, and their exact inverses."""

from __future__ import annotations

import numpy as np
import pytest

from crustmesh import Mesh
from crustmesh._normalise import Frame, require_faces
from crustmesh.errors import DegenerateInputError


@pytest.mark.parametrize("scale_exp", [-1000, -400, 0, 400, 1000])
def test_power_of_two_scaling_gives_bit_identical_working_points(scale_exp):
    rng = np.random.default_rng(0)
    points = rng.normal(size=(1000, 3)) + [3.0, -2.0, 0.5]
    scaled = np.ldexp(points, scale_exp)
    assert np.array_equal(Frame.of(scaled).forward(scaled), Frame.of(points).forward(points))


def test_working_points_span_half_to_one():
    rng = np.random.default_rng(1)
    for magnitude in (1e-300, 1e-150, 1.0, 1e150, 1e300):
        points = rng.random((500, 3)) * magnitude
        work = Frame.of(points).forward(points)
        extent = (work.max(axis=0) - work.min(axis=0)).max()
        assert 0.5 <= extent < 1.0
        assert np.abs(work).max() < 2.0


@pytest.mark.parametrize("offset", [0.0, 0.3, -0.7, 1e3, -4.5e5, 1e7, 6.4e9])
def test_the_frame_is_exact(offset):
    # Exact both ways: the working samples are an exact similarity of the input, so exactly
    # coplanar input points (a CAD part's planar side) stay exactly coplanar.
    rng = np.random.default_rng(2)
    points = rng.random((2000, 3)) * np.array([1.0, 3.0, 0.02]) + offset
    points[:500, 0] = offset + 0.125  # a plane x = const
    frame = Frame.of(points)
    work = frame.forward(points)
    assert np.abs(work).max() < 2.0
    np.testing.assert_array_equal(np.ldexp(work, -frame.exponent) + frame.centre, points)
    assert np.unique(work[:500, 0]).size == 1


def test_extremes_of_the_float_range_do_not_overflow():
    points = np.array([[-1.7e308, 0, 0], [1.7e308, 1, 1], [0, 1e308, -1e308], [1, 2, 3]])
    frame = Frame.of(points)
    work = frame.forward(points)
    assert np.isfinite(work).all() and np.abs(work).max() <= 0.5
    back = frame.positions_back(work)
    assert np.allclose(back, points, rtol=1e-15, atol=1e293)


def test_mapping_back_is_exact_for_lengths_and_rounds_once_for_positions():
    rng = np.random.default_rng(2)
    points = rng.random((100, 3)) + [1e7, -3e6, 2e5]
    frame = Frame.of(points)
    work = frame.forward(points)
    lengths = rng.random(50)
    assert np.array_equal(frame.lengths_back(np.ldexp(lengths, frame.exponent)), lengths)
    # One rounding on the way in, one on the way out: within 2 ulps of 1e7 (2**-28 each).
    assert np.abs(frame.positions_back(work) - points).max() <= 2 * 2.0**-28
    assert np.isnan(frame.positions_back(np.full((1, 3), np.nan))).all()


def test_mesh_back_maps_positions_and_lengths_and_keeps_the_rest():
    frame = Frame(centre=np.array([10.0, 0.0, 0.0]), exponent=-3)
    mesh = Mesh(
        np.eye(3), np.array([[0, 1, 2]]),
        vertex_data={
            "pole_positive": np.ones((3, 3)), "polar_radius": np.ones((3, 2)),
            "lfs_bound": np.full(3, 0.5), "pole_vector": np.eye(3), "bad_pole": np.ones(3, bool),
        },
    )
    mesh.medial_axis = Mesh(np.zeros((1, 3)), np.empty((0, 3), int),
                            vertex_data={"radius": np.array([0.25])})
    frame.mesh_back(mesh)
    assert np.array_equal(mesh.vertices, np.eye(3) * 8 + [10, 0, 0])
    assert np.array_equal(mesh.vertex_data["pole_positive"], np.full((3, 3), 8.0) + [10, 0, 0])
    assert np.array_equal(mesh.vertex_data["polar_radius"], np.full((3, 2), 8.0))
    assert np.array_equal(mesh.vertex_data["lfs_bound"], np.full(3, 4.0))
    assert np.array_equal(mesh.vertex_data["pole_vector"], np.eye(3))
    assert np.array_equal(mesh.medial_axis.vertices, [[10.0, 0.0, 0.0]])
    assert np.array_equal(mesh.medial_axis.vertex_data["radius"], [2.0])
    original = np.full((3, 3), 7.0)
    assert frame.mesh_back(Mesh(np.eye(3), np.empty((0, 3), int)), original).vertices is original


def test_require_faces_refuses_an_empty_mesh():
    mesh = Mesh(np.eye(3), np.array([[0, 1, 2]]))
    assert require_faces(mesh) is mesh
    with pytest.raises(DegenerateInputError, match="produced no faces"):
        require_faces(Mesh(np.eye(3), np.empty((0, 3), int)))
