"""`method="auto"`'s second try on noisy samples: the power crust of the samples, where the
denoised crust stays open and the samples bound a solid."""

import re

import numpy as np
import pytest

import crustmesh
from crustmesh import datasets
from crustmesh._mesh import Mesh
from crustmesh.methods._closed_fallback import (
    BUBBLE_SIGMAS,
    SUBSAMPLE_FAR_SHARE,
    SUBSAMPLE_GENUS_MARGIN,
    SUBSAMPLE_MIN,
    SUBSAMPLE_RATIO,
    UNCOVERED_SHARE,
    bounds_no_solid,
    drop_bubbles,
    far_share,
    judge,
    subsample,
    uncovered_share,
)
from crustmesh.quality import mesh_topology, point_mesh_distance

OCTAHEDRON = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4],
                       [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])


def _octahedron(centre, radius):
    corners = np.vstack([np.eye(3), -np.eye(3)])[[0, 3, 1, 4, 2, 5]]
    return np.asarray(centre, dtype=float) + radius * corners


def _noisy(shared_file, name, noise, seed):
    """The used vertices of a shared mesh with Gaussian noise of `noise` x its diagonal."""
    from crustmesh.io import read_mesh

    truth = read_mesh(shared_file(name))
    points = truth.vertices[np.unique(truth.faces)]
    sigma = noise * float(np.linalg.norm(np.ptp(points, axis=0)))
    rng = np.random.default_rng(seed)
    return truth, points + rng.normal(scale=sigma, size=points.shape), sigma


def test_a_bubble_of_a_few_sigma_beside_a_bigger_piece_is_dropped():
    vertices = np.vstack([_octahedron([0, 0, 0], 1.0), _octahedron([3, 0, 0], 0.05)])
    faces = np.vstack([OCTAHEDRON, OCTAHEDRON + 6])
    mesh = Mesh(vertices, faces, face_data={"power_face": np.arange(16)})
    small = 0.1 * np.sqrt(3)  # the bubble's bounding-box diagonal
    kept, n = drop_bubbles(mesh, sigma=1.01 * small / BUBBLE_SIGMAS)
    assert n == 1 and len(kept.vertices) == 6
    np.testing.assert_array_equal(kept.faces, OCTAHEDRON)
    np.testing.assert_array_equal(kept.face_data["power_face"], np.arange(8))
    same, n = drop_bubbles(mesh, sigma=0.99 * small / BUBBLE_SIGMAS)
    assert same is mesh and n == 0
    alone = Mesh(vertices[6:], OCTAHEDRON)
    same, n = drop_bubbles(alone, sigma=1.0)
    assert same is alone and n == 0  # the biggest piece always stays


def test_far_share_is_the_area_no_sample_is_near():
    mesh = Mesh(_octahedron([0, 0, 0], 1.0), OCTAHEDRON)
    corners = mesh.vertices[OCTAHEDRON]
    rng = np.random.default_rng(0)
    w = rng.dirichlet(np.ones(3), size=400)
    on_all = np.einsum("nk,fkd->fnd", w[:50], corners).reshape(-1, 3)
    assert far_share(mesh, on_all) == 0.0
    on_one = w @ corners[0]  # every face has the same area; seven have no sample near
    assert far_share(mesh, on_one) == pytest.approx(7 / 8)


def test_uncovered_share_counts_the_samples_no_vertex_is_near():
    mesh = Mesh(_octahedron([0, 0, 0], 1.0), OCTAHEDRON)
    near = _octahedron([0, 0, 0], 1.05)  # 0.05 from a vertex
    far = _octahedron([10, 0, 0], 1.0)
    samples = np.vstack([near, far[:2]])
    # reach = 6 sigma + 2 spacings = 0.06 + 0.02
    assert uncovered_share(mesh, samples, sigma=0.01, spacing=0.01) == pytest.approx(2 / 8)
    assert uncovered_share(mesh, samples, sigma=0.001, spacing=0.01) == 1.0  # reach 0.026
    assert uncovered_share(Mesh(np.zeros((0, 3)), np.zeros((0, 3), int)), samples, 1, 1) == 1.0


