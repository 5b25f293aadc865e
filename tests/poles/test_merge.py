import numpy as np
import pytest

from crustmesh import compute_poles, datasets, delaunay_tetrahedra
from crustmesh.poles import merge_poles, pole_feature_sizes


def test_a_cluster_of_balls_keeps_its_largest(native):
    rng = np.random.default_rng(0)
    centres = np.r_[rng.normal(scale=1e-3, size=(50, 3)), [[10.0, 0, 0]]]
    radii = np.r_[1.0 + rng.random(50), 1.0]
    keeper = merge_poles(centres, radii, np.full(51, 0.1))
    largest = int(np.argmax(radii[:50]))
    assert (keeper[:50] == largest).all()
    assert keeper[50] == 50


def test_every_ball_is_replaced_by_a_larger_kept_ball_within_its_merge_radius(native):
    rng = np.random.default_rng(1)
    centres = rng.random((3000, 3))
    radii = rng.random(3000)
    merge_radii = 0.05 * rng.random(3000)
    keeper = merge_poles(centres, radii, merge_radii)
    kept = keeper == np.arange(3000)
    assert kept[keeper].all()
    moved = ~kept
    assert (radii[keeper[moved]] >= radii[moved]).all()
    gap = np.linalg.norm(centres[keeper[moved]] - centres[moved], axis=1)
    assert (gap <= merge_radii[moved]).all()
    # Greedy cover: no kept ball lies within the merge radius of a smaller kept ball of the
    # same merge-radius class (the grids look at neighbouring classes only).
    from scipy.spatial import cKDTree

    tree = cKDTree(centres[kept])
    idx = np.flatnonzero(kept)
    for i in idx[:200]:
        near = idx[tree.query_ball_point(centres[i], merge_radii[i])]
        same_class = np.abs(np.log2(merge_radii[near] / merge_radii[i])) < 1
        assert not ((radii[near] > radii[i]) & same_class).any()


def test_balls_without_a_merge_radius_or_radius_are_kept(native):
    centres = np.zeros((4, 3))
    keeper = merge_poles(centres, np.array([2.0, 1.0, np.nan, 0.5]),
                         np.array([1.0, np.inf, 1.0, 0.0]))
    assert keeper.tolist() == [0, 1, 2, 3]


def test_mismatched_lengths_are_rejected(native):
    with pytest.raises(ValueError, match="same length; got 3, 2 and 3"):
        merge_poles(np.zeros((3, 3)), np.ones(2), np.ones(3))


def test_feature_size_is_the_smallest_polar_radius_of_the_claiming_samples():
    tri = delaunay_tetrahedra(datasets.torus(3000, rng=2).points)
    poles = compute_poles(tri)
    indices = poles.finite_pole_indices()
    sizes = pole_feature_sizes(poles, indices)
    per_sample = np.fmin(poles.radii[:, 0], poles.radii[:, 1])
    for k in np.random.default_rng(0).choice(len(indices), 100, replace=False):
        owners = (poles.positive_index == indices[k]) | (poles.negative_index == indices[k])
        assert owners.any()
        assert sizes[k] == pytest.approx(per_sample[owners].min())


def test_without_the_native_module_every_pole_is_kept(monkeypatch, caplog):
    import importlib

    module = importlib.import_module("crustmesh.poles._merge")
    monkeypatch.setattr(module, "native_module", lambda: None)
    with caplog.at_level("INFO", logger="crustmesh.poles._merge"):
        keeper = merge_poles(np.zeros((5, 3)), np.ones(5), np.ones(5))
    assert keeper.tolist() == [0, 1, 2, 3, 4]
    assert "needs the native module" in caplog.text
