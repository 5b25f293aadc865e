"""`method="auto"` (the default): clean smooth samples get the cocone, creased or sparse ones the
crust, noisy ones denoising first."""

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets
from crustmesh.methods import choose

SHAPES = {"sphere": datasets.sphere, "torus": datasets.torus, "knot": datasets.knot}


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_clean_smooth_samples_get_the_cocone_unchanged(name):
    points = SHAPES[name](6000, rng=5).points
    auto = crustmesh.reconstruct(points)
    cocone = crustmesh.reconstruct(points, "cocone")
    assert auto.diagnostics.method == "cocone" and auto.diagnostics.denoise_steps is None
    assert auto.diagnostics.auto_reason.startswith("the samples look clean and smooth")
    np.testing.assert_array_equal(auto.faces, cocone.faces)
    np.testing.assert_array_equal(auto.vertices, points)
    assert auto.diagnostics.n_vertices_unused == 0  # every clean sample is a vertex


@pytest.mark.parametrize("name, method", [("block.mat", "crust"), ("knot.pts", "crust"),
                                          ("fandisk.off", "crust"), ("hotdogs.pts", "cocone")])
def test_sharp_edges_and_sparse_samples_are_not_taken_for_noise(shared_file, name, method):
    """Creases (block, fandisk) and sparse tubes (knot.pts) raise some fit residuals; denoising
    them would round the edges and change the knot's genus. They get the crust, which closes
    them where the cocone leaves holes (block.mat, knot.pts) or chords (fandisk)."""
    from crustmesh.io import read_points

    choice = choose(read_points(shared_file(name)).points)
    assert choice.method == method and choice.schedule == (), choice.reason


@pytest.mark.parametrize("noise, neighbours", [(0.001, 32), (0.0025, 32), (0.005, 32),
                                               (0.01, 64)])
def test_more_noise_gets_wider_denoising(noise, neighbours):
    choice = choose(datasets.torus(10000, noise=noise, rng=0).points)
    assert choice.schedule[0][0] == neighbours and choice.schedule[-1] == (16, 2)
    assert "noisy" in choice.reason and f"{neighbours} neighbours" in choice.reason


def test_light_noise_keeps_to_16_neighbours_where_32_wrap_around_a_thin_part():
    """3,000 knot samples at 0.25%: 32 neighbours reach around the tube (their fit's residual is
    1.24-1.53 x the 16-neighbour one; noise alone: 1.02-1.06) and the moved samples came back
    with holes or a wrong genus on 3 of 3 seeds; the sphere at the same size and noise fits."""
    assert choose(datasets.knot(3000, noise=0.0025, rng=0).points).schedule == ((16, 2),)
    assert choose(datasets.sphere(3000, noise=0.0025, rng=0).points).schedule[0] == (32, 2)


@pytest.mark.parametrize("name, noise", [("fandisk.off", 0.0025), ("bunny.ply", 0.0005)])
def test_light_noise_keeps_to_16_neighbours_where_32_miss_whole_regions(shared_file, name,
                                                                        noise):
    """On fandisk and the bunny a 32-neighbour fit misses a sixth to a fifth of the noisy
    samples by over 1.5 x the 16-neighbour one, though the median ratio is near noise alone's;
    projected with 32 neighbours first, the crust came back with genus 2 (fandisk) or 1 (the
    bunny) on this seed."""
    from crustmesh.io import read_mesh

    truth = read_mesh(shared_file(name))
    points = truth.vertices[np.unique(truth.faces)]
    diagonal = np.linalg.norm(points.max(axis=0) - points.min(axis=0))
    noisy = points + np.random.default_rng(2).normal(scale=noise * diagonal, size=points.shape)
    mesh = crustmesh.reconstruct(noisy)
    d = mesh.diagnostics
    assert d.method == "crust" and d.denoise_steps == 2, d.auto_reason
    assert d.is_watertight and d.n_components == 1 and d.genus == 0


def test_a_closed_crust_with_a_small_handle_left_in_gives_way_to_the_power_crust(shared_file):
    """fertility.off's vertices (genus 4) with noise of 0.25% of the diagonal: the denoised
    crust closes with a fifth handle across a narrow gap, found by the handle remover but not
    closed; the power crust has exactly one handle fewer and replaces it."""
    from crustmesh.io import read_mesh

    truth = read_mesh(shared_file("fertility.off"))
    points = truth.vertices[np.unique(truth.faces)]
    diagonal = np.linalg.norm(points.max(axis=0) - points.min(axis=0))
    noisy = points + np.random.default_rng(2).normal(scale=0.0025 * diagonal, size=points.shape)
    d = crustmesh.reconstruct(noisy).diagnostics
    assert d.method == "powercrust" and "1 handle a few spacings wide" in d.auto_reason
    assert d.is_watertight and d.n_components == 1 and d.genus == 4