def test_a_power_crust_that_leaves_samples_out_is_refused():
    """A closed piece near a fifth of the samples (what is left of a power crust fallen into
    noise bubbles) does not replace the crust, however closed it is."""
    samples = np.vstack([datasets.sphere(2000, rng=0).points,  # the same density on both
                         datasets.sphere(8000, radius=2.0, rng=1).points + [5.0, 0.0, 0.0]])
    power = crustmesh.reconstruct(samples[:2000], "cocone")
    crust = crustmesh.reconstruct(samples, "cocone")
    crust.diagnostics = crust.diagnostics.replace(n_boundary_edges=12)
    replace, why = judge(crust, power, samples, sigma=1e-3)
    assert not replace and "leaves 80% of the samples" in why, why
    assert 0.8 > UNCOVERED_SHARE
    replace, why = judge(crust, power, samples[:2000], sigma=1e-3)
    assert replace, why


def test_a_power_crust_with_more_handles_than_the_crust_is_refused():
    """Tearing removes handles: a closed power crust of higher genus than the torn crust has
    tunnels through thin parts. A closed torus on its own samples stands in for the power
    crust."""
    samples = datasets.torus(3000, rng=0).points
    power = crustmesh.reconstruct(samples, "cocone")
    assert power.diagnostics.genus == 1
    crust = crustmesh.reconstruct(datasets.sphere(500, rng=0).points, "cocone")
    crust.diagnostics = crust.diagnostics.replace(n_boundary_edges=12, genus=0)
    replace, why = judge(crust, power, samples, sigma=1e-3)
    assert not replace and "genus 1 where the crust has 0" in why, why
    crust.diagnostics = crust.diagnostics.replace(genus=1)
    replace, why = judge(crust, power, samples, sigma=1e-3)
    assert replace and why.endswith("the power crust instead"), why


def test_a_noisy_closed_model_the_crust_leaves_open_gets_the_power_crust(
        shared_file, no_self_intersections):
    """spot.obj's vertices with noise of 1% of the diagonal: the denoised crust keeps a hole
    and a second piece; the power crust of the samples is one closed genus-0 surface, within
    3 sigma of the model (measured 2.48 sigma)."""
    truth, points, sigma = _noisy(shared_file, "spot.obj", 0.01, 0)
    mesh = crustmesh.reconstruct(points)
    d = mesh.diagnostics
    assert d.method == "powercrust" and d.auto_reason.endswith("the power crust instead")
    left = re.search(r"the denoised crust left (\d+) boundary edges in (one piece|\d+ pieces)",
                     d.auto_reason)
    assert left and (int(left.group(1)) > 0 or left.group(2) != "one piece"), d.auto_reason
    topo = mesh_topology(mesh.faces, len(mesh.vertices))
    assert topo.is_watertight and topo.n_components == 1 and topo.genus == 0
    assert (d.is_watertight, d.n_components, d.genus) == (True, 1, 0)
    no_self_intersections(mesh.vertices, mesh.faces)
    distance = point_mesh_distance(mesh.vertices, truth.vertices, truth.faces)[0]
    assert distance.max() <= 3 * sigma, distance.max() / sigma


def test_the_second_try_computes_the_power_crust_once(shared_file, monkeypatch):
    """auto judges the raw power crust and cleans that same one: one power diagram, and the
    mesh the explicit method gives."""
    from crustmesh.methods import _power_crust

    _, points, _ = _noisy(shared_file, "spot.obj", 0.01, 0)
    calls = []
    real = _power_crust.compute_power_crust
    monkeypatch.setattr(_power_crust, "compute_power_crust",
                        lambda *args, **kwargs: calls.append(1) or real(*args, **kwargs))
    auto = crustmesh.reconstruct(points)
    assert auto.diagnostics.method == "powercrust" and len(calls) == 1
    explicit = crustmesh.reconstruct(points, "powercrust")
    np.testing.assert_array_equal(auto.faces, explicit.faces)
    np.testing.assert_array_equal(auto.vertices, explicit.vertices)


