"""Shared checks for the filtering tests: the output rules and distances to a reference."""

from __future__ import annotations

import numpy as np
from _mesh_checks import assert_no_self_intersections

from crustmesh.quality import mesh_topology, point_mesh_distance, sample_surface


def assert_output_rules(points, faces, source=None, *, input_faces_cross=False):
    """Every edge in <= 2 faces, one fan per vertex, no duplicate/degenerate faces, oriented,
    no two faces crossing (`source`: the FilterResult's, to say which crossings are patches;
    `input_faces_cross`: the input's faces cross already, only the patches must not).
    """
    faces = np.asarray(faces)
    assert faces.ndim == 2 and faces.shape[1] == 3 and faces.dtype == np.int64
    topo = mesh_topology(faces, len(points))
    assert topo.n_nonmanifold_edges == 0
    assert topo.n_nonmanifold_vertices == 0, topo.nonmanifold_vertices[:10]
    assert topo.n_duplicate_faces == 0 and topo.n_degenerate_faces == 0
    assert topo.is_manifold and topo.is_oriented
    if len(faces):
        a, b, c = (points[faces[:, k]] for k in range(3))
        double_area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
        longest = np.max([np.linalg.norm(b - a, axis=1), np.linalg.norm(c - b, axis=1),
                          np.linalg.norm(a - c, axis=1)], axis=0)
        assert np.all(double_area > 1e-12 * longest**2)
    assert_no_self_intersections(points, faces, source, patches_only=input_faces_cross)
    return topo


def signed_volume(points, faces):
    a, b, c = (points[faces[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def hausdorff_to_mesh(points, faces, truth_vertices, truth_faces, n=20000, rng=0):
    """Symmetric Hausdorff distance between two meshes, from area samples of each to the other
    (exact point-to-mesh distances) plus each mesh's vertices: (result -> truth, truth -> result).
    """
    gen = np.random.default_rng(rng)
    ours, _ = sample_surface(points, faces, n, rng=gen)
    ours = np.concatenate([ours, points[np.unique(faces)]])
    theirs, _ = sample_surface(truth_vertices, truth_faces, n, rng=gen)
    theirs = np.concatenate([theirs, truth_vertices[np.unique(truth_faces)]])
    forward = point_mesh_distance(ours, truth_vertices, truth_faces)[0].max()
    backward = point_mesh_distance(theirs, points, faces)[0].max()
    return float(forward), float(backward)