# The grid: every built-in shape at noise of 0.1-1% of the diagonal, five seeds each,
# all kept (no seed picking). benchmarks/bench_noise.py prints the same grid at other sizes.
SEEDS = range(5)


def _failures(name, noise):
    failures, means = [], []
    for seed in SEEDS:
        sample = SHAPES[name](6000, noise=noise, rng=seed)
        mesh = crustmesh.reconstruct(sample.points)
        d = mesh.diagnostics
        sigma = noise * sample.shape.bbox_diagonal()
        means.append(sample.shape.distance(mesh.vertices).mean() / sigma)
        if not (d.is_watertight and d.n_components == 1 and d.genus == sample.shape.genus):
            failures.append((seed, d.n_boundary_edges, d.n_components, d.genus))
    return failures, max(means)


# The knot at 1% is the one failing cell, asserted on its own below.
GRID = [(name, noise) for name in sorted(SHAPES) for noise in (0.001, 0.0025, 0.005, 0.01)
        if (name, noise) != ("knot", 0.01)]


@pytest.mark.slow
@pytest.mark.parametrize("name, noise", GRID)
def test_noisy_shapes_come_back_closed_with_the_true_topology(name, noise):
    failures, worst_mean = _failures(name, noise)
    assert failures == []
    assert worst_mean < 1.5  # the moved samples lie within 1.5 sigma of the surface on average


@pytest.mark.slow
@pytest.mark.parametrize("noise", [0.001, 0.0025])
@pytest.mark.parametrize("name", ["sphere", "torus"])
def test_light_noise_is_moved_within_one_and_a_half_sigma(name, noise):
    """The issue's distance bound at light noise (at 0.25% of the diagonal 1.6-1.9 sigma largest
    when 16 neighbours were fitted first; at 0.1%, 3.6-4.1 sigma when the samples were taken
    for clean): every moved sample of every seed within 1.5 sigma."""
    for seed in SEEDS:
        sample = SHAPES[name](6000, noise=noise, rng=seed)
        mesh = crustmesh.reconstruct(sample.points)
        sigma = noise * sample.shape.bbox_diagonal()
        assert mesh.diagnostics.denoise_steps, seed
        assert sample.shape.distance(mesh.vertices).max() < 1.5 * sigma, seed


def test_residuals_that_do_not_grow_with_the_neighbourhood_are_noise():
    """Below the noise floor, noise of 0.1% of the diagonal on 6,000 torus samples (48-neighbour
    fits miss them by 1.03-1.1 x what 16 do) is denoised; on 3,000 knot samples the residuals
    grow (2.6-3 x: the fits wrap around the tube) and the samples are kept as they are."""
    torus = choose(datasets.torus(6000, noise=0.001, rng=1).points)
    assert torus.schedule and "noisy" in torus.reason, torus.reason
    knot = choose(datasets.knot(3000, noise=0.001, rng=1).points)
    assert knot.schedule == () and knot.method == "cocone", knot.reason


@pytest.mark.slow
@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="measured: all 5 seeds of 6,000 samples fail (holes of 20-429 edges, "
                   "genus 0-3; 1 of 5 at 10,000 samples): at sigma = 1% of the diagonal the "
                   "noise band is a third of the tube's radius")
def test_the_knot_at_one_percent_noise():
    failures, _ = _failures("knot", 0.01)
    assert failures == []


def test_auto_reports_its_choice_in_the_diagnostics():
    d = crustmesh.reconstruct(datasets.sphere(3000, noise=0.004, rng=1).points).diagnostics
    assert d.method == "crust" and d.denoise_steps >= 2
    assert d.noise_level > 0.3 and "denoising steps" in d.auto_reason
    assert d.as_dict()["auto_reason"] == d.auto_reason


def test_explicit_denoise_wins_over_auto():
    points = datasets.sphere(3000, noise=0.004, rng=1).points
    d = crustmesh.reconstruct(points, denoise=0).diagnostics
    assert d.denoise_steps is None and d.auto_reason.startswith("the samples look noisy")


def test_holes_keep_is_refused_for_the_power_crust():
    with pytest.raises(ValueError, match="holes='keep' needs method 'crust' or 'cocone'"):
        crustmesh.reconstruct(datasets.sphere(500).points, "powercrust", holes="keep")
    with pytest.raises(ValueError, match="holes must be one of"):
        crustmesh.reconstruct(datasets.sphere(500).points, holes="close")


