import numpy as np
import pytest

from crustmesh import DegenerateInputError
from crustmesh.delaunay import delaunay_tetrahedra, first_copies, resolve_backend, use_parallel


def tet_set(tri):
    return set(map(tuple, np.sort(tri.tetrahedra, axis=1)))


def signed_volumes(tri):
    a, b, c, d = (tri.points[tri.tetrahedra[:, k]] for k in range(4))
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)


@pytest.mark.parametrize("n", [50, 3000])
def test_backends_agree_on_general_position(native, n):
    points = np.random.default_rng(n).random((n, 3))
    cgal = delaunay_tetrahedra(points, backend="cgal")
    qhull = delaunay_tetrahedra(points, backend="scipy")
    assert cgal.backend == "cgal" and qhull.backend == "scipy"
    assert tet_set(cgal) == tet_set(qhull)


@pytest.mark.parametrize("backend", ["cgal", "scipy"])
def test_tetrahedra_are_delaunay_and_fill_the_hull(native, backend):
    from scipy.spatial import ConvexHull, cKDTree

    points = np.random.default_rng(7).normal(size=(800, 3))
    tri = delaunay_tetrahedra(points, backend=backend)
    volumes = signed_volumes(tri)
    assert (volumes > 0).all()
    assert np.isclose(volumes.sum() / 6, ConvexHull(points).volume)
    # Empty circumsphere: no point strictly inside any tetrahedron's circumsphere.
    from crustmesh.poles import circumcentres

    centres = circumcentres(tri.points, tri.tetrahedra)
    radius = np.linalg.norm(centres - tri.points[tri.tetrahedra[:, 0]], axis=1)
    nearest, _ = cKDTree(points).query(centres)
    assert (nearest >= radius * (1 - 1e-9)).all()


@pytest.mark.parametrize("backend", ["cgal", "scipy"])
def test_neighbours_share_faces_and_hull_faces_point_outward(native, backend):
    points = np.random.default_rng(3).random((500, 3))
    tri = delaunay_tetrahedra(points, backend=backend)
    t, k = np.nonzero(tri.neighbours >= 0)
    other = tri.neighbours[t, k]
    for i in range(len(t)):  # neighbours share the three vertices of the face between them
        shared = set(tri.tetrahedra[t[i]]) - {tri.tetrahedra[t[i], k[i]]}
        assert shared <= set(tri.tetrahedra[other[i]])
        assert t[i] in tri.neighbours[other[i]]
    hull = tri.hull_facets
    normal = np.cross(
        points[hull[:, 1]] - points[hull[:, 0]], points[hull[:, 2]] - points[hull[:, 0]]
    )
    outward = points[hull].mean(axis=1) - points.mean(axis=0)
    assert (np.einsum("ij,ij->i", normal, outward) > 0).all()
    from scipy.spatial import ConvexHull

    assert set(np.flatnonzero(tri.on_hull)) == set(ConvexHull(points).vertices)


@pytest.mark.parametrize("backend", ["cgal", "scipy"])
def test_exact_duplicates_are_merged_and_mapped(native, backend):
    rng = np.random.default_rng(5)
    base = rng.random((300, 3))
    points = np.concatenate([base, base[[4, 4, 17]], base[:2]])
    tri = delaunay_tetrahedra(points, backend=backend)
    assert tri.n_duplicates == 5
    assert list(tri.vertex_map[300:]) == [4, 4, 17, 0, 1]
    assert tri.tetrahedra.max() < 300
    assert tet_set(tri) == tet_set(delaunay_tetrahedra(base, backend=backend))


def _first_copies_by_sorting_rows(points):
    """The oracle: exact duplicates found by sorting the rows themselves."""
    order = np.lexsort(points.T[::-1])
    sorted_rows = points[order]
    new_group = np.r_[True, np.any(sorted_rows[1:] != sorted_rows[:-1], axis=1)]
    first_of_group = order[new_group][np.cumsum(new_group) - 1]
    vertex_map = np.empty(len(points), dtype=np.int64)
    vertex_map[order] = first_of_group
    return vertex_map


