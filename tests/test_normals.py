"""`crustmesh.normals`: outward and accurate on the built-in shapes, consistent on open scans."""

from __future__ import annotations

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets
from crustmesh._normals import vertex_normals
from crustmesh.errors import InputError

# The targets, asserted against the analytic normals.
MIN_OUTWARD = 0.999
MAX_MEDIAN_DEG = 3.0


def _angles(normals: np.ndarray, truth: np.ndarray) -> np.ndarray:
    return np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", normals, truth), -1, 1)))


@pytest.mark.parametrize("method", ["crust", "cocone"])
@pytest.mark.parametrize("shape", ["sphere", "torus", "knot"])
def test_outward_and_accurate_on_the_built_in_shapes(shape, method):
    sample = getattr(datasets, shape)(20000, rng=3)
    n = crustmesh.normals(sample.points, method)
    assert n.shape == sample.points.shape and n.dtype == np.float64
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, rtol=1e-12)
    angle = _angles(n, sample.normals)
    assert np.mean(angle < 90) >= MIN_OUTWARD
    assert np.median(angle) < MAX_MEDIAN_DEG


def _consistent(n: np.ndarray, truth: np.ndarray) -> None:
    """One sign across the scan (which one is a convention) and accurate directions."""
    angle = _angles(n, truth)
    agree = np.mean(angle < 90)
    assert max(agree, 1 - agree) >= MIN_OUTWARD
    assert np.median(np.minimum(angle, 180 - angle)) < MAX_MEDIAN_DEG


def test_consistent_on_an_open_hemisphere():
    sample = datasets.sphere(30000, rng=4)
    upper = sample.points[:, 2] > 0
    n = crustmesh.normals(sample.points[upper])
    _consistent(n, sample.normals[upper])
    # A cap seen from +x: the outside.
    assert np.mean(np.einsum("ij,ij->i", n, sample.normals[upper]) > 0) >= MIN_OUTWARD


def test_consistent_on_a_height_field():
    rng = np.random.default_rng(6)
    xy = rng.uniform(-1, 1, (15000, 2))
    bump = 0.3 * np.exp(-3 * (xy**2).sum(axis=1))
    z = bump + 0.1 * np.sin(3 * xy[:, 0])
    grad_x = bump * -6 * xy[:, 0] + 0.3 * np.cos(3 * xy[:, 0])
    grad_y = bump * -6 * xy[:, 1]
    truth = np.column_stack([-grad_x, -grad_y, np.ones(len(xy))])
    truth /= np.linalg.norm(truth, axis=1, keepdims=True)
    _consistent(crustmesh.normals(np.column_stack([xy, z])), truth)


@pytest.mark.parametrize("method", ["crust", "cocone"])
def test_a_real_range_scan_faces_its_scanner(shared_data, method):
    # bun000.ply is one Stanford range scan of the bunny, taken from +z: the visible surface
    # faces the scanner. Its crust has several open pieces; the filter orients each by a ray
    # and then turns the open ones to agree with the sheet next to them (before that, one of
    # 382 vertices faced inward: 98.9% here).
    path = shared_data / "bun000.ply"
    if not path.exists():
        pytest.skip(f"{path} not found")
    points = crustmesh.read_points(path).points
    n = crustmesh.normals(points, method)
    assert np.mean(n[:, 2] > 0) >= 0.995
    from scipy.spatial import cKDTree

    _, neighbours = cKDTree(points).query(points, k=10)
    assert np.mean(np.einsum("ij,ikj->ik", n, n[neighbours[:, 1:]]) < 0) < 1e-3


def test_samples_in_no_face_get_their_nearest_vertex_orientation():
    sample = datasets.torus(5000, rng=7)
    points = np.concatenate([sample.points, sample.points[:100]])  # duplicates join no face
    mesh = crustmesh.reconstruct(points)
    assert not np.isin(np.arange(5000, 5100), mesh.faces).any()
    n = crustmesh.normals(points)
    np.testing.assert_array_equal(n[5000:], n[:100])
    assert np.mean(_angles(n, np.concatenate([sample.normals, sample.normals[:100]])) < 90) == 1


def test_accepts_a_point_cloud_object(tmp_path):
    sample = datasets.sphere(3000, rng=8)
    path = tmp_path / "s.ply"
    crustmesh.write_points(path, sample.points)
    n = crustmesh.normals(crustmesh.read_points(path))
    assert (np.einsum("ij,ij->i", n, sample.normals) > 0).all()


def test_vertex_normals_of_a_tetrahedron_are_the_corner_directions():
    corners = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], float)
    faces = [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]]  # outward
    n = vertex_normals(np.concatenate([corners, [[5, 5, 5]]]), faces)
    np.testing.assert_allclose(n[:4], corners / np.sqrt(3), atol=1e-12)
    assert np.isnan(n[4]).all()  # in no face


def test_invalid_input():
    sample = datasets.sphere(500, rng=9)
    with pytest.raises(InputError, match=r"method must be one of 'crust', 'cocone'; got 'power"):
        crustmesh.normals(sample.points, "powercrust")
    with pytest.raises(InputError, match=r"points must have shape \(N, 3\).*got \(500, 2\)"):
        crustmesh.normals(sample.points[:, :2])
    with pytest.raises(crustmesh.DegenerateInputError):
        crustmesh.normals(np.column_stack([sample.points[:, :2], np.zeros(500)]))
