"""filter_crust's options (sharp-edge pruning, outer sheet, normal test) and the bad-pole policy:
each does what it says and the output rules hold whatever it removes."""

from __future__ import annotations

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets
from crustmesh.filtering import filter_crust

from ._checks import assert_output_rules

pytestmark = pytest.mark.usefixtures("native")

N = 5000


@pytest.fixture(scope="module")
def crusts():
    """Raw crusts: clean sphere (genus 0), clean torus (genus 1), torus with noise 0.3% of the
    diagonal, where every rule has candidates to remove (rng seeds fixed)."""
    shapes = {
        "sphere": datasets.sphere(N, rng=3).points,
        "torus": datasets.torus(N, rng=3).points,
        "noisy": datasets.torus(N, noise=0.003, rng=1).points,
    }
    return {k: crustmesh.reconstruct(p, "crust", filter=None) for k, p in shapes.items()}


def _filter(crust, **options):
    return filter_crust(crust.vertices, crust.faces, crust.vertex_data["pole_vector"], **options)


def _face_set(faces):
    return {tuple(f) for f in np.sort(faces, axis=1).tolist()}


def _closed(crust, result, genus):
    topo = assert_output_rules(crust.vertices, result.faces)
    return topo.is_watertight and topo.genus == genus and topo.n_components == 1


@pytest.mark.parametrize("angle", [30.0, 60.0, 90.0])
def test_sharp_edge_pruning_keeps_the_output_rules(crusts, angle):
    noisy = crusts["noisy"]
    result = _filter(noisy, sharp_angle_deg=angle)
    assert_output_rules(noisy.vertices, result.faces)
    # Noise puts thin wedges of candidates along the surface: there is something to prune.
    assert result.removed["sharp_edge"] > 0
    # A smooth, clean sample has no sharp edge: the sphere and torus stay closed, untouched.
    for name, genus in (("sphere", 0), ("torus", 1)):
        clean = _filter(crusts[name], sharp_angle_deg=angle)
        assert clean.removed["sharp_edge"] == 0
        assert _closed(crusts[name], clean, genus)


def test_a_wider_sharp_wedge_prunes_more(crusts):
    # An edge whose candidates fit a wedge of angle a also fits any wider one.
    counts = [_filter(crusts["noisy"], sharp_angle_deg=a).removed["sharp_edge"]
              for a in (0.0, 30.0, 60.0, 90.0)]
    assert counts[0] == 0 and counts == sorted(counts) and counts[1] < counts[3]


@pytest.mark.parametrize("outer_sheet", [True, False, "prefer"])
def test_every_outer_sheet_mode_closes_the_clean_shapes(crusts, outer_sheet):
    for name, genus in (("sphere", 0), ("torus", 1)):
        result = _filter(crusts[name], outer_sheet=outer_sheet)
        assert _closed(crusts[name], result, genus), (name, outer_sheet)
    noisy = _filter(crusts["noisy"], outer_sheet=outer_sheet)
    assert_output_rules(crusts["noisy"].vertices, noisy.faces)
    removed_by_walk = noisy.removed["outer_sheet"]
    # Only True removes what the walk over the outside does not reach; "prefer" keeps it as a
    # last resort and False does not walk.
    assert (removed_by_walk > 0) if outer_sheet is True else (removed_by_walk == 0)


def test_the_outer_sheet_walk_removes_the_torus_inner_candidates(crusts):
    # The clean torus's poles merge along its core circle, which adds candidates inside the
    # tube; with outer_sheet=True the walk is what removes them, and the result is the same.
    torus = crusts["torus"]
    walked, default = _filter(torus, outer_sheet=True), _filter(torus)
    assert walked.removed["outer_sheet"] > 0 and default.removed["outer_sheet"] == 0
    assert _face_set(walked.faces) == _face_set(default.faces)


@pytest.mark.parametrize("max_angle_deg", [30.0, 60.0])
def test_normal_test_all_is_stricter_than_any(crusts, max_angle_deg):
    noisy = crusts["noisy"]
    any_ = _filter(noisy, normal_test="any", max_angle_deg=max_angle_deg)
    all_ = _filter(noisy, normal_test="all", max_angle_deg=max_angle_deg)
    # A face failing "any" (no vertex within the angle) fails "all" too; "normal" is the first
    # rule after duplicates, so the counts compare the two sets directly.
    assert all_.removed["normal"] > any_.removed["normal"]
    assert_output_rules(noisy.vertices, all_.faces)
    sphere = _filter(crusts["sphere"], normal_test="all", max_angle_deg=max_angle_deg)
    assert _closed(crusts["sphere"], sphere, 0)


def test_bad_pole_policy_both_drops_at_least_the_second_poles():
    points = datasets.torus(N, noise=0.003, rng=1).points
    second = crustmesh.reconstruct(points, "crust", bad_pole_policy="second")
    both = crustmesh.reconstruct(points, "crust", bad_pole_policy="both")
    # The same samples are bad; "both" leaves their first poles out as well.
    assert np.array_equal(second.vertex_data["bad_pole"], both.vertex_data["bad_pole"])
    assert second.vertex_data["bad_pole"].any()
    d2, db = second.diagnostics, both.diagnostics
    assert db.n_bad_poles > d2.n_bad_poles > 0
    # Every pole is either kept or dropped (measured: 9251 + 78 = 9181 + 148 = 9329).
    assert db.n_poles + db.n_bad_poles == d2.n_poles + d2.n_bad_poles
    for mesh in (second, both):
        assert_output_rules(mesh.vertices, mesh.faces)
    sphere = crustmesh.reconstruct(datasets.sphere(N, rng=3).points, bad_pole_policy="both")
    d = sphere.diagnostics
    assert d.is_watertight and d.genus == 0 and d.n_components == 1


@pytest.mark.parametrize("options", [{}, {"sharp_angle_deg": 60.0, "outer_sheet": True},
                                     {"normal_test": "all"}])
def test_every_candidate_is_kept_or_removed_once(crusts, options):
    # FilterResult's bookkeeping: each input face counted once, kept (its row in `source`) or
    # under the first rule that removed it; kept faces are the input rows, re-oriented.
    crust = crusts["noisy"]
    result = _filter(crust, **options)
    from_candidates = result.source >= 0
    assert sum(result.removed.values()) + from_candidates.sum() == len(crust.faces)
    assert len(np.unique(result.source[from_candidates])) == from_candidates.sum()
    assert np.array_equal(np.sort(result.faces[from_candidates], axis=1),
                          np.sort(crust.faces[result.source[from_candidates]], axis=1))
