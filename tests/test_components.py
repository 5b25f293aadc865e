import numpy as np
import pytest

from crustmesh._components import vertex_components


@pytest.mark.parametrize("seed", range(6))
def test_native_labels_are_scipys(native, monkeypatch, seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 400))
    faces = rng.integers(0, n, (int(rng.integers(0, 150)), 3))  # repeats and unused vertices
    fast = vertex_components(n, faces)
    monkeypatch.setattr("crustmesh._components.native_module", lambda: None)
    slow = vertex_components(n, faces)
    assert fast.dtype == slow.dtype and fast.shape == (n,)
    np.testing.assert_array_equal(fast, slow)


def test_labels_follow_the_smallest_vertex():
    faces = np.array([[4, 5, 6], [0, 2, 7]])
    assert vertex_components(8, faces).tolist() == [0, 1, 0, 2, 3, 3, 3, 0]


def test_out_of_range_index_is_refused(native):
    with pytest.raises(ValueError, match="outside"):
        native.vertex_components(np.array([[0, 1, 3]]), 3)
