"""The native local fits against their NumPy oracle, and the kernels' input checks."""

import importlib

import numpy as np
import pytest
from _numpy_fits import cylinder_fits, quadric_fits
from scipy.spatial import cKDTree

from crustmesh import datasets
from crustmesh.analysis import estimate_noise
from crustmesh.errors import BackendUnavailableError


def _patches(rng, rows, k):
    """Rows of k noisy quadric samples, each rotated, scaled and moved at random.

    Row i's neighbours are points[i * k:(i + 1) * k], the first at the patch's apex, so that
    the sample's height on the fit is not 0; reach is the distance to the farthest.
    """
    xy = rng.uniform(-1, 1, (rows, k, 2))
    curvature = rng.normal(scale=0.5, size=(rows, 3))
    h = (curvature[:, None, 0] * xy[..., 0] ** 2 + curvature[:, None, 1] * xy.prod(axis=-1)
         + curvature[:, None, 2] * xy[..., 1] ** 2
         + rng.normal(scale=rng.uniform(0, 0.1, (rows, 1)), size=(rows, k)))
    xy[:, 0] = 0.0
    local = np.concatenate([xy, h[..., None]], axis=-1)
    rotation = np.linalg.qr(rng.normal(size=(rows, 3, 3)))[0]
    scale = 10.0 ** rng.uniform(-3, 3, rows)
    points = (np.matmul(local, rotation) * scale[:, None, None]
              + rng.uniform(-100, 100, (rows, 1, 3))).reshape(-1, 3)
    index = np.arange(rows * k).reshape(rows, k)
    reach = np.linalg.norm(points[index] - points[index[:, :1]], axis=2).max(axis=1)
    return points, index, reach


def _assert_close(native, numpy, reach):
    # The fits differ in rounding only: LAPACK's eigh and LU against Jacobi and Cholesky.
    reach = reach.reshape((-1,) + (1,) * (numpy.ndim - 1))
    assert (np.abs(native - numpy) <= 1e-9 * np.abs(numpy) + 1e-12 * reach).all()


@pytest.mark.parametrize("k", [10, 16, 64, 300])
def test_the_native_fits_match_numpy_on_random_neighbourhoods(native, k):
    points, index, reach = _patches(np.random.default_rng(k), 400, k)
    rms, offset = native.quadric_fits(points, index, reach)
    expected_rms, expected_offset = quadric_fits(points, index, reach)
    _assert_close(rms, expected_rms, reach)
    _assert_close(offset, expected_offset, reach)  # the normal's sign cancels in the offset
    assert (np.linalg.norm(offset, axis=1) > 1e-6 * reach).all()
    variance, density = native.cylinder_fits(points, index, reach, 0.5)
    expected_variance, expected_density = cylinder_fits(points, index, reach, 0.5)
    np.testing.assert_array_equal(np.isnan(variance), np.isnan(expected_variance))
    ok = ~np.isnan(variance)
    assert ok.all() or k < 64  # fewer than 10 neighbours inside leave no 4 degrees of freedom
    _assert_close(variance[ok], expected_variance[ok], reach[ok] ** 2)
    np.testing.assert_allclose(density, expected_density, rtol=1e-12)


def test_duplicates_and_coincident_neighbourhoods_match_numpy(native):
    rng = np.random.default_rng(5)
    points = rng.random((40, 3))
    index = rng.integers(0, 40, (30, 12))
    index[:10, 6:] = index[:10, :1]  # half the neighbours copies of the sample
    index[10:15] = index[10:15, :1]  # every neighbour the sample: reach 0
    reach = np.linalg.norm(points[index] - points[index[:, :1]], axis=2).max(axis=1)
    rms, offset = native.quadric_fits(points, index, reach)
    expected_rms, expected_offset = quadric_fits(points, index, reach)
    assert (rms[10:15] == 0).all() and (offset[10:15] == 0).all()
    _assert_close(rms, expected_rms, reach)
    _assert_close(offset, expected_offset, reach)


