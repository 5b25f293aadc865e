"""Nested shells: the inner wall of a hollow object faces inward, separate objects outward."""

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets
from crustmesh.filtering._nesting import _winding_numbers, orient_components
from crustmesh.quality import mesh_topology


def _signed_volumes(points, faces):
    """Signed volume of each connected component of an oriented mesh, by first vertex label."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n = len(points)
    graph = coo_matrix((np.ones(2 * len(faces)),
                        (np.repeat(faces[:, 0], 2), faces[:, 1:].ravel())), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    a, b, c = (points[faces[:, k]] for k in range(3))
    volume = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
    shells = label[faces[:, 0]]
    return {int(s): float(volume[shells == s].sum()) for s in np.unique(shells)}, label


def _shells(radii, centres, n_per_unit_area=1500, rng=0):
    """Samples of spheres of the given radii and centres, and the shell index of each sample."""
    parts, owner = [], []
    for i, (r, c) in enumerate(zip(radii, centres, strict=True)):
        n = int(n_per_unit_area * 4 * np.pi * r * r)
        parts.append(datasets.sphere(n, radius=r, rng=rng + i).points + np.asarray(c))
        owner.append(np.full(n, i))
    return np.concatenate(parts), np.concatenate(owner)


@pytest.mark.parametrize("method", ["crust", "cocone"])
@pytest.mark.parametrize(
    "radii, expected_signs",
    [((1.0, 0.55), (1, -1)), ((1.0, 0.7, 0.4), (1, -1, 1))],
    ids=["hollow", "three_nested"],
)
def test_inner_walls_face_inward(method, radii, expected_signs):
    points, owner = _shells(radii, [(0, 0, 0)] * len(radii))
    mesh = crustmesh.reconstruct(points, method)
    topo = mesh_topology(mesh.faces, len(points))
    assert topo.is_watertight and topo.n_components == len(radii) and topo.is_oriented
    volumes, label = _signed_volumes(mesh.vertices, mesh.faces)
    for shell, sign in enumerate(expected_signs):
        component = np.bincount(label[owner == shell]).argmax()
        true_volume = 4 / 3 * np.pi * radii[shell] ** 3
        assert volumes[component] == pytest.approx(sign * true_volume, rel=0.05)


def test_separate_objects_face_outward():
    points, owner = _shells((0.6, 0.5), [(0, 0, 0), (1.5, 0.2, 0)])
    mesh = crustmesh.reconstruct(points)
    volumes, _ = _signed_volumes(mesh.vertices, mesh.faces)
    assert len(volumes) >= 2
    big = sorted(volumes.values(), key=abs)[-2:]
    assert all(v > 0 for v in big)


def test_winding_number_of_a_closed_surface():
    mesh = crustmesh.reconstruct(datasets.sphere(3000, rng=1).points)
    queries = np.array([[0, 0, 0], [0.3, -0.2, 0.5], [1.5, 0, 0], [0, 0, -3.0]])
    winding = _winding_numbers(mesh.vertices, mesh.faces, queries)
    np.testing.assert_allclose(winding, [1, 1, 0, 0], atol=1e-6)
    reversed_faces = mesh.faces[:, ::-1]
    np.testing.assert_allclose(_winding_numbers(mesh.vertices, reversed_faces, queries[:1]), [-1],
                               atol=1e-6)


def test_open_components_are_left_alone():
    mesh = crustmesh.reconstruct(datasets.sphere(3000, rng=1).points)
    inner = mesh.vertices * 0.5
    points = np.concatenate([mesh.vertices, inner])
    n = len(mesh.vertices)
    cap = mesh.faces[np.all(mesh.vertices[mesh.faces][:, :, 2] > 0, axis=1)] + n  # open, inside
    faces = np.concatenate([mesh.faces, cap])
    out, n_inner, n_open = orient_components(points, faces)
    assert n_inner == 0 and n_open == 0 and np.array_equal(out, faces)


def test_open_pieces_agree_with_the_sheet_next_to_them():
    """A half-cylinder's two strips, split by a gap: the smaller one, reversed, is turned back."""
    theta = np.linspace(0, np.pi, 40)
    z = np.linspace(0, 1, 12)
    t, h = np.meshgrid(theta, z, indexing="ij")
    points = np.column_stack([np.cos(t).ravel(), np.sin(t).ravel(), h.ravel()])
    index = np.arange(len(points)).reshape(len(theta), len(z))
    quads = [(index[i, j], index[i + 1, j], index[i + 1, j + 1], index[i, j + 1])
             for i in range(len(theta) - 1) for j in range(len(z) - 1) if i != 25]
    faces = np.array([f for a, b, c, d in quads for f in ((a, b, c), (a, c, d))])
    small = np.any(faces >= index[26, 0], axis=1)  # the strip beyond the gap at i = 25
    flipped = faces.copy()
    flipped[small] = flipped[small][:, ::-1]
    out, n_inner, n_reversed = orient_components(points, flipped)
    assert n_inner == 0 and n_reversed == 1 and np.array_equal(out, faces)
    again, _, none = orient_components(points, faces)
    assert none == 0 and np.array_equal(again, faces)