def test_a_range_scan_keeps_its_openings(shared_file):
    """One view of the bunny is open: by default its outline's spanning triangles are refused
    and its loops stay open, as with holes="keep", while the small gaps are patched, as with
    "fill"."""
    from collections import Counter

    from crustmesh.io import read_points

    points = read_points(shared_file("bun000.ply")).points
    default = crustmesh.reconstruct(points).diagnostics
    kept = crustmesh.reconstruct(points, holes="keep").diagnostics
    filled = crustmesh.reconstruct(points, holes="fill").diagnostics
    assert default.holes == kept.holes == "keep"
    assert default.removed["opening"] == kept.removed["opening"] > 0
    assert "opening" not in filled.removed
    assert max(default.openings) == max(kept.openings) > 200  # the outline, open
    assert default.n_boundary_edges < kept.n_boundary_edges  # the gaps patched
    assert not Counter(default.openings) - Counter(kept.openings)  # no loop made
    assert filled.holes == "fill" and max(filled.openings) > 60  # the outline stays open
    assert kept.n_faces < filled.n_faces and len(kept.openings) > len(filled.openings)
    extra = Counter(kept.openings) - Counter(filled.openings)  # the loops "fill" patched
    assert extra and sorted(extra)[len(extra) // 2] <= 60
    assert kept.n_boundary_edges == sum(kept.openings)


def test_noise_past_the_spacing_is_measured_and_widens_the_first_projections():
    """Noise of 0.5% of the diagonal is 3.5 x the spacing of 100k torus samples: the
    16-neighbour fits read 0.6 x the noise; auto's level is measure_noise's, and its first
    projections take the 128 neighbours that reach 4 sigma."""
    from scipy.spatial import cKDTree

    clean = datasets.torus(100000, rng=0).points
    spacing = np.median(cKDTree(clean).query(clean, k=2)[0][:, 1])
    sample = datasets.torus(100000, noise=0.005, rng=0)
    choice = choose(sample.points)
    truth = 0.005 * sample.shape.bbox_diagonal() / spacing
    assert truth == pytest.approx(3.5, abs=0.1)
    assert choice.noise_level == pytest.approx(truth, rel=0.1)
    assert choice.schedule == ((128, 2), (16, 2))


@pytest.mark.slow
def test_heavy_noise_on_a_100k_torus():
    """No peer tool measured got this right (issue 12). Measured: genus 1, mean distance 0.11
    sigma, largest 0.56 sigma (with 64 neighbours first: 0.14 and 0.74)."""
    sample = datasets.torus(100000, noise=0.005, rng=0)
    mesh = crustmesh.reconstruct(sample.points)
    d = mesh.diagnostics
    assert d.is_watertight and d.genus == 1 and d.n_components == 1
    assert "128 neighbours" in d.auto_reason
    distance = sample.shape.distance(mesh.vertices)
    sigma = 0.005 * sample.shape.bbox_diagonal()
    assert distance.mean() < 0.3 * sigma and distance.max() < 1.5 * sigma


@pytest.mark.parametrize("name, n, noise", [("torus", 50000, 0.01), ("knot", 100000, 0.0075),
                                            ("sphere", 100000, 0.01)])
def test_noise_far_past_the_spacing_is_not_taken_for_sharp_edges(name, n, noise):
    """At 4-7 x the spacing a 16-neighbour ball follows the noise and its residuals grow with the
    neighbourhood, as at creases; their spread across the samples still says noise (these came
    back "clean" and the crust tore them into hundreds of pieces)."""
    choice = choose(SHAPES[name](n, noise=noise, rng=3).points)
    assert choice.schedule and choice.schedule[0][0] >= 256, choice.reason
    assert choice.noise_level > 3.5 and "look noisy" in choice.reason


@pytest.mark.slow
def test_heavy_noise_on_a_50k_torus_at_one_percent():
    """Noise of 1% of the diagonal, 5 x the spacing. Measured: genus 1, mean distance 0.14 sigma,
    largest 0.48 sigma."""
    sample = datasets.torus(50000, noise=0.01, rng=3)
    mesh = crustmesh.reconstruct(sample.points)
    d = mesh.diagnostics
    assert d.is_watertight and d.genus == 1 and d.n_components == 1
    distance = sample.shape.distance(mesh.vertices)
    sigma = 0.01 * sample.shape.bbox_diagonal()
    assert distance.mean() < 0.3 * sigma and distance.max() < 1.5 * sigma


# Known answers: box unions are piecewise flat with sharp edges, the built-in shapes smooth.
BOXES = {
    "cube": [[(0, 0, 0), (1, 1, 1)]],
    "bar": [[(0, 0, 0), (3, 0.5, 0.5)]],
    "tee": [[(0, 1.4, 0), (2, 2, 0.8)], [(0.7, 0, 0), (1.3, 1.4, 0.8)]],
}


@pytest.mark.parametrize("name", sorted(BOXES))
@pytest.mark.parametrize("n", [3000, 12000])
def test_creased_samples_get_crease_flips(name, n):
    from crustmesh.quality import sample_surface

    vertices, faces = datasets.box_union(BOXES[name])
    points, _ = sample_surface(vertices, faces, n, rng=np.random.default_rng(n))
    choice = choose(points)
    assert choice.creases and choice.schedule == (), choice.reason
    assert "creased" in choice.reason


@pytest.mark.parametrize("name", sorted(SHAPES))
@pytest.mark.parametrize("n", [3000, 20000])
def test_smooth_samples_get_no_crease_flips(name, n):
    choice = choose(SHAPES[name](n, rng=7).points)
    assert not choice.creases, choice.reason


@pytest.mark.parametrize("name, creased", [("fandisk.off", True), ("block.mat", True),
                                           ("hotdogs.pts", False), ("knot.mat", False),
                                           ("spot.obj", False), ("bunny.ply", False)])
def test_shared_data_creases_as_their_surfaces_have_them(shared_file, name, creased):
    from crustmesh.io import read_points

    assert choose(read_points(shared_file(name)).points).creases == creased


def test_fandisk_by_default_within_one_percent_of_its_surface(shared_file):
    """The issue's bound for a closed shared model: watertight, one component, genus 0, every
    sample a vertex, within 1% of the diagonal both ways (1.43% without the crease flips)."""
    from filtering._checks import assert_output_rules, hausdorff_to_mesh

    from crustmesh.io import read_mesh

    truth = read_mesh(shared_file("fandisk.off"))
    mesh = crustmesh.reconstruct(truth.vertices)
    d = mesh.diagnostics
    assert d.n_crease_flips > 0 and "creased" in d.auto_reason
    topo = assert_output_rules(mesh.vertices, mesh.faces)
    assert topo.is_watertight and topo.n_components == 1 and topo.genus == 0
    assert topo.n_vertices_used == len(truth.vertices)
    diag = float(np.linalg.norm(np.ptp(truth.vertices, axis=0)))
    forward, backward = hausdorff_to_mesh(mesh.vertices, mesh.faces, truth.vertices, truth.faces)
    assert forward <= 0.01 * diag and backward <= 0.01 * diag, (forward / diag, backward / diag)
    plain = crustmesh.reconstruct(truth.vertices, creases=False)
    assert plain.diagnostics.n_crease_flips is None
    assert "creases=False as asked" in plain.diagnostics.auto_reason
    assert hausdorff_to_mesh(plain.vertices, plain.faces, truth.vertices, truth.faces)[0] > forward


def test_creases_need_the_umbrella_filter():
    points = datasets.sphere(500).points
    with pytest.raises(ValueError, match="creases=True needs method 'crust' or 'cocone'"):
        crustmesh.reconstruct(points, "powercrust", creases=True)
    with pytest.raises(ValueError, match="creases=True needs"):
        crustmesh.reconstruct(points, "crust", filter=None, creases=True)
    with pytest.raises(ValueError, match="creases must be True, False or None"):
        crustmesh.reconstruct(points, creases="yes")


@pytest.mark.parametrize("option", [{"merge_tolerance": 0.0}, {"noise_threshold": 0.5},
                                    {"bad_pole_policy": "both"}])
def test_the_crusts_pole_options_pick_the_crust(option):
    """The cocone reads only the pole vectors: options of the crust's poles would be ignored."""
    points = datasets.sphere(3000, rng=2).points
    d = crustmesh.reconstruct(points, **option).diagnostics
    assert d.method == "crust" and "pole options" in d.auto_reason
    assert crustmesh.reconstruct(points).diagnostics.method == "cocone"


def test_tiles_make_auto_pick_the_cocone(shared_file):
    """block.mat gets the crust on its own, which does not run in tiles."""
    pytest.importorskip("distributed", reason="tiles need dask.distributed")
    from crustmesh.io import read_points

    points = read_points(shared_file("block.mat")).points
    assert choose(points).method == "crust"
    d = crustmesh.reconstruct(points, tiles=1, scheduler="threads").diagnostics
    assert d.method == "cocone" and "runs in tiles" in d.auto_reason


def test_noisy_samples_in_tiles_are_refused_before_the_work():
    """Tiles do not denoise; auto says what it measured and how to go on."""
    points = datasets.torus(3000, noise=0.005, rng=0).points
    with pytest.raises(ValueError, match=r"tiles do not denoise, and auto measured the samples "
                                         r"look noisy .* pass denoise=0 \(--denoise 0\)"):
        crustmesh.reconstruct(points, tiles=2)
