import numpy as np
import pytest

from crustmesh._spatial import _BITS, _spread, spatial_order


def _stable_reference(points):
    lo = points.min(axis=0)
    scale = ((1 << _BITS) - 1) / float((points.max(axis=0) - lo).max())
    cells = np.clip((points - lo) * scale, 0, (1 << _BITS) - 1).astype(np.uint64)
    key = _spread(cells[:, 0]) | (_spread(cells[:, 1]) << np.uint64(1)) | (
        _spread(cells[:, 2]) << np.uint64(2))
    return np.argsort(key, kind="stable")


@pytest.mark.parametrize("copies", [0, 40])  # distinct keys, and ties among repeated points
def test_order_is_the_stable_order_of_the_morton_keys(copies):
    rng = np.random.default_rng(copies)
    points = rng.random((2000, 3))
    points = np.concatenate([points, points[:copies]])[rng.permutation(2000 + copies)]
    order = spatial_order(points)
    assert order.dtype == np.int64
    np.testing.assert_array_equal(order, _stable_reference(points))


@pytest.mark.parametrize("kwargs", [{}, {"k": 3}, {"distance_upper_bound": 0.05}])
def test_query_in_order_answers_as_the_tree_does(kwargs):
    from scipy.spatial import cKDTree

    from crustmesh._spatial import query_in_order

    rng = np.random.default_rng(3)
    tree = cKDTree(rng.random((3000, 3)))
    queries = rng.random((1000, 3))
    distance, index = query_in_order(tree, queries, **kwargs)
    expected_distance, expected_index = tree.query(queries, **kwargs)
    np.testing.assert_array_equal(distance, expected_distance)
    np.testing.assert_array_equal(index, expected_index)
    assert np.isinf(distance).any() == ("distance_upper_bound" in kwargs)
    assert query_in_order(tree, queries[:0], **kwargs)[0].shape == expected_distance[:0].shape
