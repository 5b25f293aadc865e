"""The native edge table and fans of `mesh_topology` against its NumPy path (the no-CGAL one)."""

import numpy as np
import pytest

from crustmesh.quality import mesh_topology

from ._meshes import grid, torus


def _broken_meshes():
    """Meshes with every kind of defect, from a torus and an open grid cut up at random."""
    rng = np.random.default_rng(7)
    _, ring = torus(30, 12)
    _, sheet = grid(12, 9)
    n = 360 + 130
    for trial in range(12):
        f = np.concatenate([ring, sheet + 360])
        f = f[rng.random(len(f)) > rng.uniform(0, 0.2)]  # holes
        if trial % 3 == 0:  # misoriented faces
            flip = rng.random(len(f)) < 0.05
            f[flip] = f[flip][:, ::-1]
        if trial % 4 == 1:  # non-manifold edges: a third face on five edges
            f = np.concatenate([f, np.c_[f[:5, 0], f[:5, 1], rng.integers(0, n, 5)]])
        if trial % 4 == 2:  # pinched vertices: a sheet vertex glued to a ring vertex
            f = np.where(f == 400, 5, f)
        if trial % 5 == 3:  # duplicate and degenerate faces
            f = np.concatenate([f, f[:3], [[9, 9, 10]]])
        yield f[rng.permutation(len(f))], n


@pytest.mark.parametrize("case", range(12))
def test_native_and_numpy_edge_tables_agree(native, monkeypatch, case):
    faces, n = list(_broken_meshes())[case]
    fast = mesh_topology(faces, n)
    monkeypatch.setattr("crustmesh.quality._topology.native_module", lambda: None)
    monkeypatch.setattr("crustmesh._components.native_module", lambda: None)
    slow = mesh_topology(faces, n)
    assert fast.as_dict() == slow.as_dict()
    assert np.array_equal(fast.nonmanifold_vertices, slow.nonmanifold_vertices)


@pytest.mark.parametrize(
    "faces, n_duplicate",
    [
        ([[0, 1, 2], [2, 1, 0], [1, 2, 3]], 1),  # a reversed copy, next to a boundary
        ([[0, 1, 2], [0, 1, 3], [1, 0, 4], [0, 1, 2], [2, 1, 0]], 2),  # on a non-manifold edge
        ([[0, 1, 2], [1, 0, 2], [0, 2, 3], [2, 0, 3]], 2),  # closed pairs, all edges in two faces
    ],
)
def test_native_edge_table_counts_like_numpy(native, faces, n_duplicate):
    from crustmesh.quality._topology import _edge_table

    faces = np.array(faces, np.int64)
    table = native.edge_table(faces, 5)
    *_, n_misoriented, n_duplicate_numpy = _edge_table(faces, 5)
    assert table["n_duplicate_faces"] == n_duplicate_numpy == n_duplicate
    assert table["n_misoriented"] == n_misoriented


def test_native_edge_table_refuses_bad_faces(native):
    with pytest.raises(ValueError, match=r"faces\[0, 2\] = 5 is outside \[0, 5\)"):
        native.edge_table(np.array([[0, 1, 5]], np.int64), 5)
    with pytest.raises(ValueError, match="row 0 repeats a vertex"):
        native.edge_table(np.array([[0, 1, 1]], np.int64), 5)
    with pytest.raises(ValueError, match=r"twin\[1\] = 9 is outside"):
        native.oriented_fans(np.array([[0, 1, 2]], np.int64), np.array([-1, 9, -1]), 3)
