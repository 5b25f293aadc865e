import numpy as np
import pytest

from crustmesh.quality import Topology, mesh_topology

from ._meshes import cube, double_cone, grid, icosphere, open_square, tetrahedron, torus


@pytest.fixture(autouse=True, params=["native", "numpy"])
def kernel(request, monkeypatch):
    """Every test runs on the native edge table and on NumPy's (the no-CGAL path)."""
    if request.param == "native":
        request.getfixturevalue("native")
    else:
        monkeypatch.setattr("crustmesh.quality._topology.native_module", lambda: None)
        monkeypatch.setattr("crustmesh._components.native_module", lambda: None)
    return request.param


def _boundary_edge_set(faces):
    e = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    keys, counts = np.unique(e, axis=0, return_counts=True)
    return {tuple(k) for k in keys[counts == 1]}


def _check_loops(t: Topology, faces):
    """Every loop is a closed chain of boundary edges; together they use each one once."""
    seen = []
    for loop in t.boundary_loops:
        assert loop.dtype == np.int64
        seen += [tuple(sorted(p)) for p in zip(loop, np.roll(loop, -1), strict=True)]
    assert len(seen) == len(set(seen)) == t.n_boundary_edges
    assert set(seen) == _boundary_edge_set(faces)


def test_cube():
    v, f = cube()
    t = mesh_topology(f, len(v))
    # 6 squares split in 2: 12 faces, 12 cube edges + 6 diagonals; Euler 8 - 18 + 12 = 2.
    assert (t.n_vertices_used, t.n_edges, t.n_faces) == (8, 18, 12)
    assert t.euler_characteristic == 2 and t.genus == 0
    assert t.is_watertight and t.is_manifold and t.is_oriented and t.is_orientable
    assert t.n_boundary_edges == 0 and t.n_boundary_loops == 0 and t.boundary_loops == []
    assert t.n_components == 1 and t.n_duplicate_faces == 0 and t.n_degenerate_faces == 0


def test_tetrahedron():
    v, f = tetrahedron()
    t = mesh_topology(f, len(v))
    assert (t.n_edges, t.euler_characteristic, t.genus, t.is_watertight) == (6, 2, 0, True)


@pytest.mark.parametrize("n_major,n_minor", [(24, 12), (7, 3), (50, 5)])
def test_torus(n_major, n_minor):
    v, f = torus(n_major, n_minor)
    t = mesh_topology(f, len(v))
    assert t.n_edges == 3 * n_major * n_minor
    assert t.euler_characteristic == 0 and t.genus == 1 and t.is_watertight and t.is_oriented


def test_two_components_add_genus():
    v1, f1 = torus()
    v2, f2 = cube()
    v = np.concatenate([v1, v2 + 10])
    f = np.concatenate([f1, f2 + len(v1)])
    t = mesh_topology(f, len(v))
    assert t.n_components == 2 and t.euler_characteristic == 2 and t.genus == 1
    assert t.is_watertight


def test_open_square():
    v, f = open_square()
    t = mesh_topology(f, len(v))
    assert t.n_boundary_edges == 4 and t.n_boundary_loops == 1
    loop = t.boundary_loops[0]
    # Faces run counter-clockwise, so does the loop: 0 -> 1 -> 2 -> 3 up to rotation.
    assert len(loop) == 4
    k = int(np.flatnonzero(loop == 0)[0])
    assert np.roll(loop, -k).tolist() == [0, 1, 2, 3]
    assert t.euler_characteristic == 1 and t.genus == 0
    assert t.is_manifold and not t.is_watertight


def test_grid_loop_follows_orientation():
    v, f = grid(5, 3)
    t = mesh_topology(f, len(v))
    (loop,) = t.boundary_loops
    _check_loops(t, f)
    # Counter-clockwise seen from +z: the signed area of the polygon is positive.
    x, y = v[loop, 0], v[loop, 1]
    assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) == pytest.approx(5 * 3)


