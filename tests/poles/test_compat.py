import logging
from functools import lru_cache

import numpy as np
import pytest

from crustmesh import datasets
from crustmesh.errors import DegenerateInputError
from crustmesh.poles import COMPAT, PoleCount, count_poles
from crustmesh.poles._compat import PowerCrustCounter, exactly_flat, powercrust_corners

# Amenta, Choi, Kolluri's Power Crust program on knot.pts with -R r, as printed
# ("bad poles=", "num_poles="): the seed's Table 1.
TABLE_1 = {0.5: (909, 1528), 0.55: (131, 2091), 0.58: (41, 2168), 0.6: (14, 2191),
           0.62: (2, 2201), 0.65: (0, 2203)}
# DESIGN.md section 2: on hotdogs.pts the program prints 0 bad poles and 3,119 poles at these r.
HOTDOGS_R = (0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7)

needs_cgal = pytest.mark.usefixtures("native")


@lru_cache(maxsize=None)
def load(path):
    # Every row is a sample, the (0, 0, 0) first row of knot.pts included, as in the program.
    return np.loadtxt(path)


@lru_cache(maxsize=None)
def counter(path, backend, rounding=True):
    return PowerCrustCounter(load(path), backend=backend, rounding=rounding)


@pytest.fixture(scope="module")
def knot(shared_file):
    return str(shared_file("knot.pts"))


@pytest.fixture(scope="module")
def hotdogs(shared_file):
    return str(shared_file("hotdogs.pts"))


def counts(c, thresholds):
    return {r: (c.count(r).n_bad_poles, c.count(r).n_poles) for r in thresholds}


@needs_cgal
def test_table_1_exactly(knot):
    assert len(load(knot)) == 1281 and (load(knot)[0] == 0).all()  # SOURCES.md: 1,281 points
    assert counts(counter(knot, "cgal"), TABLE_1) == TABLE_1


@needs_cgal
def test_table_1_through_the_public_function(knot):
    result = count_poles(load(knot), 0.58, compat="powercrust", backend="cgal")
    assert isinstance(result, PoleCount)
    assert (result.n_bad_poles, result.n_poles) == TABLE_1[0.58]
    assert result.compat == "powercrust" and result.backend == "cgal"
    assert result.n_points == 1281 and result.n_duplicates == 0 and result.threshold == 0.58
    assert result.n_bad_samples >= result.n_bad_poles


def test_scipy_backend_gives_the_same_table(knot):
    c = counter(knot, "scipy")
    # Qhull emits two exactly flat tetrahedra on the rounded knot; they have no Voronoi vertex.
    assert np.isnan(c.voronoi_vertices).any(axis=1).sum() == 2
    assert counts(c, TABLE_1) == TABLE_1


@pytest.mark.parametrize("backend", ["cgal", "scipy"])
def test_hotdogs(hotdogs, backend, request):
    if backend == "cgal":
        request.getfixturevalue("native")
    assert counts(counter(hotdogs, backend), HOTDOGS_R) == {r: (0, 3119) for r in HOTDOGS_R}


@needs_cgal
def test_the_rounding_matters(knot):
    # DESIGN: without the x1e5 rounding the program would print 900/1528 and 0/2194.
    c = counter(knot, "cgal", rounding=False)
    assert counts(c, (0.5, 0.65)) == {0.5: (900, 1528), 0.65: (0, 2194)}


@needs_cgal
def test_the_origin_row_is_a_sample(knot):
    # knot.pts starts with "0 0 0"; the program counts it as a point, and so must we.
    c = PowerCrustCounter(load(knot)[1:], backend="cgal")
    assert counts(c, (0.5, 0.65)) == {0.5: (911, 1524), 0.65: (0, 2201)}


@needs_cgal
def test_counts_are_monotone_in_the_threshold(knot):
    c = counter(knot, "cgal")
    rs = np.round(np.arange(0.3, 1.21, 0.02), 2)
    bad = np.array([c.count(r).n_bad_poles for r in rs])
    total = np.array([c.count(r).n_poles for r in rs])
    flagged = [c.bad_samples(r) for r in rs]
    assert (np.diff(bad) <= 0).all() and (np.diff(total) >= 0).all()
    assert all(not (hi & ~lo).any() for lo, hi in zip(flagged[:-1], flagged[1:], strict=True))
    off = c.count(1.0)
    assert off.n_bad_poles == off.n_bad_samples == 0
    # With the test off every first and second pole is output once.
    both = np.concatenate([c.first, c.second])
    assert off.n_poles == len(np.unique(both[both >= 0]))


@needs_cgal
def test_general_mode_is_monotone_on_the_knot(knot):
    rs = (0.3, 0.4, 0.5, 0.55, 0.6, 0.65, 0.8, 1.0)
    results = [count_poles(load(knot), r, backend="cgal") for r in rs]
    bad = [x.n_bad_poles for x in results]
    assert (np.diff(bad) <= 0).all() and bad[0] > 0 and bad[-1] == 0
    assert all(x.compat is None for x in results)


