"""MATLAB .mat, NumPy .npy and .npz point files."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.io

from crustmesh.errors import ReadError
from crustmesh.io import read_points, write_points


@pytest.fixture
def points(rng):
    return rng.normal(size=(50, 3))


def test_mat_default_variable_p(tmp_path, points):
    path = tmp_path / "a.mat"
    scipy.io.savemat(path, {"p": points, "other": np.zeros((4, 3)), "name": "knot"})
    cloud = read_points(path)
    np.testing.assert_array_equal(cloud.points, points)
    assert cloud.format == "mat" and cloud.n_rows == 50


def test_mat_single_candidate_and_explicit_variable(tmp_path, points):
    path = tmp_path / "b.mat"
    scipy.io.savemat(path, {"xyz": points, "t": np.arange(5.0)})
    np.testing.assert_array_equal(read_points(path).points, points)
    scipy.io.savemat(path, {"xyz": points, "q": points[:4] * 2})
    np.testing.assert_array_equal(read_points(path, variable="q").points, points[:4] * 2)


def test_mat_v4_and_integer_arrays(tmp_path):
    path = tmp_path / "v4.mat"
    ints = np.arange(12, dtype=np.int32).reshape(4, 3)
    scipy.io.savemat(path, {"p": ints}, format="4")
    cloud = read_points(path)
    assert cloud.points.dtype == np.float64
    np.testing.assert_array_equal(cloud.points, ints)


@pytest.mark.parametrize(
    ("variables", "kwargs", "message"),
    [
        ({"a": np.zeros((4, 3)), "b": np.ones((5, 3))}, {},
         r"no variable 'p' and 2 \(a, b\) N x 3 numeric variables; pass variable="),
        ({"t": np.arange(4.0)}, {}, r"no variable 'p' and no N x 3 .*variables: t \(1, 4\)"),
        ({"p": np.zeros((3, 10))}, {}, r"'p' must be an N x 3 .*\(3, 10\).*looks transposed"),
        ({"p": np.zeros((4, 3))}, {"variable": "q"}, r"no variable 'q'; variables: p \(4, 3\)"),
        ({"p": np.array([[0, 0, np.nan]])}, {}, r"variable 'p' row 0: non-finite coordinate"),
        ({"p": np.array([[1 + 1j, 0, 0]])}, {}, r"must be an N x 3 numeric array; got .*complex"),
    ],
)
def test_mat_errors(tmp_path, variables, kwargs, message):
    path = tmp_path / "bad.mat"
    scipy.io.savemat(path, variables)
    with pytest.raises(ReadError, match=message):
        read_points(path, **kwargs)


def test_mat_v73_gets_a_clear_message(tmp_path):
    # A v7.3 file is HDF5 with a 512-byte MATLAB text header in front.
    head = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Mon Jan  1 00:00:00 2024 HDF5"
    path = tmp_path / "v73.mat"
    path.write_bytes(head.ljust(128, b" ") + b"\x00" * 384 + b"\x89HDF\r\n\x1a\n" + b"\x00" * 64)
    with pytest.raises(ReadError, match=r"v73\.mat: MATLAB v7\.3 .*-v7.*h5py"):
        read_points(path)


def test_mat_garbage_and_empty(tmp_path):
    path = tmp_path / "junk.mat"
    path.write_bytes(b"this is not a mat file at all" * 10)
    with pytest.raises(ReadError, match=r"junk\.mat: not a readable MATLAB file"):
        read_points(path)
    path.write_bytes(b"")
    with pytest.raises(ReadError, match="empty file"):
        read_points(path)


def test_npy_round_trip(tmp_path, points):
    path = tmp_path / "p.npy"
    write_points(path, points)
    cloud = read_points(path)
    np.testing.assert_array_equal(cloud.points, points)
    assert cloud.format == "npy"


@pytest.mark.parametrize(
    ("array", "message"),
    [
        (np.zeros((4, 2)), r"expected an \(N, 3\) array, got shape \(4, 2\)"),
        (np.zeros(3), r"expected an \(N, 3\) array, got shape \(3,\)"),
        (np.zeros((0, 3)), "0 rows, no points"),
        (np.array([["a", "b", "c"]]), "expected a numeric array"),
        (np.array([[0, np.inf, 0]]), r"row 0: non-finite coordinate"),
    ],
)
def test_npy_errors(tmp_path, array, message):
    path = tmp_path / "bad.npy"
    np.save(path, array)
    with pytest.raises(ReadError, match=message):
        read_points(path)


def test_npy_refuses_pickles(tmp_path):
    path = tmp_path / "obj.npy"
    np.save(path, np.array([[None, 1, 2]], dtype=object), allow_pickle=True)
    with pytest.raises(ReadError, match=r"obj\.npy: not a readable \.npy file"):
        read_points(path)


def test_npz_uses_the_mat_rules(tmp_path, points):
    path = tmp_path / "a.npz"
    np.savez(path, poles=points, radii=np.ones(50))
    np.testing.assert_array_equal(read_points(path).points, points)
    np.savez(path, a=points, b=points)
    with pytest.raises(ReadError, match="pass variable="):
        read_points(path)
    np.testing.assert_array_equal(read_points(path, variable="b").points, points)