def test_annulus_two_loops_and_genus():
    v, f = grid(6, 6)
    hole = (v[f].mean(axis=1)[:, :2] > 2) & (v[f].mean(axis=1)[:, :2] < 4)
    f = f[~hole.all(axis=1)]
    t = mesh_topology(f, len(v))
    assert t.n_boundary_loops == 2 and sorted(map(len, t.boundary_loops)) == [8, 24]
    assert t.euler_characteristic == 0 and t.genus == 0
    _check_loops(t, f)


def test_flipped_face():
    v, f = cube()
    f = f.copy()
    f[3] = f[3, ::-1]
    t = mesh_topology(f, len(v))
    assert not t.is_oriented
    assert t.is_orientable and t.is_manifold and t.is_watertight
    assert t.genus == 0


def test_flipped_face_with_boundary_keeps_loops():
    v, f = grid(4, 4)
    f = f.copy()
    f[[0, 5, 17]] = f[[0, 5, 17], ::-1]
    t = mesh_topology(f, len(v))
    assert not t.is_oriented and t.is_orientable
    assert t.n_boundary_loops == 1 and len(t.boundary_loops[0]) == 16
    _check_loops(t, f)


def test_moebius_strip_not_orientable():
    n = 9
    ang = 2 * np.pi * np.arange(n) / n
    ring = np.stack([np.cos(ang), np.sin(ang), np.zeros(n)], -1)
    v = np.concatenate([ring * 0.9, ring * 1.1])
    f = []
    for k in range(n):
        a, b = k, n + k
        if k < n - 1:
            c, d = k + 1, n + k + 1
        else:  # the half twist
            c, d = n, 0
        f += [(a, b, d), (a, d, c)]
    f = np.array(f, np.int64)
    t = mesh_topology(f, len(v))
    assert t.is_manifold and not t.is_oriented and t.is_orientable is False
    assert t.genus is None
    assert t.n_boundary_loops == 1 and len(t.boundary_loops[0]) == 2 * n
    assert t.euler_characteristic == 0
    _check_loops(t, f)


def test_duplicated_face():
    v, f = cube()
    f = np.concatenate([f, f[[4]][:, [1, 2, 0]]])
    t = mesh_topology(f, len(v))
    assert t.n_duplicate_faces == 1
    assert t.n_nonmanifold_edges == 3
    assert not t.is_manifold and not t.is_watertight and t.genus is None


def test_duplicate_with_opposite_orientation_counts():
    f = np.array([[0, 1, 2], [2, 1, 0]])
    t = mesh_topology(f, 3)
    assert t.n_duplicate_faces == 1 and not t.is_manifold


def test_nonmanifold_edge():
    # Three triangles sharing edge 0-1.
    f = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    t = mesh_topology(f, 5)
    assert t.n_nonmanifold_edges == 1
    assert set(t.nonmanifold_vertices.tolist()) == {0, 1}
    assert not t.is_manifold and t.genus is None and t.n_boundary_edges == 6
    # Vertices 0 and 1 each end three boundary edges: one chain stays open, between them.
    boundary = _boundary_edge_set(f)
    seen = []
    for loop in t.boundary_loops:
        pairs = [tuple(sorted(p)) for p in zip(loop[:-1], loop[1:], strict=True)]
        closing = tuple(sorted((loop[-1], loop[0])))
        if closing in boundary and closing not in pairs:
            pairs.append(closing)
        else:
            assert {loop[0], loop[-1]} <= set(t.nonmanifold_vertices.tolist())
        seen += pairs
    assert sorted(seen) == sorted(boundary)


def test_pinched_vertex():
    v, f = double_cone(6)
    t = mesh_topology(f, len(v))
    assert t.nonmanifold_vertices.tolist() == [0]
    assert t.n_nonmanifold_edges == 0 and t.n_boundary_edges == 0
    assert not t.is_manifold and not t.is_watertight and t.genus is None
    assert t.n_components == 1  # vertex connectivity through the apex
    # chi of two spheres glued at one point: 2 + 2 - 1
    assert t.euler_characteristic == 3


