import numpy as np
import pytest

from crustmesh._rows import lexsorted_rows, stable_argsort


@pytest.mark.parametrize("width", [2, 3, 4])
@pytest.mark.parametrize("high", [7, 10**6, 2**40])  # packed keys, and lexsort past int64
def test_rows_come_out_in_python_tuple_order(width, high):
    rows = np.random.default_rng(width).integers(0, high, (3000, width))
    rows[1000:1500] = rows[:500]  # repeated rows stay, as often as given
    expected = np.array(sorted(map(tuple, rows.tolist())), dtype=np.int64)
    out = lexsorted_rows(rows)
    assert out.dtype == np.int64
    np.testing.assert_array_equal(out, expected)
    sorted_here = lexsorted_rows(rows, in_place=True)
    assert sorted_here is rows
    np.testing.assert_array_equal(rows, expected)


def test_empty_rows_stay_empty():
    assert lexsorted_rows(np.empty((0, 3), dtype=np.int64)).shape == (0, 3)


@pytest.mark.parametrize("bound", [1, 5, 10**5, 2**62])  # composite keys, and the stable sort
def test_stable_argsort_is_numpys_stable_order(bound):
    values = np.random.default_rng(3).integers(0, bound, 5000)
    np.testing.assert_array_equal(stable_argsort(values, bound),
                                  np.argsort(values, kind="stable"))