@pytest.mark.parametrize("collide", [False, True])
def test_first_copies_match_sorting_the_rows(monkeypatch, collide):
    """Hashed grouping gives the lowest index of each exact copy, -0.0 equal to 0.0, also when
    every hash collides (then it sorts the rows)."""
    from crustmesh.delaunay import _backends

    if collide:
        monkeypatch.setattr(_backends, "_row_hash", lambda bits: np.zeros(len(bits), np.uint64))
    rng = np.random.default_rng(3)
    for scale in (1.0, 0.5, 1e-300, 1e300):
        points = rng.integers(-2, 3, (2000, 3)) * scale  # many copies, zeros of both signs
        points[rng.random(2000) < 0.3] *= -1.0
        first, vertex_map = first_copies(points)
        expected = _first_copies_by_sorting_rows(points)
        np.testing.assert_array_equal(vertex_map, expected)
        np.testing.assert_array_equal(first, expected == np.arange(2000))
        assert np.all(points[vertex_map] == points)
    distinct = rng.random((500, 3))
    first, vertex_map = first_copies(distinct)
    assert first.all() and vertex_map is None


@pytest.mark.parametrize("backend", ["cgal", "scipy"])
def test_degenerate_input_is_rejected_with_a_reason(native, backend):
    rng = np.random.default_rng(0)
    plane = np.c_[rng.random((100, 2)), np.zeros(100)]
    with pytest.raises(DegenerateInputError, match="coplanar"):
        delaunay_tetrahedra(plane, backend=backend)
    line = np.outer(rng.random(50), [1.0, 2.0, 3.0])
    with pytest.raises(DegenerateInputError):
        delaunay_tetrahedra(line, backend=backend)
    with pytest.raises(DegenerateInputError, match="at least 4 distinct points; got 3"):
        delaunay_tetrahedra(np.repeat(np.eye(3), 5, axis=0), backend=backend)


def test_invalid_input():
    with pytest.raises(ValueError, match=r"shape \(N, 3\).*got \(10, 2\)"):
        delaunay_tetrahedra(np.zeros((10, 2)))
    with pytest.raises(ValueError, match="row 2"):
        delaunay_tetrahedra([[0, 0, 0], [1, 0, 0], [np.nan, 0, 0], [0, 0, 1]])
    with pytest.raises(ValueError, match="backend must be one of"):
        delaunay_tetrahedra(np.eye(4, 3), backend="qhull")
    with pytest.raises(TypeError, match="array of numbers"):
        delaunay_tetrahedra([["a", "b", "c"]] * 4)


def test_auto_prefers_native(native):
    assert resolve_backend("auto") == "cgal"


def test_native_rejects_bad_buffers(native):
    rows = np.arange(4, dtype=np.int64)
    with pytest.raises(ValueError, match="at least 4 points"):
        native.SampleTriangulation(np.zeros((3, 3)), rows[:3])
    with pytest.raises(ValueError, match="row 3 has a non-finite"):
        native.SampleTriangulation(
            np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, np.inf]], float), rows
        )
    with pytest.raises(ValueError, match=r"rows\[3\] = 7 lies outside \[0, 4\)"):
        native.SampleTriangulation(np.eye(4, 3), np.array([0, 1, 2, 7]))
    with pytest.raises(ValueError, match="extra site 0"):
        native.SampleTriangulation(np.eye(4, 3), rows, np.full((1, 3), np.nan))
    with pytest.raises(ArithmeticError, match="coplanar"):
        native.SampleTriangulation(np.eye(4, 3) * [1, 1, 0], rows)
    with pytest.raises(TypeError):
        native.SampleTriangulation(np.zeros((5, 2)), rows)
    tri = native.SampleTriangulation(np.eye(4, 3), rows)
    with pytest.raises(RuntimeError, match="compute the poles first"):
        tri.cocone_candidates(0.3)
    tri.release()
    with pytest.raises(RuntimeError, match="released"):
        tri.tetrahedra()
    with pytest.raises(ValueError, match="n_samples"):
        native.sample_triangles(np.random.default_rng(0).random((10, 3)), 11)


def test_crustmesh_parallel_cannot_turn_on_what_the_build_left_out(native, monkeypatch):
    # The default build has no parallel insertion (CRUSTMESH_PARALLEL_DELAUNAY=OFF): asking for
    # it must not claim it, or every caller would pass parallel=True to a sequential kernel.
    monkeypatch.setenv("CRUSTMESH_PARALLEL", "1")
    assert use_parallel() is bool(native.parallel)
    monkeypatch.setenv("CRUSTMESH_PARALLEL", "0")
    assert use_parallel() is False


def test_parallel_insertion_gives_the_same_tetrahedra(native_parallel, monkeypatch):
    points = np.random.default_rng(9).random((20000, 3))
    monkeypatch.setenv("CRUSTMESH_PARALLEL", "1")
    parallel = delaunay_tetrahedra(points)
    monkeypatch.setenv("CRUSTMESH_PARALLEL", "0")
    sequential = delaunay_tetrahedra(points)
    assert tet_set(parallel) == tet_set(sequential)
