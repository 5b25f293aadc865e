"""merge_stray_pieces' crossing test: the new faces that cross the mesh or each other, the same
rows as in CGAL's self-intersecting pairs of the whole union."""

import numpy as np
import pytest

from crustmesh.datasets import box_union
from crustmesh.filtering._strays import _crossing_new_faces, _pinching
from crustmesh.quality import self_intersections

pytestmark = pytest.mark.usefixtures("native")


def _oracle(points, old, new):
    pairs = self_intersections(points, np.concatenate([old, new]))
    return np.unique(pairs[pairs >= len(old)] - len(old))


def _grid(n=6):
    """A flat n x n grid of unit squares in z = 0, two faces each, outward +z."""
    xs, ys = np.meshgrid(np.arange(n + 1.0), np.arange(n + 1.0), indexing="ij")
    points = np.c_[xs.ravel(), ys.ravel(), np.zeros(xs.size)]
    at = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    faces = [(at[i, j], at[i + 1, j], at[i + 1, j + 1]) for i in range(n) for j in range(n)]
    faces += [(at[i, j], at[i + 1, j + 1], at[i, j + 1]) for i in range(n) for j in range(n)]
    return points, np.array(faces, dtype=np.int64)


def test_a_new_face_piercing_the_sheet_is_found():
    points, faces = _grid()
    extra = np.array([[2.5, 2.2, -1.0], [2.6, 2.4, 1.0], [0.2, 5.8, 0.5], [5.8, 0.2, 0.5]])
    points = np.vstack([points, extra])
    n = len(points) - 4
    # Row 0 pierces the grid; row 1 floats above it.
    new = np.array([[n, n + 1, 0], [n + 2, n + 3, 48]])
    got = _crossing_new_faces(points, faces, new)
    np.testing.assert_array_equal(got, _oracle(points, faces, new))
    assert got.tolist() == [0]


def test_random_fans_agree_with_the_union_oracle():
    # Fans of new vertices lifted off a box's faces (some poke through the other walls, some
    # touch each other at a shared corner: the fallback to the union) against CGAL's pairs.
    found = [_random_fans(seed) for seed in range(8)]
    assert sum(found) > 0  # crossings occur, so the agreement says something


def _random_fans(seed):
    rng = np.random.default_rng(seed)
    vertices, faces = box_union([[(0, 0, 0), (1, 1, 0.2)]])
    chosen = rng.choice(len(faces), size=6, replace=False)
    points, new_rows, keep = vertices.copy(), [], np.ones(len(faces), bool)
    for f in chosen:
        a, b, c = faces[f]
        normal = np.cross(points[b] - points[a], points[c] - points[a])
        normal /= np.linalg.norm(normal)
        apex = points[[a, b, c]].mean(axis=0) + rng.uniform(-0.5, 0.5) * normal
        points = np.vstack([points, apex])
        v = len(points) - 1
        new_rows += [(a, b, v), (b, c, v), (c, a, v)]
        keep[f] = False
    new = np.array(new_rows, dtype=np.int64)
    got = _crossing_new_faces(points, faces[keep], new)
    np.testing.assert_array_equal(got, _oracle(points, faces[keep], new))
    return len(got)


def test_an_insertion_meeting_the_sheet_at_one_vertex_is_refused():
    """Sample 5 goes in as face (0, 4, 5), which meets the fan (0, 1, 2), (0, 2, 3) only at
    vertex 0 (two fans there: not a manifold); a face along the fan's edge (0, 3) does not."""
    old = np.array([[0, 1, 2], [0, 2, 3]])
    assert _pinching(6, old, np.array([[0, 4, 5]]), {5}) == {5}
    assert _pinching(6, old, np.array([[0, 3, 5]]), {5}) == set()
    assert _pinching(6, old, np.array([[0, 4, 5]]), {4}) == {4}
