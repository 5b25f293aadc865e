"""The native hole filler: minimum-area patches that never cross the mesh."""

import numpy as np
import pytest
from _mesh_checks import assert_no_self_intersections
from scipy.spatial import ConvexHull

from crustmesh import datasets
from crustmesh.quality import mesh_topology, self_intersections


def _sphere_with_hole(n=300):
    """Outward triangles of the hull of `n` sphere samples, without the fan of vertex 0."""
    points = datasets.sphere(n, rng=2).points
    faces = ConvexHull(points).simplices.astype(np.int64)
    a, b, c = (points[faces[:, k]] for k in range(3))
    inward = np.einsum("ij,ij->i", np.cross(b - a, c - a), a) < 0
    faces[inward] = faces[inward][:, ::-1]
    fan = (faces == 0).any(axis=1)
    return points, faces[~fan], int(fan.sum())


def test_the_hole_is_closed_without_crossings(native):
    points, faces, valence = _sphere_with_hole()
    patch, n_loops, n_filled = native.fill_holes(points, faces, 60)
    assert (n_loops, n_filled) == (1, 1)
    assert len(patch) == valence - 2  # a triangulated polygon of `valence` corners
    closed = np.concatenate([faces, patch])
    assert mesh_topology(closed, len(points)).is_watertight
    assert_no_self_intersections(points, closed)


def test_a_patch_through_another_sheet_is_refused(native):
    """A small closed tetrahedron straddles the hole's polygon at its centre: every
    triangulation of the loop would cut through it, so the loop stays open."""
    points, faces, valence = _sphere_with_hole()
    topo = mesh_topology(faces, len(points))
    (loop,) = topo.boundary_loops
    centre = points[loop].mean(axis=0)
    normal = centre / np.linalg.norm(centre)
    size = 0.2 * np.linalg.norm(points[loop] - centre, axis=1).min()
    side = np.cross(normal, [1.0, 0.0, 0.0])
    side /= np.linalg.norm(side)
    other = np.cross(normal, side)
    tetra = centre + size * np.array([normal, -normal + side, -normal - side + other,
                                      -normal - side - other])
    base = len(points)
    tetra_faces = base + np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]], np.int64)
    all_points = np.concatenate([points, tetra])
    all_faces = np.concatenate([faces, tetra_faces])
    assert_no_self_intersections(all_points, all_faces)
    patch, n_loops, n_filled = native.fill_holes(all_points, all_faces, 60)
    assert (n_loops, n_filled) == (1, 0) and len(patch) == 0
    # Without the check, the minimum-area patch of the same loop crosses the tetrahedron.
    patch, _, _ = native.fill_holes(points, faces, 60)
    crossing = self_intersections(all_points, np.concatenate([all_faces, patch]))
    assert len(crossing) > 0


@pytest.mark.parametrize("max_edges", [2, 3])
def test_loops_longer_than_max_edges_stay_open(native, max_edges):
    points, faces, valence = _sphere_with_hole()
    patch, n_loops, n_filled = native.fill_holes(points, faces, max_edges)
    assert valence > 3 and len(patch) == 0 and n_filled == 0 and n_loops == 0