@pytest.mark.parametrize("k", [16, 128])
def test_the_native_fits_match_numpy_on_a_noisy_sphere(native, k):
    points = datasets.sphere(5000, noise=0.003, rng=0).points
    dist, index = cKDTree(points).query(points, k=k)
    reach = np.ascontiguousarray(dist[:, -1])
    rms, offset = native.quadric_fits(points, index, reach)
    expected_rms, expected_offset = quadric_fits(points, index, reach)
    _assert_close(rms, expected_rms, reach)
    _assert_close(offset, expected_offset, reach)
    variance, density = native.cylinder_fits(points, index, reach, 0.5)
    expected_variance, expected_density = cylinder_fits(points, index, reach, 0.5)
    np.testing.assert_array_equal(np.isnan(variance), np.isnan(expected_variance))
    ok = ~np.isnan(variance)
    _assert_close(variance[ok], expected_variance[ok], reach[ok] ** 2)
    np.testing.assert_allclose(density, expected_density, rtol=1e-12)
    # The projection moves the samples back toward the unit sphere.
    radius = np.linalg.norm(points + offset, axis=1)
    assert np.abs(radius - 1).mean() < 0.6 * np.abs(np.linalg.norm(points, axis=1) - 1).mean()


@pytest.mark.parametrize("fits", ["quadric_fits", "cylinder_fits"])
def test_the_native_fits_reject_bad_input_with_a_clear_error(native, fits):
    points = np.random.default_rng(0).random((50, 3))
    index = np.tile(np.arange(10), (4, 1))
    reach = np.ones(4)

    def call(p=points, i=index, r=reach):
        extra = (0.5,) if fits == "cylinder_fits" else ()
        return getattr(native, fits)(p, i, r, *extra)

    call()
    bad_index = index.copy()
    bad_index[2, 3] = 50
    with pytest.raises(ValueError, match=r"index row 2 has index 50 outside \[0, 50\)"):
        call(i=bad_index)
    bad_index[2, 3] = -1
    with pytest.raises(ValueError, match=r"index row 2 has index -1 outside \[0, 50\)"):
        call(i=bad_index)
    with pytest.raises(ValueError, match="index must have at least 7 columns .*; got 6"):
        call(i=index[:, :6].copy())
    with pytest.raises(ValueError, match="reach must have one entry per index row; got 3 for 4"):
        call(r=reach[:3].copy())
    with pytest.raises(ValueError, match="reach must be finite and >= 0; row 1 is"):
        call(r=np.array([1.0, np.nan, 1.0, 1.0]))
    with pytest.raises(ValueError, match="reach must be finite and >= 0; row 3 is -1"):
        call(r=np.array([1.0, 1.0, 1.0, -1.0]))
    bad_points = points.copy()
    bad_points[7, 1] = np.inf
    with pytest.raises(ValueError, match="points must be finite; row 7 is not"):
        call(p=bad_points)
    with pytest.raises(TypeError):  # nanobind rejects a wrong shape before the kernel runs
        call(p=points[:, :2].copy())
    with pytest.raises(TypeError):
        call(i=index[0].copy())
    if fits == "cylinder_fits":
        with pytest.raises(ValueError, match="radius must be finite and > 0; got 0"):
            native.cylinder_fits(points, index, reach, 0.0)


def test_without_the_native_module_the_fits_say_how_to_get_it(monkeypatch):
    module = importlib.import_module("crustmesh.delaunay._backends")
    monkeypatch.setattr(module, "native_module", lambda: None)
    monkeypatch.setattr(module, "native_missing_reason", lambda: "it was not built")
    with pytest.raises(BackendUnavailableError,
                       match=r"fitting quadrics .* needs crustmesh's native CGAL module"):
        estimate_noise(datasets.sphere(100, rng=0).points)
