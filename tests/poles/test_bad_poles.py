import dataclasses
from functools import lru_cache

import numpy as np
import pytest
from scipy.spatial import cKDTree

from crustmesh import datasets
from crustmesh.delaunay import delaunay_tetrahedra
from crustmesh.poles import BadPoles, compute_poles, flag_bad_poles, kept_pole_indices

THRESHOLDS = (0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.55, 0.6, 0.65, 0.7, 0.8, 1.0, 1.2)


@lru_cache(maxsize=None)
def torus_poles(n, noise=0.0, rng=0):
    sample = datasets.torus(n, noise=noise, rng=rng)
    tri = delaunay_tetrahedra(sample.points)
    return sample, tri, compute_poles(tri)


@lru_cache(maxsize=None)
def spacing(n):
    """Median nearest-neighbour distance of a clean torus sample, as a fraction of the diagonal."""
    sample = datasets.torus(n, rng=0)
    dist = cKDTree(sample.points).query(sample.points, 2)[0][:, 1]
    return float(np.median(dist)) / sample.shape.bbox_diagonal()


def n_bad(n, noise, threshold=0.6):
    _, tri, poles = torus_poles(n, noise)
    return flag_bad_poles(tri, poles, threshold).n_bad


# --- the noise threshold ----------------------------------------------------------------------


def test_bad_count_never_increases_with_the_threshold_on_a_noisy_torus():
    _, tri, poles = torus_poles(20000, 0.002)
    flags = [flag_bad_poles(tri, poles, r) for r in THRESHOLDS]
    counts = [f.n_bad for f in flags]
    assert counts[0] > 0
    assert (np.diff(counts) <= 0).all(), counts
    # Stronger: the flags are nested and the bound falls sample by sample.
    for low, high in zip(flags[:-1], flags[1:], strict=True):
        assert not (high.bad & ~low.bad).any()
        assert (high.lfs_bound <= low.lfs_bound).all()
        assert low.n_dropped >= high.n_dropped and low.n_poles <= high.n_poles


@pytest.mark.parametrize("threshold", [np.pi / 4 + 1e-9, 0.9, 1.0, 1.5, 10.0])
def test_nothing_is_bad_when_the_band_is_empty_or_the_test_off(threshold):
    # r >= 1 turns the test off; above pi/4 the band |cos| < cos 2r is already empty.
    _, tri, poles = torus_poles(20000, 0.002)
    flags = flag_bad_poles(tri, poles, threshold)
    assert flags.n_bad == 0 and flags.n_dropped == 0
    assert np.array_equal(flags.kept_pole_indices, poles.finite_pole_indices())
    if threshold >= 1:
        assert (flags.lfs_bound == 0).all()


@pytest.mark.parametrize("n", [2000, 5000])
def test_bad_count_rises_with_noise_up_to_the_sample_spacing(n):
    # sigma = k x the median sample spacing: the regime the test is designed for (see below).
    sigma = [k * spacing(n) for k in (0.0, 0.2, 0.5, 1.0)]
    counts = [n_bad(n, s) for s in sigma]
    assert counts[0] == 0
    assert (np.diff(counts) > 0).all(), counts


def test_bad_count_rises_with_absolute_noise_on_a_sparse_torus():
    # torus(2000): spacing ~0.0097 of the diagonal, so sigma <= 0.01 stays at or below it.
    assert spacing(2000) > 0.009
    counts = [n_bad(2000, s) for s in (0.0, 0.002, 0.005, 0.01)]
    assert counts[0] == 0
    assert (np.diff(counts) > 0).all(), counts


@pytest.mark.slow  # four Delaunay triangulations of 20,000 points (~3 s idle)
def test_bad_count_peaks_once_the_noise_exceeds_the_spacing():
    # torus(20000): spacing ~0.0032 of the diagonal. At sigma = 0.01 the noise is ~3 spacings,
    # the sample is a thick shell with round Voronoi cells, and the skinny-cell test flags
    # fewer samples than at 0.005 (seeds 0-2: 0 < ~350 < ~470 > ~350). This is the test's
    # nature, not a bug: it detects noise at the scale of the sampling, not far beyond it.
    assert spacing(20000) < 0.004
    counts = [n_bad(20000, s) for s in (0.0, 0.002, 0.005, 0.01)]
    assert counts[0] == 0
    assert counts[0] < counts[1] < counts[2], counts
    assert counts[3] < counts[2], counts


# --- the bound is a lower bound for r-samples -----------------------------------------------


def sampling_constant(sample, lfs):
    """Estimate eps: the largest distance from the surface to the samples, over lfs."""
    dense = sample.shape.sample(400000, rng=99).points
    return float(cKDTree(sample.points).query(dense)[0].max()) / lfs


