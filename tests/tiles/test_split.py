import numpy as np
import pytest

from crustmesh.errors import InputError
from crustmesh.tiles import choose_tile_count, split_points


@pytest.mark.parametrize("n_tiles", [1, 2, 7, 8, 27])
def test_cores_partition_the_points_in_balanced_boxes(n_tiles):
    points = np.random.default_rng(3).normal(size=(5001, 3)) * [3.0, 1.0, 0.5]
    layout = split_points(points, n_tiles)
    assert layout.n_tiles == n_tiles
    assert np.array_equal(np.sort(layout.order), np.arange(len(points)))  # each point once
    counts = np.diff(layout.offsets)
    assert counts.sum() == len(points)
    # Each cut splits at the count quantile floor(k/2)/k: within one point per level of ideal.
    assert np.abs(counts - len(points) / n_tiles).max() <= np.ceil(np.log2(n_tiles)) + 1
    lo, hi = points.min(axis=0), points.max(axis=0)
    volume = 0.0
    for t in range(n_tiles):
        core = points[layout.order[layout.offsets[t]:layout.offsets[t + 1]]]
        assert (core >= layout.lower[t]).all() and (core <= layout.upper[t]).all()
        rows = layout.order[layout.offsets[t]:layout.offsets[t + 1]]
        assert (np.diff(rows) > 0).all()  # input order within a tile
        volume += np.prod(layout.upper[t] - layout.lower[t])
    # The cells tile the bounding box: no overlap beyond shared faces, no gap.
    assert volume == pytest.approx(np.prod(hi - lo), rel=1e-12)
    assert (layout.lower >= lo).all() and (layout.upper <= hi).all()


def test_invalid_tile_counts():
    points = np.random.default_rng(0).random((10, 3))
    for bad in (0, 11, 2.5, True, "8"):
        with pytest.raises(InputError, match=r"tiles must be an integer in \[1, 10\]"):
            split_points(points, bad)


def test_tile_count_follows_memory_and_workers():
    gb = 1_000_000_000
    # Without a memory figure: one tile per worker, unless tiles would fall below 50k points.
    assert choose_tile_count(1_000_000, "cocone", None, 4) == 4
    assert choose_tile_count(60_000, "cocone", None, 4) == 1
    # With one: a tile with its halo (2x) fits 1.25 * (150 MB + 2800 B/point) into the slot.
    count = choose_tile_count(100_000_000, "cocone", 6 * gb, 2)
    per_tile = 2 * 100_000_000 / count
    assert 1.25 * (150e6 + 2800 * per_tile) <= 6 * gb
    assert 1.25 * (150e6 + 2800 * 2 * 100_000_000 / (count - 1)) > 6 * gb  # and no more
    assert choose_tile_count(10**9, "cocone", 6 * gb, 2) > 9 * count