def test_pinched_vertex_with_boundary_bowtie():
    f = np.array([[0, 1, 2], [0, 3, 4]])
    t = mesh_topology(f, 5)
    assert t.nonmanifold_vertices.tolist() == [0]
    assert sorted(sorted(loop.tolist()) for loop in t.boundary_loops) == [[0, 1, 2], [0, 3, 4]]


def test_pinched_vertex_unoriented_path():
    v, f = double_cone(5)
    f = f.copy()
    f[2] = f[2, ::-1]
    t = mesh_topology(f, len(v))
    assert not t.is_oriented
    assert t.nonmanifold_vertices.tolist() == [0]


def test_degenerate_faces_and_unused_vertices():
    v, f = tetrahedron()
    f = np.concatenate([f, [[0, 0, 1]]])
    t = mesh_topology(f, 10)
    assert t.n_degenerate_faces == 1 and t.n_faces == 5
    assert t.n_vertices_used == 4 and t.n_edges == 6 and t.euler_characteristic == 2
    assert not t.is_manifold and not t.is_watertight


def test_empty():
    t = mesh_topology(np.empty((0, 3), np.int64), 3)
    assert t.n_faces == 0 and t.n_edges == 0 and t.n_components == 0
    assert not t.is_watertight and t.boundary_loops == []


def test_invariant_under_relabelling():
    v, f = icosphere(2)
    g = grid(5, 5)[1] + len(v)
    f = np.concatenate([f, g])
    rng = np.random.default_rng(3)
    perm = rng.permutation(len(v) + 36)
    f2 = perm[f][rng.permutation(len(f))]
    a, b = mesh_topology(f, len(v) + 36), mesh_topology(f2, len(v) + 36)
    da, db = a.as_dict(include_arrays=False), b.as_dict(include_arrays=False)
    assert da == db
    assert da["n_components"] == 2 and da["genus"] == 0
    _check_loops(b, f2)


def test_as_dict_and_repr():
    v, f = grid(2, 2)
    t = mesh_topology(f, len(v))
    d = t.as_dict()
    import json

    json.dumps(d)
    assert d["boundary_loop_lengths"] == [8]
    assert len(d["boundary_loops"][0]) == 8
    assert "boundary_loops" not in t.as_dict(include_arrays=False)
    text = repr(t)
    assert text.startswith("Topology(") and "n_boundary_loops: 1 (lengths 8)" in text
    with pytest.raises(AttributeError):
        t.n_edges = 3  # frozen


def test_invalid_input():
    with pytest.raises(ValueError, match="faces must have shape"):
        mesh_topology(np.zeros((3, 4), int), 5)
    with pytest.raises(ValueError, match="out of range"):
        mesh_topology([[0, 1, 5]], 5)
    with pytest.raises(TypeError, match="integer"):
        mesh_topology([[0.0, 1.0, 2.0]], 5)
    with pytest.raises(TypeError, match="n_vertices"):
        mesh_topology([[0, 1, 2]], 3.0)
    with pytest.raises(ValueError, match="n_vertices"):
        mesh_topology([[0, 1, 2]], -1)


def test_large_mesh():
    _, f = torus(500, 200)
    t = mesh_topology(f, 500 * 200)
    assert t.genus == 1 and t.is_watertight and t.n_edges == 3 * 500 * 200


def test_shared_bunny(shared_mesh):
    v, f = shared_mesh("bunny.ply")
    t = mesh_topology(f, len(v))
    assert t.n_boundary_loops == 5 and t.n_boundary_edges == 223
    assert t.genus == 0 and t.euler_characteristic == -3
    assert not t.is_watertight and t.is_manifold
    assert t.n_components == 1
    assert len(v) - t.n_vertices_used == 1113
    _check_loops(t, f)


@pytest.mark.parametrize(
    "name,genus", [("fertility.off", 4), ("fandisk.off", 0), ("spot.obj", 0), ("armadillo.obj", 0)]
)
def test_shared_watertight(shared_mesh, name, genus):
    v, f = shared_mesh(name)
    t = mesh_topology(f, len(v))
    assert t.is_watertight and t.genus == genus and t.n_components == 1