def test_lfs_bound_is_a_lower_bound_on_a_torus():
    sample, tri, poles = torus_poles(5000, rng=3)
    lfs = sample.shape.minor_radius  # the core circle is the nearest medial axis everywhere
    eps = sampling_constant(sample, lfs)
    assert eps < 0.3
    for r in (0.3, 0.4, 0.5, 0.6, 0.7):  # the theorem needs an r-sample: r >= eps
        bound = flag_bad_poles(tri, poles, r).lfs_bound
        assert bound.max() > 0
        assert (bound <= lfs * (1 + 1e-9)).all(), (r, bound.max())


def test_lfs_bound_is_a_lower_bound_on_a_sphere():
    sample = datasets.sphere(2000, radius=2.0, rng=4)
    tri = delaunay_tetrahedra(sample.points)
    poles = compute_poles(tri)
    for r in (0.3, 0.45, 0.6):
        bound = flag_bad_poles(tri, poles, r).lfs_bound
        assert (bound >= 0).all() and (bound <= 2.0 * (1 + 1e-9)).all()


# --- policies and kept poles -------------------------------------------------------------------


def test_policies_and_kept_poles():
    _, tri, poles = torus_poles(20000, 0.002)
    second = flag_bad_poles(tri, poles, 0.5, policy="second")
    both = flag_bad_poles(tri, poles, 0.5, policy="both")
    assert second.n_bad > 0
    assert np.array_equal(second.bad, both.bad)
    assert np.isin(both.kept_pole_indices, second.kept_pole_indices).all()
    assert both.n_poles < second.n_poles
    for flags in (second, both):
        assert np.array_equal(flags.kept_pole_indices,
                              kept_pole_indices(poles, flags.bad, flags.policy))
        # Every kept pole is kept by some sample; every dropped pole by none.
        good = ~flags.bad
        keepers = [poles.negative_index[good]]
        keepers.append(poles.positive_index if flags.policy == "second"
                       else poles.positive_index[good])
        keepers = np.concatenate(keepers)
        assert np.array_equal(flags.kept_pole_indices, np.unique(keepers[keepers >= 0]))
        assert not np.isin(flags.dropped_pole_indices, flags.kept_pole_indices).any()
        assert np.array_equal(
            np.union1d(flags.kept_pole_indices, flags.dropped_pole_indices),
            poles.finite_pole_indices(),
        )


def test_bad_poles_is_a_frozen_record():
    _, tri, poles = torus_poles(2000)
    flags = flag_bad_poles(tri, poles)
    assert isinstance(flags, BadPoles)
    assert flags.threshold == 0.6 and flags.policy == "second"
    assert flags.bad.shape == flags.lfs_bound.shape == (2000,)
    with pytest.raises(dataclasses.FrozenInstanceError):
        flags.threshold = 0.5
    assert "n_bad=" in repr(flags) and "threshold=0.6" in repr(flags)


def test_duplicate_points_are_never_bad():
    pts = datasets.torus(2000, noise=0.005, rng=1).points
    pts = np.vstack([pts, pts[:10]])
    tri = delaunay_tetrahedra(pts)
    flags = flag_bad_poles(tri, compute_poles(tri), 0.5)
    assert not flags.bad[2000:].any() and (flags.lfs_bound[2000:] == 0).all()


# --- invalid input ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("threshold", "error", "match"),
    [
        (0.0, ValueError, r"threshold must lie in \(0, inf\); got 0.0"),
        (-0.5, ValueError, r"threshold must lie in \(0, inf\); got -0.5"),
        (float("nan"), ValueError, r"threshold must be finite; got nan"),
        (float("inf"), ValueError, r"threshold must be finite; got inf"),
        ("high", TypeError, r"threshold must be a number; got 'high'"),
    ],
)
def test_invalid_threshold(threshold, error, match):
    _, tri, poles = torus_poles(2000)
    with pytest.raises(error, match=match):
        flag_bad_poles(tri, poles, threshold)


def test_invalid_policy_and_mismatched_poles():
    _, tri, poles = torus_poles(2000)
    with pytest.raises(ValueError, match=r"policy must be one of 'second', 'both'; got 'first'"):
        flag_bad_poles(tri, poles, policy="first")
    with pytest.raises(ValueError, match=r"policy must be one of"):
        kept_pole_indices(poles, np.zeros(2000, bool), policy="none")
    with pytest.raises(ValueError, match=r"bad must have shape \(2000,\).*got \(3,\)"):
        kept_pole_indices(poles, np.zeros(3, bool))
    _, other_tri, other = torus_poles(5000, rng=3)
    with pytest.raises(ValueError, match=r"poles must come from this triangulation"):
        flag_bad_poles(tri, other)
