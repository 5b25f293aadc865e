import json

import numpy as np
import pytest

from crustmesh.quality import mesh_quality, mesh_topology, self_intersections

from ._meshes import icosphere, open_square, torus

# Two triangles in general position: the second pierces the first's interior.
CROSSING = np.array(
    [[0, 0, 0], [2, 0, 0], [0, 2, 0], [0.5, 0.5, -1], [0.5, 0.5, 1], [3, 3, 0]], float
)


def octahedron():
    v = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
    f = np.array(
        [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]],
        np.int64,
    )
    return v, f


def test_two_crossing_triangles_are_one_pair(native):
    pairs = self_intersections(CROSSING, [[0, 1, 2], [3, 4, 5]])
    assert pairs.dtype == np.int64 and pairs.tolist() == [[0, 1]]
    # Lifted above the first triangle's plane, the second no longer meets it.
    apart = CROSSING.copy()
    apart[3:, 2] += 2.0
    assert self_intersections(apart, [[0, 1, 2], [3, 4, 5]]).shape == (0, 2)


def test_closed_octahedron_has_none(native):
    v, f = octahedron()
    assert mesh_topology(f, len(v)).is_watertight
    assert self_intersections(v, f).shape == (0, 2)


def test_shared_edge_counts_only_when_the_faces_fold_onto_each_other(native):
    v, f = open_square()  # two coplanar faces on either side of their common edge
    assert len(self_intersections(v, f)) == 0
    folded = v.copy()
    folded[3] = [0.8, 0.2, 0.0]  # the second face swings over onto the first, same plane
    assert self_intersections(folded, f).tolist() == [[0, 1]]
    tilted = folded.copy()
    tilted[3, 2] = 1e-9  # out of the plane by any amount: the faces only share their edge
    assert len(self_intersections(tilted, f)) == 0


def test_vertex_pushed_through_the_sphere(native):
    v, f = icosphere(2)
    assert len(self_intersections(v, f)) == 0
    moved = v.copy()
    moved[0] = -1.5 * v[0]  # its fan now passes through the far side of the sphere
    pairs = self_intersections(moved, f)
    assert len(pairs) > 0
    fan = np.flatnonzero((f == 0).any(axis=1))
    assert np.isin(pairs, fan).any(axis=1).all()  # every crossing involves the moved fan
    assert not np.isin(pairs, fan).all(axis=1).any()  # the fan itself stays a clean cone


def test_collinear_face_is_reported_with_itself(native):
    v = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]], float)
    assert self_intersections(v, [[0, 1, 2], [0, 3, 1]]).tolist() == [[0, 0]]


@pytest.mark.parametrize("name", ["fertility.off", "spot.obj"])
def test_shared_meshes_have_none(native, shared_mesh, name):
    v, f = shared_mesh(name)
    assert mesh_topology(f, len(v)).is_watertight
    assert self_intersections(v, f).shape == (0, 2)


def test_invalid_input(native):
    v, f = octahedron()
    bad = v.copy()
    bad[4, 1] = np.nan
    with pytest.raises(ValueError, match="vertices must be finite; row 4"):
        self_intersections(bad, f)
    with pytest.raises(ValueError, match="faces index 6 is out of range for 6 vertices"):
        self_intersections(v, np.vstack([f, [[0, 1, 6]]]))
    with pytest.raises(ValueError, match=r"faces must have shape \(K, 3\)"):
        self_intersections(v, f[:, :2])
    with pytest.raises(ValueError, match=r"faces row 1 \(2, 2, 4\) repeats a vertex"):
        self_intersections(v, [[0, 2, 4], [2, 2, 4]])
    with pytest.raises(ValueError, match=r"oriented 2-manifold.*row 8 \(0, 2, 4\)"):
        self_intersections(v, np.vstack([f, f[:1]]))  # a duplicate face: edges in three faces
    with pytest.raises(TypeError, match="integer vertex indices"):
        self_intersections(v, f.astype(float))


def test_native_rejects_what_python_would(native):
    v, f = octahedron()
    with pytest.raises(ValueError, match=r"row 0 \(0, 2, 9\) has index 9, out of range"):
        native.self_intersections(v, np.array([[0, 2, 9]], np.int64))
    bad = v.copy()
    bad[2, 0] = np.inf
    with pytest.raises(ValueError, match="vertices must be finite; row 2"):
        native.self_intersections(bad, f)


def test_mesh_quality_reports_the_count(native):
    v, f = torus(24, 12)
    q = mesh_quality(v, f)
    assert q.n_self_intersections == 0
    assert "self-intersecting face pairs" in q.to_table()
    v, f = icosphere(1)
    moved = v.copy()
    moved[0] = -1.5 * v[0]
    q = mesh_quality(moved, f)
    assert q.n_self_intersections == len(self_intersections(moved, f)) > 0
    data = json.loads(json.dumps(q.as_dict()))
    assert data["n_self_intersections"] == q.n_self_intersections
    assert f"n_self_intersections={q.n_self_intersections}" in repr(q)


def test_mesh_quality_without_a_manifold_says_why(native):
    v, f = octahedron()
    q = mesh_quality(v, np.vstack([f, f[:1]]))  # a duplicate face
    assert q.n_self_intersections is None
    assert "n/a (not an oriented manifold)" in q.to_table()