def test_a_noisy_open_scan_keeps_its_opening(shared_file, monkeypatch):
    """bun000.ply is one range scan: the power crust would close its rim with sheets far from
    every sample, so the crust stays, open. The power crust of an eighth of the samples shows
    it already (measured: 37% of its area far from them), and the full one is not built."""
    from crustmesh.io import read_points
    from crustmesh.methods import _power_crust

    points = read_points(shared_file("bun000.ply")).points
    sigma = 0.0025 * float(np.linalg.norm(np.ptp(points, axis=0)))
    points = points + np.random.default_rng(0).normal(scale=sigma, size=points.shape)
    sizes = []
    real = _power_crust.compute_power_crust
    monkeypatch.setattr(_power_crust, "compute_power_crust",
                        lambda pts, **kwargs: sizes.append(len(pts)) or real(pts, **kwargs))
    d = crustmesh.reconstruct(points).diagnostics
    assert d.method == "crust" and d.n_boundary_edges > 0
    assert "the samples bound no solid): kept the crust" in d.auto_reason, d.auto_reason
    assert f"the power crust of every {SUBSAMPLE_RATIO}th sample puts" in d.auto_reason
    assert sizes == [len(points) // SUBSAMPLE_RATIO]


def test_a_noisy_terrain_is_not_closed_into_a_slab(monkeypatch):
    """A height field with noise of 0.1% of the diagonal (0.7 spacings): the power crust of
    an eighth of the samples is a thin slab with hundreds of tunnels (measured genus 501), so
    the full one is not built and the crust stays, one open sheet."""
    from crustmesh.methods import _power_crust

    rng = np.random.default_rng(5)
    xy = rng.uniform(-1, 1, (50000, 2))
    points = np.c_[xy, 0.2 * np.sin(3 * xy[:, 0]) * np.cos(2 * xy[:, 1])]
    sigma = 0.001 * float(np.linalg.norm(np.ptp(points, axis=0)))
    points += rng.normal(scale=sigma, size=points.shape)
    sizes = []
    real = _power_crust.compute_power_crust
    monkeypatch.setattr(_power_crust, "compute_power_crust",
                        lambda pts, **kwargs: sizes.append(len(pts)) or real(pts, **kwargs))
    mesh = crustmesh.reconstruct(points)
    d = mesh.diagnostics
    assert d.method == "crust" and sizes == [len(points) // SUBSAMPLE_RATIO], d.auto_reason
    genus = re.search(r"every 8th sample has genus (\d+) where the crust has 0 with 1 boundary "
                      r"loop \(a slab of tunnels", d.auto_reason)
    assert genus and int(genus.group(1)) > SUBSAMPLE_GENUS_MARGIN, d.auto_reason
    assert d.n_components == 1 and len(d.openings) == 1 and d.genus == 0


def test_the_subsample_is_a_seeded_eighth_in_input_order():
    points = np.random.default_rng(1).normal(size=(SUBSAMPLE_RATIO * SUBSAMPLE_MIN, 3))
    sub = subsample(points)
    assert sub.shape == (SUBSAMPLE_MIN, 3)
    rows = np.flatnonzero((points[:, None] == sub[None]).all(axis=2).any(axis=1))
    assert len(rows) == SUBSAMPLE_MIN
    np.testing.assert_array_equal(points[rows], sub)  # in the input's order
    np.testing.assert_array_equal(subsample(points), sub)
    assert subsample(points[:-1]) is None


def test_bounds_no_solid_reads_the_area_far_from_the_samples():
    """An octahedron sampled on one face stands in for a power crust capping an opening;
    sampled on all of them, for one that follows its samples."""
    mesh = Mesh(_octahedron([0, 0, 0], 1.0), OCTAHEDRON)
    crust = crustmesh.reconstruct(datasets.sphere(500, rng=0).points, "cocone")
    crust.diagnostics = crust.diagnostics.replace(n_boundary_edges=12)
    corners = mesh.vertices[OCTAHEDRON]
    w = np.random.default_rng(0).dirichlet(np.ones(3), size=400)
    on_one = w @ corners[0]
    why = bounds_no_solid(crust, mesh, on_one, sigma=1e-3)
    assert why.startswith("the denoised crust left 12 boundary edges in one piece; ")
    share = re.search(r"sample puts (\d+)% of its area over 5 spacings", why)
    assert share and abs(int(share.group(1)) - 87.5) <= 1 and why.endswith("kept the crust"), why
    on_all = np.einsum("nk,fkd->fnd", w[:50], corners).reshape(-1, 3)
    assert bounds_no_solid(crust, mesh, on_all, sigma=1e-3) is None
    assert 7 / 8 > SUBSAMPLE_FAR_SHARE


def test_options_that_ask_for_the_crust_keep_it(shared_file):
    """holes='keep' and an explicit denoise say the user wants the crust's own answer."""
    _, points, _ = _noisy(shared_file, "spot.obj", 0.01, 0)
    for options in ({"holes": "keep"}, {"denoise": 4}):
        d = crustmesh.reconstruct(points, **options).diagnostics
        assert d.method == "crust" and "power crust" not in d.auto_reason, options
