import numpy as np
import pytest

from crustmesh import datasets
from crustmesh.analysis import denoise_points, estimate_noise, measure_noise


@pytest.mark.parametrize("make", [datasets.sphere, datasets.torus, datasets.knot])
def test_clean_samples_measure_almost_no_noise(make):
    # The quadric absorbs the curvature: what is left is far below the spacing.
    estimate = estimate_noise(make(10000, rng=0).points)
    assert estimate.relative < 0.02
    assert estimate.sigma.shape == estimate.spacing.shape == (10000,)


@pytest.mark.parametrize("fraction", [0.0005, 0.001, 0.0025])
def test_gaussian_noise_is_measured_within_ten_percent(fraction):
    sample = datasets.torus(20000, noise=fraction, rng=3)
    # Isotropic noise of standard deviation s per coordinate moves a point by s along the
    # normal, which is what the fit measures.
    truth = fraction * sample.shape.bbox_diagonal()
    estimate = estimate_noise(sample.points)
    assert np.median(estimate.sigma) == pytest.approx(truth, rel=0.1)


def test_more_noise_measures_more():
    levels = [estimate_noise(datasets.sphere(5000, noise=f, rng=1).points).relative
              for f in (0.0, 0.0005, 0.001, 0.002)]
    assert levels == sorted(levels) and levels[0] < 0.02 < levels[1]


def test_duplicates_and_flat_neighbourhoods_stay_finite():
    rng = np.random.default_rng(0)
    plane = np.c_[rng.random((300, 2)), np.zeros(300)]
    points = np.concatenate([plane, np.repeat(plane[:1], 20, axis=0)])
    estimate = estimate_noise(points)
    assert np.isfinite(estimate.sigma).all()
    assert np.median(estimate.sigma) < 1e-9


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="k must be an integer >= 10; got 5"):
        estimate_noise(np.random.default_rng(0).random((50, 3)), k=5)
    with pytest.raises(ValueError, match="needs more than 16 points; got 12"):
        estimate_noise(np.random.default_rng(0).random((12, 3)))


@pytest.mark.parametrize("make", [datasets.torus, datasets.knot])
def test_denoising_moves_the_samples_toward_the_true_surface(make):
    sample = make(20000, noise=0.0025, rng=4)
    before = sample.shape.distance(sample.points).mean()
    once = denoise_points(sample.points)
    twice = denoise_points(sample.points, iterations=2)
    assert sample.shape.distance(once).mean() < 0.6 * before
    assert sample.shape.distance(twice).mean() < sample.shape.distance(once).mean()


def test_denoising_clean_samples_barely_moves_them():
    sample = datasets.sphere(10000, rng=2)
    moved = np.linalg.norm(denoise_points(sample.points) - sample.points, axis=1)
    assert moved.max() < 1e-3 * sample.shape.bbox_diagonal()


def test_denoising_keeps_duplicates_and_rows():
    points = datasets.torus(2000, noise=0.002, rng=0).points
    doubled = np.concatenate([points, points[:50]])
    out = denoise_points(doubled)
    assert out.shape == doubled.shape
    np.testing.assert_array_equal(out[2000:], out[:50])
    np.testing.assert_array_equal(denoise_points(points, iterations=0), points)
    with pytest.raises(ValueError, match="iterations must be an integer from 0 to 100; got -1"):
        denoise_points(points, iterations=-1)


# measure_noise: one figure for the whole sample, right also past the spacing. Known answers:
# the sigma of the Gaussian noise added, on shapes of different curvature and size (a torus
# with a thinner tube than the built-in one, a sphere 50 times larger), at 0.05-5 x the spacing.
def _spacing(points):
    from scipy.spatial import cKDTree

    return float(np.median(cKDTree(points).query(points, k=2)[0][:, 1]))


@pytest.mark.parametrize("make, relative", [
    (datasets.sphere, 0.05), (datasets.sphere, 5.0),
    (lambda n, **kw: datasets.torus(n, minor_radius=0.2, **kw), 0.5),
    (lambda n, **kw: datasets.torus(n, minor_radius=0.2, **kw), 3.3),
    (datasets.knot, 1.0), (datasets.knot, 2.0),
    (lambda n, **kw: datasets.sphere(n, radius=50.0, **kw), 3.3),
])
def test_measured_noise_is_the_added_noise_from_a_twentieth_to_five_spacings(make, relative):
    clean = make(20000, rng=1)
    sigma = relative * _spacing(clean.points)  # isotropic: sigma along the normal too
    sample = make(20000, noise=sigma / clean.shape.bbox_diagonal(), rng=2)
    level = measure_noise(sample.points)
    assert level.sigma == pytest.approx(sigma, rel=0.1)
    # The spacing comes from the density on the surface, which noise does not change.
    assert level.spacing == pytest.approx(_spacing(clean.points), rel=0.1)
    assert level.relative == pytest.approx(relative, rel=0.15)


def test_the_sixteen_neighbour_fit_reads_low_past_the_spacing():
    """What measure_noise is for: 16 neighbours fit the noise itself once it is wider."""
    clean = datasets.torus(20000, rng=1)
    sigma = 3.3 * _spacing(clean.points)
    points = datasets.torus(20000, noise=sigma / clean.shape.bbox_diagonal(), rng=2).points
    assert np.median(estimate_noise(points).sigma) < 0.7 * sigma
    assert measure_noise(points).sigma == pytest.approx(sigma, rel=0.1)


def test_measured_noise_scales_with_the_points_and_ignores_their_position():
    points = datasets.knot(5000, noise=0.003, rng=0).points
    base = measure_noise(points)
    moved = measure_noise(1000.0 * points + [1e5, -3e4, 7e3])
    assert moved.neighbours == base.neighbours
    assert moved.sigma == pytest.approx(1000.0 * base.sigma, rel=1e-6)
    assert moved.spacing == pytest.approx(1000.0 * base.spacing, rel=1e-6)


@pytest.mark.parametrize("make", [datasets.sphere, datasets.torus, datasets.knot])
def test_clean_samples_measure_almost_no_noise_at_any_size(make):
    for n in (6000, 30000):  # (3000 knot samples: 0.07, the 64-sample fit misses the tube)
        level = measure_noise(make(n, rng=0).points)
        assert level.relative < 0.03 and level.neighbours == 64


def test_measure_noise_arguments_are_named():
    with pytest.raises(ValueError, match="measuring noise needs more than 64 points; got 64"):
        measure_noise(np.random.default_rng(0).random((64, 3)))
    with pytest.raises(ValueError, match="queries must be an integer >= 1; got 0"):
        measure_noise(datasets.sphere(500).points, queries=0)