def reference_count(c, threshold):
    """The program's output loop, one sample at a time, straight from its description."""
    bad = c.bad_samples(threshold)
    output, n_bad = set(), 0
    for i in range(c.n_points):
        if c.first[i] >= 0 and c.first[i] not in output:
            output.add(c.first[i])
        second = c.second[i]
        if second >= 0 and second not in output:
            if bad[i]:
                n_bad += 1
            else:
                output.add(second)
    return n_bad, len(output)


@needs_cgal
@pytest.mark.parametrize("threshold", [0.3, 0.5, 0.55, 0.6])
def test_vectorised_output_order_matches_the_sequential_rule(knot, threshold):
    c = counter(knot, "cgal")
    result = c.count(threshold)
    assert (result.n_bad_poles, result.n_poles) == reference_count(c, threshold)


def test_vectorised_output_order_on_a_noisy_torus():
    pts = datasets.torus(3000, noise=0.004, rng=7).points
    c = PowerCrustCounter(pts, backend="scipy")
    for r in (0.4, 0.6):
        result = c.count(r)
        assert result.n_bad_poles > 0
        assert (result.n_bad_poles, result.n_poles) == reference_count(c, r)


def test_corner_sites_use_the_programs_centre(caplog):
    scaled = np.array([[0.0, 0, 0], [10, 0, 0], [0, 20, 0], [0, 0, 40]])
    corners = powercrust_corners(scaled)
    assert np.allclose(corners.mean(axis=0), [5, 10, 20])  # (max - min) / 2
    assert np.allclose(np.ptp(corners, axis=0), 2 * 4 * 40)
    # Far from the origin the (max - min) / 2 centre misses the points: logged, not fixed.
    with caplog.at_level(logging.WARNING, logger="crustmesh.poles._compat"):
        powercrust_corners(scaled + 1e6)
    assert "does not contain" in caplog.text


def test_exactly_flat_tetrahedra():
    pts = np.array([[0.1, 0.2, 0.3], [1.1, 0.2, 0.3], [0.1, 1.2, 0.3], [1.1, 1.2, 0.3],
                    [0.1, 0.2, 1.3], [0.6, 0.7, 0.3 + 1e-15]])
    flat = exactly_flat(pts, np.array([[0, 1, 2, 3], [0, 1, 2, 4], [0, 1, 2, 5]]))
    assert flat.tolist() == [True, False, False]


def test_coplanar_input_and_rounding_duplicates_in_compat_mode():
    # The bounding sites make a flat point set triangulable; rows equal after rounding merge.
    square = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0.0]])
    assert count_poles(square, compat="powercrust", backend="scipy").n_poles > 0
    pts = datasets.torus(500, rng=0).points
    twins = np.vstack([pts, pts[:10] + 2e-7])
    result = count_poles(twins, compat="powercrust", backend="scipy")
    assert result.n_points == 510 and 0 < result.n_duplicates <= 10


def test_general_mode_on_a_torus():
    pts = datasets.torus(2000, noise=0.005, rng=1).points
    low, high = count_poles(pts, 0.4, backend="scipy"), count_poles(pts, 1.0, backend="scipy")
    assert low.n_bad_poles > 0 and high.n_bad_poles == 0 and high.n_poles > low.n_poles
    assert low.backend == "scipy" and low.compat is None


def test_compat_choices():
    assert COMPAT == ("powercrust", None)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"threshold": 0}, r"threshold must lie in \(0, inf\); got 0"),
        ({"threshold": -1.0}, r"threshold must lie in \(0, inf\); got -1.0"),
        ({"threshold": float("nan")}, r"threshold must be finite; got nan"),
        ({"threshold": 0.6, "compat": "qhull"},
         r"compat must be one of 'powercrust', None; got 'qhull'"),
        ({"threshold": 0.6, "compat": "PowerCrust"}, r"compat must be one of .*'PowerCrust'"),
        ({"threshold": 0.6, "backend": "cgall"}, r"backend must be one of .*got 'cgall'"),
    ],
)
def test_invalid_input(kwargs, match):
    pts = datasets.torus(200, rng=0).points
    with pytest.raises(ValueError, match=match):
        count_poles(pts, **kwargs)


def test_invalid_points():
    with pytest.raises(ValueError, match=r"points must have shape \(N, 3\)"):
        count_poles(np.zeros((5, 2)), compat="powercrust")
    with pytest.raises(ValueError, match=r"points must have shape \(N, 3\) with N >= 4"):
        count_poles(np.eye(3), compat="powercrust")
    with pytest.raises(DegenerateInputError, match=r"points must not all coincide"):
        count_poles(np.ones((6, 3)) + 1e-7 * np.arange(6)[:, None], compat="powercrust")
    with pytest.raises(DegenerateInputError, match=r"at least 4 distinct points"):
        count_poles(np.ones((6, 3)), backend="scipy")
    with pytest.raises(ValueError, match=r"points must be finite"):
        count_poles([[0, 0, 0], [1, 0, np.nan], [0, 1, 0], [0, 0, 1]], compat="powercrust")
